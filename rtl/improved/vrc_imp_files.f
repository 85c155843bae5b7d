vrc_opacity_acc.sv
vrc_color_acc.sv
vrc_datapath.sv
improved/vrc_imp_fifo.sv
improved/vrc_imp_stream.sv
improved/vrc_imp_sram_if.sv
improved/vrc_imp_bus_if.sv
improved/vrc_imp_top.sv
