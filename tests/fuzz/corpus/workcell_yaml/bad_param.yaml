workcell: {arm: {backend: kinematic, params: {max_speed_mps: -1, initial_xyz_m: {x: 1}}}}
