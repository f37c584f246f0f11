find_package(benchmark 1.7 REQUIRED)
grasp_add_benchmark(NAME bench_hull SRCS bench_hull.cpp LIBS grasp::hull grasp::core)
target_include_directories(bench_hull PRIVATE "${PROJECT_SOURCE_DIR}/libgrasp")  # hull/hull_internal.hpp
grasp_add_benchmark(NAME bench_planner SRCS bench_planner.cpp LIBS grasp::planner grasp::hull grasp::core)
# Its own main(): it runs itself as the cold child process (bench_cold.cpp).
grasp_add_benchmark(NAME bench_cold SRCS bench_cold.cpp LIBS grasp::planner grasp::hull grasp::core fmt::fmt)
grasp_add_benchmark(NAME bench_io SRCS bench_io.cpp LIBS grasp::core)
if(GRASP_BUILD_CAMERA)
  grasp_add_benchmark(NAME bench_camera SRCS bench_camera.cpp LIBS grasp::camera grasp::core)
  grasp_add_benchmark(NAME bench_laser SRCS bench_laser.cpp LIBS grasp::carving grasp::camera grasp::core)
  target_include_directories(bench_laser PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # carving/laser_scan_geometry.hpp
endif()
if(GRASP_BUILD_SIM)
  grasp_add_benchmark(NAME bench_sim SRCS bench_sim.cpp LIBS grasp::workcell grasp::sim grasp::core)
  grasp_add_benchmark(NAME bench_render SRCS bench_render.cpp LIBS grasp::render grasp::camera grasp::core)
endif()
if(GRASP_BUILD_CAMERA)
  grasp_add_benchmark(NAME bench_carving SRCS bench_carving.cpp LIBS grasp::carving grasp::camera grasp::core opencv_imgproc)
  target_include_directories(bench_carving PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # carving/synthetic_views.hpp
endif()
if(GRASP_BUILD_SIM)
  grasp_add_benchmark(NAME bench_evaluation SRCS bench_evaluation.cpp
                      LIBS grasp::evaluation grasp::sim grasp::render grasp::camera grasp::core opencv_imgproc)
  target_include_directories(bench_evaluation PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # evaluation/block_pose_image.hpp
endif()
if(GRASP_BUILD_CAMERA)
  grasp_add_benchmark(NAME bench_pose SRCS bench_pose.cpp LIBS grasp::evaluation grasp::camera grasp::core)
  target_include_directories(bench_pose PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # evaluation/pose_synthetic.hpp
endif()
