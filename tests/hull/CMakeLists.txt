grasp_add_test(NAME test_hull
  SRCS
    convex_hull_test.cpp
    determinism_test.cpp
    hull_test_clouds.cpp
    qhull_agreement_test.cpp
    quickhull_test.cpp
  LIBS grasp::hull grasp::core fmt::fmt)
# The agreement tests call the Qhull backend's internals (libgrasp/hull/hull_internal.hpp).
target_include_directories(test_hull PRIVATE ${PROJECT_SOURCE_DIR}/libgrasp)
