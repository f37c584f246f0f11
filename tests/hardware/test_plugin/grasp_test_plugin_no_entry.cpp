// Reports the right ABI version but has no grasp_register_backends.
#include "grasp/hardware/registry.hpp"

GRASP_PLUGIN_EXPORT int grasp_plugin_abi_version() { return grasp::kPluginAbiVersion; }
