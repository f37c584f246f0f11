#pragma once
// A dlopen()ed plug-in library, closed when the last owner lets go.
#include <filesystem>

namespace grasp::internal {

class PluginLibrary {
 public:
  /// Opens the library; throws FileError "<path>: …" (missing file, or dlerror's text).
  explicit PluginLibrary(const std::filesystem::path& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  /// The symbol's address, or nullptr if the library does not export it.
  void* Symbol(const char* name) const;
  const std::filesystem::path& Path() const { return path_; }

 private:
  std::filesystem::path path_;
  void* handle_ = nullptr;
};

}  // namespace grasp::internal
