// Built against an "incompatible" libgrasp: reports another ABI version. Its
// entry point must never run.
#include <cstdlib>

#include "grasp/hardware/registry.hpp"

GRASP_PLUGIN_EXPORT int grasp_plugin_abi_version() { return 999; }
GRASP_PLUGIN_EXPORT void grasp_register_backends(grasp::BackendRegistry&) { std::abort(); }
