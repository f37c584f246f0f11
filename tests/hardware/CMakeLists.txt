# grasp::hardware suite: one conformance suite run against every backend (the
# built-in ones and a plug-in loaded by path), plus the backends', registry's,
# loader's and workcell YAML's own tests.
add_subdirectory(test_plugin)

grasp_add_test(NAME test_hardware
  SRCS
    conformance_test.cpp
    reference_backends_test.cpp
    replay_camera_test.cpp
    registry_test.cpp
    workcell_test.cpp
  LIBS grasp::hardware grasp::core opencv_core opencv_imgcodecs)
target_compile_definitions(test_hardware PRIVATE
  GRASP_TEST_PLUGIN_PATH="$<TARGET_FILE:grasp_test_plugin>"
  GRASP_TEST_PLUGIN_NO_ENTRY_PATH="$<TARGET_FILE:grasp_test_plugin_no_entry>"
  GRASP_TEST_PLUGIN_BAD_ABI_PATH="$<TARGET_FILE:grasp_test_plugin_bad_abi>"
  GRASP_NOT_A_PLUGIN_PATH="$<TARGET_FILE:grasp_core>")
add_dependencies(test_hardware grasp_test_plugin grasp_test_plugin_no_entry grasp_test_plugin_bad_abi)
