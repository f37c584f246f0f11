workcell:
  clock: manual
  arm: {backend: kinematic, params: {max_speed_mps: 0.25, workspace_min_m: [-0.4, -0.4, 0.0],
        workspace_max_m: [0.5, 0.4, 0.6]}}
  gripper: {backend: kinematic, params: {speed_mps: 0.1}}
  laser: {backend: static, params: {on: true}}
  cameras:
    eye_in_hand: {backend: replay, params: {folder: images, calibration_file: cal.yaml, calibration_name: overhead}}
