# One folder per module, each declared through grasp_add_library (cmake/GraspHelpers.cmake).
# Order = dependency order of docs/architecture.md: a module uses only those above it.
add_subdirectory(core)
if(GRASP_BUILD_CAMERA)
  add_subdirectory(hardware)  # its replay camera decodes images with OpenCV
  add_subdirectory(camera)
  add_subdirectory(carving)  # ch. 5: needs only core, camera, hardware's Image and OpenCV
  add_subdirectory(evaluation)  # ch. 7: needs only core, camera and OpenCV
endif()
add_subdirectory(hull)
add_subdirectory(planner)
if(GRASP_BUILD_SIM)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(workcell)
endif()
