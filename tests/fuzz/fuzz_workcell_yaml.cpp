// Fuzz target: the workcell YAML (grasp::LoadWorkcellString) with the
// built-in backends; relative paths resolve in this process's empty temp dir.
//
// Plug-in loading is kept out: an input that could name a plug-in (the key
// `plugins`, or any backslash, with which YAML can spell it in escapes) is
// skipped, so that the fuzzer never dlopen()s a library of the machine. The
// plug-in loader has its own tests (tests/hardware/registry_test.cpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/hardware/registry.hpp"
#include "grasp/hardware/workcell.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  if (text.find("plugins") != std::string::npos || text.find('\\') != std::string::npos) return -1;
  static const grasp::BackendRegistry registry = grasp::BuiltinBackends();
  return grasp::fuzz::Guarded([&] {
    const grasp::Workcell cell =
        grasp::LoadWorkcellString(text, "cell.yaml", grasp::fuzz::ProcessTempDir(), registry);
  });
}
