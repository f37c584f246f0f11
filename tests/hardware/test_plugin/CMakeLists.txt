# Out-of-tree-style plug-ins for the loader tests: built as MODULE libraries
# (what dlopen takes), linked against the shared grasp::hardware like a user's
# plug-in would be, and loaded by path.
foreach(plugin grasp_test_plugin grasp_test_plugin_no_entry grasp_test_plugin_bad_abi)
  add_library(${plugin} MODULE ${plugin}.cpp)
  target_link_libraries(${plugin} PRIVATE grasp::hardware)
  grasp_set_warnings(${plugin})
endforeach()
