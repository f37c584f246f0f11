# The `grasp` command-line tool: one file per sub-command, each only parsing
# options and calling the library (docs/cli.md).
set(GRASP_APP_SRCS main.cpp cli_common.cpp cmd_plan.cpp cmd_hull.cpp)
set(GRASP_APP_LIBS grasp::core grasp::hull grasp::planner)
if(GRASP_BUILD_CAMERA)
  list(APPEND GRASP_APP_SRCS cmd_calibrate.cpp)
  list(APPEND GRASP_APP_LIBS grasp::camera)
endif()
add_executable(grasp_cli ${GRASP_APP_SRCS})
set_target_properties(grasp_cli PROPERTIES OUTPUT_NAME grasp)
grasp_set_warnings(grasp_cli)
target_link_libraries(grasp_cli PRIVATE ${GRASP_APP_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
if(GRASP_BUILD_CAMERA)
  target_compile_definitions(grasp_cli PRIVATE GRASP_HAVE_CAMERA=1)
endif()
# CLI11 and nlohmann/json are slow to parse: compile them once for all sub-commands.
target_precompile_headers(grasp_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
install(TARGETS grasp_cli EXPORT graspTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
