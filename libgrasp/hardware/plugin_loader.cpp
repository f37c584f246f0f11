#include <dlfcn.h>

#include <system_error>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/registry.hpp"
#include "plugin_library.hpp"

namespace grasp {
namespace internal {

PluginLibrary::PluginLibrary(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw FileError(fmt::format("{}: plug-in file does not exist", path.string()));
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw FileError(fmt::format("{}: plug-in path is not a regular file", path.string()));
  }
  dlerror();  // clear
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* error = dlerror();
    throw FileError(
        fmt::format("{}: not a loadable shared library: {}", path.string(), error != nullptr ? error : "unknown error"));
  }
}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* PluginLibrary::Symbol(const char* name) const {
  dlerror();
  return dlsym(handle_, name);
}

}  // namespace internal

void BackendRegistry::LoadPlugin(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path canonical =
      std::filesystem::exists(path, ec) ? std::filesystem::weakly_canonical(path, ec) : path;
  for (const auto& plugin : plugins_) {
    if (plugin->Path() == canonical) return;  // already loaded here
  }
  auto library = std::make_shared<const internal::PluginLibrary>(canonical);

  using AbiVersionFunction = int (*)();
  using RegisterFunction = void (*)(BackendRegistry&);
  const auto abi_version = reinterpret_cast<AbiVersionFunction>(library->Symbol(kPluginAbiVersionSymbol));
  if (abi_version == nullptr) {
    throw InvalidArgumentError(fmt::format("{}: not a libgrasp plug-in: missing entry point {}() (define it with "
                                           "GRASP_DEFINE_PLUGIN)",
                                           canonical.string(), kPluginAbiVersionSymbol));
  }
  const int version = abi_version();
  if (version != kPluginAbiVersion) {
    throw InvalidArgumentError(fmt::format("{}: plug-in ABI version {}, expected {}: rebuild it against this libgrasp",
                                           canonical.string(), version, kPluginAbiVersion));
  }
  const auto register_backends = reinterpret_cast<RegisterFunction>(library->Symbol(kPluginEntryPointSymbol));
  if (register_backends == nullptr) {
    throw InvalidArgumentError(
        fmt::format("{}: missing entry point {}(grasp::BackendRegistry&)", canonical.string(), kPluginEntryPointSymbol));
  }

  // Register into a copy that owns the library too, and commit only on success.
  BackendRegistry staged = *this;
  staged.plugins_.push_back(library);
  try {
    register_backends(staged);
  } catch (const Error& error) {
    throw InvalidArgumentError(fmt::format("{}: registering its backends failed: {}", canonical.string(), error.what()));
  }
  *this = std::move(staged);
}

std::vector<std::filesystem::path> BackendRegistry::PluginPaths() const {
  std::vector<std::filesystem::path> paths;
  for (const auto& plugin : plugins_) paths.push_back(plugin->Path());
  return paths;
}

}  // namespace grasp
