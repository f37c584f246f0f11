# CLI contract tests: they run the built `grasp` binary.
set(_cli_tests plan_cli_test.cpp hostile_input_test.cpp)
set(_cli_defs GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>")
if(GRASP_BUILD_CAMERA)
  list(APPEND _cli_tests calibrate_cli_test.cpp)
  list(APPEND _cli_defs GRASP_TEST_CAMERA=1)
endif()
if(GRASP_BUILD_SIM)
  list(APPEND _cli_tests render_cli_test.cpp capture_cli_test.cpp pose_cli_test.cpp)
  list(APPEND _cli_defs GRASP_TEST_SIM=1)
endif()
grasp_add_test(NAME test_cli SRCS ${_cli_tests} LIBS nlohmann_json::nlohmann_json grasp::core Eigen3::Eigen fmt::fmt)
target_compile_definitions(test_cli PRIVATE ${_cli_defs})
add_dependencies(test_cli grasp_cli)

# `grasp report` in a real browser (headless Chromium, Debian's chromium) and
# its screenshot read with OpenCV.
if(GRASP_BUILD_SIM)
  grasp_add_test(NAME test_report SRCS report_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json fmt::fmt opencv_core opencv_imgcodecs)
  target_compile_definitions(test_report PRIVATE GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>")
  add_dependencies(test_report grasp_cli)
endif()
