# grasp::render: visibility against analytic intersections, shading, the laser stripe, ring targets, the dot-grid
# card through DetectDotGrid (hence OpenCV), determinism and bad input, interleaved ring-light shadows.
grasp_add_test(NAME test_render
  SRCS
    geometry_test.cpp
    shading_test.cpp
    laser_test.cpp
    targets_test.cpp
    determinism_test.cpp
    ring_shadow_test.cpp
  LIBS grasp::render grasp::camera grasp::core opencv_core opencv_imgproc opencv_imgcodecs)
