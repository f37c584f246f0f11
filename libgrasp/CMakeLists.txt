# One folder per module, each declared through grasp_add_library (cmake/GraspHelpers.cmake).
# Order = dependency order of docs/architecture.md: a module uses only those above it.
# DEV-GUARD: the EXISTS checks below let modules land one at a time; removed once all exist.
add_subdirectory(core)
if(GRASP_BUILD_CAMERA AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hardware/CMakeLists.txt)
  add_subdirectory(hardware)
endif()
if(GRASP_BUILD_CAMERA AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/camera/CMakeLists.txt)
  add_subdirectory(camera)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hull/CMakeLists.txt)
  add_subdirectory(hull)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planner/CMakeLists.txt)
  add_subdirectory(planner)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)  # DEV-GUARD
  add_subdirectory(sim)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/workcell/CMakeLists.txt)  # DEV-GUARD
  add_subdirectory(workcell)
endif()
