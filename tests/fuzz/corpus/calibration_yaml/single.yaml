format: grasp-tsai-calibration
version: 1
camera:
  sensor: {Ncx: 648, Nfx: 648, dx_m: 7.4e-06, dy_m: 7.4e-06, width_px: 648, height_px: 488}
  f_m: 0.008
  kappa1_per_m2: 1500
  sx: 1
  Cx_px: 330.2
  Cy_px: 239.7
  R:
    - [1, 0, 0]
    - [0, 1, 0]
    - [0, 0, 1]
  T_m: [-0.045, 0.0775, 0.3406]
  R_rpy_rad: [0, 0, 0]
  errors:
    distorted_px: {mean: 0.1, stddev: 0.05, max: 0.3}
    undistorted_px: {mean: 0.1, stddev: 0.05, max: 0.3}
    object_space_m: {mean: 1e-5, stddev: 5e-6, max: 3e-5}
    points: 99
