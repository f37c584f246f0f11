# CLI contract tests: they run the built `grasp` binary.
set(_cli_tests plan_cli_test.cpp)
if(GRASP_BUILD_CAMERA)
  list(APPEND _cli_tests calibrate_cli_test.cpp)
endif()
grasp_add_test(NAME test_cli SRCS ${_cli_tests} LIBS nlohmann_json::nlohmann_json grasp::core)
target_compile_definitions(test_cli PRIVATE GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>")
add_dependencies(test_cli grasp_cli)
