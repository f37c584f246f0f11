# Issue 13 (docs/results.md, "Everyday objects"): the twelve YCB objects of
# ../shared/objects/ycb, oracle model, 100 mm jaws, no tumbling, 50 seeds on
# the playfield and on the flat table, the thesis planner beside the antipodal
# baseline and the contact planner on the same seeds.
# `grasp experiment data/experiments/ycb_contact.yaml --output RUN_DIR` (from the checkout).
format: grasp-experiment 1
name: "ycb_contact"
model: oracle
planners: [thesis, antipodal, contact]
max_tumbles: 0
seed_base: 1
gripper_max_opening_m: 0.10
repeatability: true
position_stddev_m: 0.00027
rotation_stddev_rad: 0.0069
pixel_noise_stddev: 2
evaluate_pose: false
ycb_dir: "../shared/objects/ycb"
runs:
  - {object: "ycb:bowl", surface: playfield, trials: 50}
  - {object: "ycb:foam_brick", surface: playfield, trials: 50}
  - {object: "ycb:gelatin_box", surface: playfield, trials: 50}
  - {object: "ycb:hammer", surface: playfield, trials: 50}
  - {object: "ycb:lemon", surface: playfield, trials: 50}
  - {object: "ycb:master_chef_can", surface: playfield, trials: 50}
  - {object: "ycb:medium_clamp", surface: playfield, trials: 50}
  - {object: "ycb:pear", surface: playfield, trials: 50}
  - {object: "ycb:potted_meat_can", surface: playfield, trials: 50}
  - {object: "ycb:scissors", surface: playfield, trials: 50}
  - {object: "ycb:sugar_box", surface: playfield, trials: 50}
  - {object: "ycb:tennis_ball", surface: playfield, trials: 50}
  - {object: "ycb:bowl", surface: flat, trials: 50}
  - {object: "ycb:foam_brick", surface: flat, trials: 50}
  - {object: "ycb:gelatin_box", surface: flat, trials: 50}
  - {object: "ycb:hammer", surface: flat, trials: 50}
  - {object: "ycb:lemon", surface: flat, trials: 50}
  - {object: "ycb:master_chef_can", surface: flat, trials: 50}
  - {object: "ycb:medium_clamp", surface: flat, trials: 50}
  - {object: "ycb:pear", surface: flat, trials: 50}
  - {object: "ycb:potted_meat_can", surface: flat, trials: 50}
  - {object: "ycb:scissors", surface: flat, trials: 50}
  - {object: "ycb:sugar_box", surface: flat, trials: 50}
  - {object: "ycb:tennis_ball", surface: flat, trials: 50}
