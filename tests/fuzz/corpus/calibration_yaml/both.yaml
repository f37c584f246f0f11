format: grasp-tsai-calibration
version: 1
camera: {}
viewpoints: {}
