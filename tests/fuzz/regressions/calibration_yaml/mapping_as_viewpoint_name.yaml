format: grasp-tsai-calibration
version: 1
viewpoints:
  ? {a: 1}
  : {}
