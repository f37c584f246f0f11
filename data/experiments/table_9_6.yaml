# A libgrasp experiment (docs/experiments.md): `grasp experiment FILE --output RUN_DIR`.
format: grasp-experiment 1
# names the run in records and reports
name: "table_9_6"
# vision (capture + ch. 5 model) | oracle (the true surface)
model: vision
# thesis (§6.4), antipodal, flat_face (baselines), contact (thesis, then cloud contacts): each runs every trial, same seeds
planners: [thesis]
# §6.4.6 tumbling: re-drops after a pose without a grasp
max_tumbles: 3
# trial k (0-based) of every run and planner has seed seed_base + k
seed_base: 1
# widest jaw opening [m]; 0: the cell's (0.070, §10.2)
gripper_max_opening_m: 0
# the robot's per-move error on the grasp and the camera (Tables 9-2, 9-3)
repeatability: true
# its position error per axis, 1 sigma [m]
position_stddev_m: 0.00027
# its rotation error per axis at the grasp, 1 sigma [rad]
rotation_stddev_rad: 0.0069
# the simulated cameras' pixel noise, 1 sigma [grey levels]
pixel_noise_stddev: 2
# §7.2 pose of a held block (ring targets)
evaluate_pose: true
# folder of the ycb:NAME objects
ycb_dir: "../shared/objects/ycb"
# object (thesis name, ycb:NAME or a mesh file with mass_kg), surface (flat | playfield), trials
runs:
  - {object: "block", surface: flat, trials: 127}
  - {object: "block", surface: playfield, trials: 137}
  - {object: "t_block", surface: playfield, trials: 152}
  - {object: "l_block", surface: playfield, trials: 110}
  - {object: "cube", surface: playfield, trials: 204}
  - {object: "hex_nut", surface: playfield, trials: 173}
