// The ray-casting core's arithmetic front end (docs/RAYCAST.md), in
// dependency order: ray generator, interpolator, gradient.
raycast/vrc_rc_raygen.sv
raycast/vrc_rc_lerp.sv
raycast/vrc_rc_interp.sv
raycast/vrc_rc_cdiff.sv
raycast/vrc_rc_gidx.sv
raycast/vrc_rc_gradient.sv
