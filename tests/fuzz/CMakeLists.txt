# Fuzz targets of every reader (docs/fuzzing.md). One source per target, each
# defining LLVMFuzzerTestOneInput:
#  - GRASP_FUZZ=ON (clang): linked with -fsanitize=fuzzer (libFuzzer's main),
#    the libraries instrumented for coverage with ASan + UBSan; scripts/fuzz.sh
#    runs them.
#  - normal builds (GRASP_BUILD_TESTS): linked with replay_main.cpp and
#    registered with ctest as fuzz.<target>, replaying corpus/<target>/ and
#    regressions/<target>/ in every Release and ASan/UBSan test run.
set(GRASP_FUZZ_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(GRASP_FUZZ_TARGETS "" CACHE INTERNAL "")

# grasp_add_fuzz_target(NAME <target> SRCS ... LIBS ... [DEFINES ...])
function(grasp_add_fuzz_target)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LIBS;DEFINES;INCLUDES" ${ARGN})
  set(exe fuzz_${ARG_NAME})
  add_executable(${exe} ${ARG_SRCS})
  grasp_set_warnings(${exe})
  target_include_directories(${exe} PRIVATE "${GRASP_FUZZ_DIR}" ${ARG_INCLUDES})
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE ${ARG_DEFINES})
  if(GRASP_FUZZ)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${exe} PRIVATE "${GRASP_FUZZ_DIR}/replay_main.cpp")
    add_test(NAME fuzz.${ARG_NAME}
      COMMAND ${exe} "${GRASP_FUZZ_DIR}/corpus/${ARG_NAME}" "${GRASP_FUZZ_DIR}/regressions/${ARG_NAME}")
    set_tests_properties(fuzz.${ARG_NAME} PROPERTIES TIMEOUT 300 LABELS fuzz)
  endif()
  set(GRASP_FUZZ_TARGETS ${GRASP_FUZZ_TARGETS} ${ARG_NAME} CACHE INTERNAL "")
endfunction()

foreach(ext ply pcd xyz)
  grasp_add_fuzz_target(NAME cloud_${ext} SRCS fuzz_cloud.cpp LIBS grasp::core DEFINES GRASP_FUZZ_EXTENSION=".${ext}")
endforeach()
foreach(ext obj stl ply)
  grasp_add_fuzz_target(NAME mesh_${ext} SRCS fuzz_mesh.cpp LIBS grasp::core DEFINES GRASP_FUZZ_EXTENSION=".${ext}")
endforeach()
grasp_add_fuzz_target(NAME options_yaml SRCS fuzz_options_yaml.cpp LIBS grasp::planner grasp::hull grasp::core)

if(GRASP_BUILD_CAMERA)
  if(GRASP_FUZZ)
    # Only the camera sources the readers run (calibration files, sensor and
    # points files, LoadImageFile): the calibration numerics (Eigen-heavy,
    # minutes to build under the sanitizers) are not needed. If a camera
    # reader moves to another file, add it here.
    set(dir "${PROJECT_SOURCE_DIR}/libgrasp/camera")
    add_library(grasp_fuzz_camera STATIC "${dir}/calibration_io.cpp" "${dir}/tsai_camera.cpp" "${dir}/dot_grid.cpp")
    target_link_libraries(grasp_fuzz_camera PUBLIC grasp::core Eigen3::Eigen opencv_core
      PRIVATE fmt::fmt yaml-cpp opencv_imgproc opencv_calib3d opencv_imgcodecs)
    set(GRASP_FUZZ_CAMERA grasp_fuzz_camera)
  else()
    set(GRASP_FUZZ_CAMERA grasp::camera)
  endif()
  grasp_add_fuzz_target(NAME workcell_yaml SRCS fuzz_workcell_yaml.cpp LIBS grasp::hardware grasp::core)
  grasp_add_fuzz_target(NAME calibration_yaml SRCS fuzz_calibration_yaml.cpp LIBS ${GRASP_FUZZ_CAMERA} grasp::core)
  grasp_add_fuzz_target(NAME sensor_yaml SRCS fuzz_sensor_yaml.cpp LIBS ${GRASP_FUZZ_CAMERA} grasp::core)
  grasp_add_fuzz_target(NAME points_txt SRCS fuzz_points_txt.cpp LIBS ${GRASP_FUZZ_CAMERA} grasp::core)
  grasp_add_fuzz_target(NAME image_png SRCS fuzz_image_png.cpp LIBS ${GRASP_FUZZ_CAMERA} grasp::core)
  # The target-model reader (libgrasp/evaluation/target_model.cpp) needs only core: under the fuzzer it is
  # compiled alone, not with the detection and pose sources.
  if(GRASP_FUZZ)
    add_library(grasp_fuzz_target_model STATIC "${PROJECT_SOURCE_DIR}/libgrasp/evaluation/target_model.cpp")
    target_include_directories(grasp_fuzz_target_model PUBLIC "${PROJECT_SOURCE_DIR}/include")
    target_link_libraries(grasp_fuzz_target_model PUBLIC grasp::core Eigen3::Eigen PRIVATE fmt::fmt)
    set(GRASP_FUZZ_TARGET_MODEL grasp_fuzz_target_model)
  else()
    set(GRASP_FUZZ_TARGET_MODEL grasp::evaluation)
  endif()
  grasp_add_fuzz_target(NAME target_model_txt SRCS fuzz_target_model_txt.cpp LIBS ${GRASP_FUZZ_TARGET_MODEL} grasp::core)
endif()

# grasp JSON (`grasp sim grasp --grasp FILE`): the CLI's own reader, compiled
# into the target from apps/ (it needs only the GraspCommand struct of
# physics.hpp, not MuJoCo, and hardware's CheckRigidTransform).
set(GRASP_JSON_SRC "${PROJECT_SOURCE_DIR}/apps/grasp/grasp_json.cpp")
if(EXISTS "${GRASP_JSON_SRC}" AND GRASP_BUILD_CAMERA)
  find_package(nlohmann_json 3.11 REQUIRED)
  grasp_add_fuzz_target(NAME grasp_json SRCS fuzz_grasp_json.cpp "${GRASP_JSON_SRC}"
    LIBS grasp::hardware grasp::core nlohmann_json::nlohmann_json fmt::fmt INCLUDES "${PROJECT_SOURCE_DIR}/apps/grasp")
endif()

# The list scripts/fuzz.sh runs.
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/targets.txt" CONTENT "$<JOIN:${GRASP_FUZZ_TARGETS},\n>\n")
