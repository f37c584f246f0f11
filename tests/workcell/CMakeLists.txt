# grasp::workcell: oracle cloud, oracle trials, trial summaries; and the
# `grasp sim` CLI contract (runs the built binary).
grasp_add_test(NAME test_workcell
  SRCS
    experiment_cli_test.cpp
    experiment_spec_test.cpp
    one_cell_test.cpp
    pose_evaluation_test.cpp
    oracle_trial_test.cpp
    sim_cli_test.cpp
    vision_trial_test.cpp
  LIBS grasp::workcell grasp::evaluation grasp::carving grasp::sim grasp::hardware grasp::planner grasp::hull grasp::core fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(test_workcell PRIVATE GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>")
add_dependencies(test_workcell grasp_cli)
