# grasp-make-clouds: regenerates the bundled point clouds in data/clouds/
# (data/clouds/README.md lists them). tests/core checks that the committed
# files are byte for byte what this program writes.
add_executable(grasp-make-clouds main.cpp)
grasp_set_warnings(grasp-make-clouds)
target_link_libraries(grasp-make-clouds PRIVATE grasp::core fmt::fmt)
install(TARGETS grasp-make-clouds EXPORT graspTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
