grasp_add_library(NAME workcell
  SRCS
    model_accuracy.cpp
    oracle_cloud.cpp
    evaluation_experiments.cpp
    experiment.cpp
    pose_evaluation.cpp
    trial.cpp
    vision.cpp
  PUBLIC_LINK_LIBS grasp::sim grasp::carving grasp::evaluation grasp::planner grasp::hull grasp::core
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp)
