grasp_add_test(NAME test_planner
  SRCS
    antipodal_test.cpp
    blocked_order_test.cpp
    constraints_test.cpp
    contact_test.cpp
    contract_test.cpp
    flat_face_test.cpp
    integration_test.cpp
    planner_test.cpp
    slab_cloud_test.cpp
    pose_test.cpp
    support_test.cpp
  LIBS grasp::planner grasp::hull grasp::core)
# The SlabCloud tests call the contact planner's internals (libgrasp/planner/slab_cloud.hpp).
target_include_directories(test_planner PRIVATE ${PROJECT_SOURCE_DIR}/libgrasp)
