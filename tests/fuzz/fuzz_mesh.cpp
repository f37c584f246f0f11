// Fuzz target: the mesh readers (grasp::ReadMesh), one binary per format;
// GRASP_FUZZ_EXTENSION (".obj", ".stl" or ".ply") picks the reader.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/core/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = grasp::fuzz::WriteInputFile(data, size, GRASP_FUZZ_EXTENSION);
  return grasp::fuzz::Guarded([&] {
    const grasp::TriangleMesh mesh = grasp::ReadMesh(path);
    using grasp::fuzz::Require;
    Require(!mesh.triangles.empty(), "a mesh read has faces");
    for (const auto& t : mesh.triangles) {
      for (const int i : t) Require(i >= 0 && i < mesh.vertices.cols(), "triangle indices are in range");
    }
  });
}
