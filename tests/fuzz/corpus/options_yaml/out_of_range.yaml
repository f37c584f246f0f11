gripper:
  max_opening_m: 5
planner:
  use_surface_centroid: maybe
