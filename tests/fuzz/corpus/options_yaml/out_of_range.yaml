gripper:
  max_separation_m: 5
planner:
  use_surface_centroid: maybe
