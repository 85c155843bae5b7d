vrc_pkg.sv
vrc_opacity_acc.sv
vrc_color_acc.sv
vrc_datapath.sv
vrc_voxel_reg.sv
vrc_sram_if.sv
vrc_bus_if.sv
vrc_top.sv
