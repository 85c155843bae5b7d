// The ray-casting core (docs/RAYCAST.md "The core wired"), in dependency
// order, relative to rtl/: top vrc_rc_top.
vrc_pkg.sv
raycast/vrc_rc_pkg.sv
vrc_opacity_acc.sv
vrc_color_acc.sv
vrc_datapath.sv
raycast/vrc_rc_raygen.sv
raycast/vrc_rc_pixorder.sv
raycast/vrc_rc_lerp.sv
raycast/vrc_rc_interp.sv
raycast/vrc_rc_cdiff.sv
raycast/vrc_rc_gidx.sv
raycast/vrc_rc_gradient.sv
raycast/vrc_rc_cells.sv
raycast/vrc_rc_sample.sv
improved/vrc_shade_color.sv
improved/vrc_shade_opacity.sv
improved/vrc_imp_gtable.sv
raycast/vrc_rc_shade.sv
raycast/vrc_rc_cache_ram.sv
raycast/vrc_rc_cache_occ.sv
raycast/vrc_rc_cache_nb.sv
raycast/vrc_rc_sdram_check.sv
raycast/vrc_rc_sdram.sv
raycast/vrc_rc_regs.sv
raycast/vrc_rc_fault.sv
raycast/vrc_rc_top.sv
