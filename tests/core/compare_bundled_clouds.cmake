# cmake -DGENERATOR=<grasp-make-clouds> -DOUTPUT_DIR=<dir> -DBUNDLED_DIR=<data/clouds> -P compare_bundled_clouds.cmake
#
# Runs the generator into OUTPUT_DIR and fails unless the same files exist in
# BUNDLED_DIR with identical bytes (and BUNDLED_DIR holds no others).
foreach(var GENERATOR OUTPUT_DIR BUNDLED_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compare_bundled_clouds.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUTPUT_DIR}")
execute_process(COMMAND "${GENERATOR}" "${OUTPUT_DIR}" RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "grasp-make-clouds failed (${result}): ${errors}")
endif()

file(GLOB generated RELATIVE "${OUTPUT_DIR}" "${OUTPUT_DIR}/*")
file(GLOB bundled RELATIVE "${BUNDLED_DIR}" "${BUNDLED_DIR}/*")
list(SORT generated)
list(SORT bundled)
list(LENGTH generated count)
if(count EQUAL 0)
  message(FATAL_ERROR "grasp-make-clouds wrote nothing into ${OUTPUT_DIR}")
endif()
if(NOT generated STREQUAL bundled)
  message(FATAL_ERROR "file lists differ:\n  generated: ${generated}\n  bundled (${BUNDLED_DIR}): ${bundled}\n"
                      "Regenerate the bundled files as data/clouds/README.md says.")
endif()
set(mismatched "")
foreach(name IN LISTS generated)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUTPUT_DIR}/${name}" "${BUNDLED_DIR}/${name}"
                  RESULT_VARIABLE different)
  if(NOT different EQUAL 0)
    list(APPEND mismatched "${name}")
  endif()
endforeach()
if(mismatched)
  message(FATAL_ERROR "bundled files differ from the generator's output: ${mismatched}\n"
                      "Regenerate them as data/clouds/README.md says.")
endif()
message(STATUS "all ${count} bundled files match the generator's output")
