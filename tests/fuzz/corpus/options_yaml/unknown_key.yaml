gripper:
  max_sep_m: 0.07
