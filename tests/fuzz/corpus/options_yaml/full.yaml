hull:
  off_plane_allowance_m: 0.002
  backend: cgal
gripper:
  max_opening_m: 0.07
  min_opening_m: 0.005
  jaw_thickness_m: 0.01
  jaw_depth_m: 0.06
  jaw_width_m: 0.102
  grip_force_n: 26
  housing_height_m: 0.05
weights:
  area: 1
  com: 1
  centre: 1
planner:
  use_surface_centroid: true
  min_point_height_m: 0.005
  min_facet_area_m2: 0.00025
  contact_band_m: 0.002
