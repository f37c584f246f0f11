# DEV-GUARD: built once the modules it needs exist.
if(TARGET grasp::planner AND TARGET grasp::hull)
  add_subdirectory(grasp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/make_clouds/CMakeLists.txt)
  add_subdirectory(make_clouds)
endif()
