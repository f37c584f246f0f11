// Reading point clouds: 1M points (and 10k) in every format the readers
// support, from files this program writes first; docs/performance.md
// ("Reading clouds") records the numbers.
//
// The cloud is the thesis block tilted as on the playfield (roll 25°,
// pitch 10°, yaw 30°), sampled on its surface with ±0.5 mm uniform noise,
// seed 42 (bench_planner's cloud), without normals, written by
// WritePointCloud (text: 17 significant digits, so every double reads back
// exactly; binary: float64 little-endian, or float32 for *_float).
//
// The files go to a temporary folder that is removed at the end, or, when the
// environment variable GRASP_BENCH_IO_DIR names a folder, are kept there (and
// reused when present: then the process only reads, and its peak_rss_MiB is
// the reader's), e.g. for `/usr/bin/time -v grasp plan DIR/cloud_1000000.ply`.
//
//   GRASP_BENCH_IO_DIR=/tmp/io bench_io --benchmark_filter='ReadCloud/ply_ascii/1000000'
//
// Before timing, each file is read once and checked to be exactly the cloud
// written (points bit-identical; the float32 file equal to the cloud rounded to
// float); stderr gets one line per file with its size and a hash of the
// points read, so that two builds' readers can be compared bit for bit.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "grasp/core/cloud_io.hpp"
#include "grasp/core/file_io.hpp"
#include "bench_common.hpp"

namespace {

namespace fs = std::filesystem;

struct Format {
  const char* name;
  const char* extension;
  bool binary;
  bool single_precision;
};

constexpr Format kFormats[] = {
    {"ply_ascii", ".ply", false, false}, {"ply_binary", ".ply", true, false}, {"ply_binary_float", ".ply", true, true},
    {"pcd_ascii", ".pcd", false, false}, {"pcd_binary", ".pcd", true, false}, {"xyz", ".xyz", false, false},
};

// The folder of the files: GRASP_BENCH_IO_DIR, or a temporary removed at exit.
const fs::path& Folder() {
  struct Holder {
    fs::path path;
    bool remove = false;
    Holder() {
      if (const char* dir = std::getenv("GRASP_BENCH_IO_DIR"); dir != nullptr && *dir != '\0') {
        path = dir;
        fs::create_directories(path);
      } else {
        path = fs::temp_directory_path() / ("grasp_bench_io." + std::to_string(::getpid()));
        fs::create_directories(path);
        remove = true;
      }
    }
    ~Holder() {
      std::error_code ignored;
      if (remove) fs::remove_all(path, ignored);
    }
  };
  static const Holder holder;
  return holder.path;
}

grasp::PointCloud Sample(std::size_t n) {
  grasp::PointCloud cloud = grasp::bench::TiltedThesisCloud(grasp::ThesisObject::kRectangularBlock, n);
  cloud.normals.resize(3, 0);
  return cloud;
}

// FNV-1a over the bytes of the points, to compare readers across builds.
std::uint64_t Hash(const Eigen::Matrix3Xd& points) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(points.data());
  for (std::size_t i = 0; i < static_cast<std::size_t>(points.size()) * sizeof(double); ++i) {
    h = (h ^ bytes[i]) * 1099511628211ull;
  }
  return h;
}

// The file of `format` with `n` points, written (and checked) on first use.
const fs::path& File(const Format& format, std::size_t n) {
  static std::map<std::pair<std::string, std::size_t>, fs::path> files;
  const auto key = std::make_pair(std::string(format.name), n);
  if (auto it = files.find(key); it != files.end()) return it->second;
  const fs::path path = Folder() / (std::string(format.name) + "_" + std::to_string(n) + format.extension);
  std::string origin = "reused";
  grasp::PointCloud expected;
  const bool exists = fs::exists(path);
  if (!exists) {
    expected = Sample(n);
    grasp::WritePointCloud(path, expected, {.binary = format.binary, .single_precision = format.single_precision});
    origin = "written";
  }
  const grasp::PointCloud read = grasp::ReadPointCloud(path);
  if (!exists) {
    const Eigen::Matrix3Xd want =
        format.single_precision ? Eigen::Matrix3Xd(expected.points.cast<float>().cast<double>()) : expected.points;
    if (read.points.cols() != want.cols() || !(read.points == want)) {
      std::cerr << path << ": read back differs from the cloud written\n";
      std::exit(1);
    }
  }
  std::cerr << path.filename().string() << ": " << origin << ", " << fs::file_size(path) << " bytes, " << read.size()
            << " points, hash " << std::hex << Hash(read.points) << std::dec << "\n";
  return files.emplace(key, path).first->second;
}

// ReadPointCloud: open, read, parse, the PointCloud returned.
void BM_ReadCloud(benchmark::State& state, const Format& format) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const fs::path& path = File(format, n);
  std::size_t points = 0;
  for (auto _ : state) {
    const grasp::PointCloud cloud = grasp::ReadPointCloud(path);
    points = cloud.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  const auto bytes = static_cast<std::int64_t>(fs::file_size(path));
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["points"] = static_cast<double>(points);
  state.counters["file_MiB"] = static_cast<double>(bytes) / (1 << 20);
  state.counters["peak_rss_MiB"] = grasp::bench::PeakRssMiB();
}

// The file's bytes alone (grasp::ReadFileBytes, the page cache warm): the
// floor under any reader that holds the whole file.
void BM_ReadFileBytes(benchmark::State& state, const Format& format) {
  const fs::path& path = File(format, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const std::string bytes = grasp::ReadFileBytes(path, "point-cloud");
    benchmark::DoNotOptimize(bytes.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(path)));
}

[[maybe_unused]] const int kRegistered = [] {
  for (const Format& format : kFormats) {
    benchmark::RegisterBenchmark((std::string("BM_ReadCloud/") + format.name).c_str(), BM_ReadCloud, format)
        ->Arg(10'000)
        ->Arg(1'000'000)
        ->Unit(benchmark::kMillisecond);
  }
  for (const Format& format : kFormats) {
    benchmark::RegisterBenchmark((std::string("BM_ReadFileBytes/") + format.name).c_str(), BM_ReadFileBytes, format)
        ->Arg(1'000'000)
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
