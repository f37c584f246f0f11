grasp_add_test(NAME test_core
  SRCS
    cloud_io_test.cpp
    cloud_read_stream_test.cpp
    file_io_test.cpp
    geometry_test.cpp
    mesh_test.cpp
    options_test.cpp
    random_test.cpp
    record_log_test.cpp
    surface_sampling_test.cpp
    thesis_objects_test.cpp
    workcell_model_test.cpp
  LIBS grasp::core)

# The bundled clouds in data/clouds/ must be exactly what grasp-make-clouds
# writes: regenerate them into the build tree and compare byte for byte.
if(TARGET grasp-make-clouds)
  add_test(NAME core.bundled_clouds
    COMMAND ${CMAKE_COMMAND}
      -DGENERATOR=$<TARGET_FILE:grasp-make-clouds>
      -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/clouds
      -DBUNDLED_DIR=${PROJECT_SOURCE_DIR}/data/clouds
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_bundled_clouds.cmake)
  set_tests_properties(core.bundled_clouds PROPERTIES TIMEOUT 300)
endif()
