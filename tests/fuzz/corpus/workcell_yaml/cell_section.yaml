cell:
  gripper: {max_opening_m: 0.09, grip_force_n: 30}
  mounts: {laser_length_m: 0.16}
  table: {surface: flat}
  pose_station: {pose_camera_distance_m: 0.7}
workcell:
  clock: manual
  gripper: {backend: kinematic, params: {speed_mps: 0.2}}
  laser: {backend: static}
