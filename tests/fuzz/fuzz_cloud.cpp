// Fuzz target: the point-cloud readers (grasp::ReadPointCloudDetailed), one
// binary per format; GRASP_FUZZ_EXTENSION (".ply", ".pcd" or ".xyz") picks
// the reader through the file name, as the CLI does.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/core/cloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = grasp::fuzz::WriteInputFile(data, size, GRASP_FUZZ_EXTENSION);
  return grasp::fuzz::Guarded([&] {
    const grasp::CloudReadResult r = grasp::ReadPointCloudDetailed(path);
    using grasp::fuzz::Require;
    Require(r.cloud.normals.cols() == 0 || r.cloud.normals.cols() == r.cloud.points.cols(),
            "normals are empty or one per point");
    Require(r.cloud.points.allFinite(), "every point read is finite");
    Require(r.cloud.normals.allFinite(), "every normal read is finite");
    Require(r.cloud.size() + r.dropped_nan_points <= r.declared_points || r.declared_points == 0 ||
                r.format == grasp::CloudFormat::kXyz,
            "no more points than declared");
  });
}
