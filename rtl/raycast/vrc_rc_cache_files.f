vrc_rc_cache_ram.sv
vrc_rc_cache_occ.sv
vrc_rc_cache.sv
