grasp_add_test(NAME test_core
  SRCS
    options_test.cpp
    random_test.cpp
  LIBS grasp::core)
