add_subdirectory(grasp)
add_subdirectory(make_clouds)
