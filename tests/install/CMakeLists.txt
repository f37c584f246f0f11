# The installed package is a product: install this build into a scratch
# prefix, build examples/ against it as an outside project, and run it.
set(_example_flags "")
if(GRASP_SANITIZE)
  set(_example_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.examples_build_against_installed_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
    -DCLOUD=${PROJECT_SOURCE_DIR}/data/clouds/block_flat.ply
    -DEXTRA_FLAGS=${_example_flags}
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install.examples_build_against_installed_package PROPERTIES TIMEOUT 600)
