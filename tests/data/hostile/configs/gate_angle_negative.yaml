filter: {gate_angle_rad: -1}
