vrc_il_mul.sv
vrc_datapath_il.sv
vrc_bus_if_il.sv
vrc_top_il.sv
