// Every command survives hostile input (docs/cli.md, "Bad input"): each case
// runs the built `grasp` binary as a user would, in a scratch folder, and
// checks the contract:
//  - exit code 2, never a signal, never a hang (killed after kTimeoutS);
//  - exactly one line on stderr, naming the file, option or field (`names`);
//  - no file is left behind (the folder holds exactly what the case put there)
//    and every file the case put there is unchanged;
//  - peak resident memory at most kPeakRssMiB (×4 under AddressSanitizer,
//    whose shadow memory inflates RSS).
#include <sys/stat.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_runner.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::LineCount;
using testing::ReadFile;
using testing::RunCliLimited;
using testing::ScratchDir;

// A hostile input must be refused quickly: reading a header, checking a number.
// The slowest legitimate refusal here (a sim command building its workcell
// before checking the mesh) takes well under a second in Release.
constexpr double kTimeoutS = 120.0;
#if defined(__SANITIZE_ADDRESS__)
constexpr long kPeakRssMiB = 4 * 512;
#else
// The CLI with its libraries mapped takes ~60 MiB; a refusal needs no more
// than a small multiple of that. 512 MiB is far below the 2–4 GB that the
// runaway cases reached before the fix.
constexpr long kPeakRssMiB = 512;
#endif

const std::string kBlockFlat = std::string(GRASP_SOURCE_DIR) + "/data/clouds/block_flat.ply";

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// ---- small hand-made files ----

std::string CubeObj(double half, bool inward_faces_only_two = false) {
  std::string text;
  for (int i = 0; i < 8; ++i) {
    text += "v " + std::to_string((i & 1) ? half : -half) + " " + std::to_string((i & 2) ? half : -half) + " " +
            std::to_string((i & 4) ? half : -half) + "\n";
  }
  // Outward triangles of the cube (1-based OBJ indices).
  const std::vector<std::array<int, 3>> faces = {{1, 3, 2}, {2, 3, 4}, {5, 6, 7}, {6, 8, 7}, {1, 2, 5}, {2, 6, 5},
                                                 {3, 7, 4}, {4, 7, 8}, {1, 5, 3}, {3, 5, 7}, {2, 4, 6}, {4, 8, 6}};
  const std::size_t count = inward_faces_only_two ? 2 : faces.size();
  for (std::size_t f = 0; f < count; ++f) {
    text += "f " + std::to_string(faces[f][0]) + " " + std::to_string(faces[f][1]) + " " + std::to_string(faces[f][2]) +
            "\n";
  }
  return text;
}

// An open box: the cube without its top two triangles.
std::string OpenBoxObj(double half) {
  std::string text = CubeObj(half);
  for (int k = 0; k < 2; ++k) text.erase(text.rfind("f "));  // drops the last two faces
  return text;
}

std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string Be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

std::string PngChunk(const std::string& type, const std::string& data, bool corrupt_crc = false) {
  const std::uint32_t crc = Crc32(type + data) ^ (corrupt_crc ? 0x1u : 0x0u);
  return Be32(static_cast<std::uint32_t>(data.size())) + type + data + Be32(crc);
}

// A PNG signature and an IHDR declaring width x height (8-bit RGB), then
// `rest` (chunks). No image data unless `rest` has it.
std::string PngHeader(std::uint32_t width, std::uint32_t height) {
  std::string ihdr = Be32(width) + Be32(height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + PngChunk("IHDR", ihdr);
}

// ---- the cases ----

struct HostileCase {
  const char* name;
  std::function<void(const fs::path& dir)> setup;  // writes the case's input files into the scratch folder
  std::vector<std::string> args;                   // run in the scratch folder
  std::string names;                               // the error line must contain this
  std::string stdout_to = {};                      // "" = a capture file; else redirect stdout here
};

std::vector<HostileCase> Cases() {
  std::vector<HostileCase> cases;
  const auto cloud = [](const fs::path& dir) { fs::copy_file(kBlockFlat, dir / "cloud.ply"); };
  const auto config = [](const fs::path& dir) { WriteText(dir / "config.yaml", "planner:\n  max_grasps: 3\n"); };
  const auto cloud_and_config = [=](const fs::path& dir) {
    cloud(dir);
    config(dir);
  };
  // The golden synthetic calibration data (tests/data/camera/README.md): a valid calibration, in mm.
  const auto points = [](const fs::path& dir) {
    const std::string data = std::string(GRASP_SOURCE_DIR) + "/tests/data/camera/";
    fs::copy_file(data + "tsai_points_mm.txt", dir / "points.txt");
    fs::copy_file(data + "dragonfly2_sensor.yaml", dir / "sensor.yaml");
  };
  const auto nothing = [](const fs::path&) {};

  // -- clobbered inputs: an output that names an input is refused, the input unchanged --
  cases.push_back({"CalibrateOutputIsThePointsFile", points,
                   {"calibrate", "--points", "points.txt", "--output", "points.txt"}, "points.txt"});
  cases.push_back({"CalibrateOutputIsTheSensorFile", points,
                   {"calibrate", "--points", "points.txt", "--sensor", "sensor.yaml", "--output", "sensor.yaml"},
                   "sensor.yaml"});
  cases.push_back({"PlanOutputIsTheConfig", cloud_and_config,
                   {"plan", "cloud.ply", "--config", "config.yaml", "--output", "config.yaml"}, "config.yaml"});
  cases.push_back({"PlanOutputIsTheCloudThroughADotPath", cloud_and_config,
                   {"plan", "cloud.ply", "--output", "./cloud.ply"}, "cloud.ply"});
  cases.push_back({"HullOutputIsTheConfig", cloud_and_config,
                   {"hull", "cloud.ply", "--config", "config.yaml", "--output", "config.yaml"}, "config.yaml"});
  cases.push_back({"HullMeshAndOutputAreOneFile", cloud,
                   {"hull", "cloud.ply", "--mesh", "h.ply", "--output", "h.ply"}, "h.ply"});
  cases.push_back({"PrintConfigOverTheConfig", config,
                   {"plan", "--print-config", "--config", "config.yaml", "--output", "config.yaml"}, "config.yaml"});

  // -- silent data loss: a failed write is an error, and leaves nothing behind --
  cases.push_back({"PlanToAFullDisk", cloud, {"plan", "cloud.ply", "--output", "/dev/full"}, "/dev/full"});
  cases.push_back({"PlanStdoutToAFullDisk", cloud, {"plan", "cloud.ply"}, "standard output", "/dev/full"});
  cases.push_back({"CalibrateToAFullDisk", points, {"calibrate", "--points", "points.txt", "--units", "mm", "--sensor", "sensor.yaml", "--output", "/dev/full"},
                   "/dev/full"});
  cases.push_back({"HullMeshThenABadFolder", cloud,
                   {"hull", "cloud.ply", "--mesh", "ok.ply", "--output", "/nonexistent/dir/x.json"}, "/nonexistent"});

  // -- runaway memory: sizes checked before allocating --
  cases.push_back({"CalibratePointsFromDevZero", nothing, {"calibrate", "--points", "/dev/zero"}, "/dev/zero"});
  cases.push_back({"SparseTwoGigabyteCloud",
                   [](const fs::path& dir) {
                     std::ofstream(dir / "huge.ply").close();
                     fs::resize_file(dir / "huge.ply", std::uintmax_t{2} << 30);  // sparse: no disk used
                   },
                   {"plan", "huge.ply"}, "huge.ply"});
  cases.push_back({"SparseTwoGigabyteXyz",
                   [](const fs::path& dir) {
                     std::ofstream(dir / "huge.xyz").close();
                     fs::resize_file(dir / "huge.xyz", std::uintmax_t{2} << 30);
                   },
                   {"hull", "huge.xyz"}, "huge.xyz"});

  // -- accepted nonsense: every number has a range; NaN, Inf, signs and wrap-around refused by name --
  cases.push_back({"CalibrateKnownFocalLengthNan", points,
                   {"calibrate", "--points", "points.txt", "--known-f-m", "nan"}, "--known-f-m"});
  cases.push_back({"CalibrateKnownFocalLengthInf", points,
                   {"calibrate", "--points", "points.txt", "--known-f-m", "inf"}, "--known-f-m"});
  cases.push_back({"CalibrateSpacingNan", points, {"calibrate", "--points", "points.txt", "--spacing", "nan"},
                   "--spacing"});
  cases.push_back({"DuplicateKeyInAConfig",
                   [=](const fs::path& dir) {
                     cloud(dir);
                     WriteText(dir / "dup.yaml", "planner:\n  max_grasps: 3\n  max_grasps: 4\n");
                   },
                   {"plan", "cloud.ply", "--config", "dup.yaml"}, "max_grasps"});
  cases.push_back({"DuplicateGroupInAConfig",
                   [=](const fs::path& dir) {
                     cloud(dir);
                     WriteText(dir / "dup.yaml", "planner:\n  max_grasps: 3\nplanner:\n  max_grasps: 4\n");
                   },
                   {"plan", "cloud.ply", "--config", "dup.yaml"}, "planner"});
  cases.push_back({"DirectoryAsConfig",
                   [=](const fs::path& dir) {
                     cloud(dir);
                     fs::create_directory(dir / "conf.d");
                   },
                   {"plan", "cloud.ply", "--config", "conf.d"}, "conf.d"});
  cases.push_back({"TenMegabyteStringInAConfig",
                   [=](const fs::path& dir) {
                     cloud(dir);
                     WriteText(dir / "big.yaml", "hull:\n  backend: " + std::string(10 << 20, 'x') + "\n");
                   },
                   {"plan", "cloud.ply", "--config", "big.yaml"}, "hull.backend"});
  cases.push_back({"CollinearCloudNamesTheFile",
                   [](const fs::path& dir) {
                     WriteText(dir / "line.xyz", "0 0 0.01\n0.01 0 0.01\n0.02 0 0.01\n0.03 0 0.01\n0.04 0 0.01\n");
                   },
                   {"plan", "line.xyz"}, "line.xyz"});
  cases.push_back({"TooFewCalibrationPointsNamesTheFile",
                   [](const fs::path& dir) { WriteText(dir / "three.txt", "0 0 0 10 10\n0.01 0 0 20 10\n0 0.01 0 10 20\n"); },
                   {"calibrate", "--points", "three.txt"}, "three.txt"});

#ifdef GRASP_TEST_SIM
  const auto cube = [](const fs::path& dir) { WriteText(dir / "cube.obj", CubeObj(0.025)); };
  cases.push_back({"SimCloudToAFullDisk", nothing,
                   {"sim", "cloud", "--object", "cube", "--seed", "1", "--output", "/dev/full"}, "/dev/full"});
  cases.push_back({"RenderCameraOutToAFullDisk", nothing,
                   {"render", "--object", "cube", "--view", "overhead", "--out", "v.png", "--camera-out", "/dev/full"},
                   "/dev/full"});
  cases.push_back({"RenderLabelsThenABadFolder", nothing,
                   {"render", "--object", "cube", "--view", "overhead", "--labels-out", "labels.png", "--out",
                    "/nonexistent/dir/x.png"},
                   "/nonexistent"});
  cases.push_back({"RenderCameraOutIsTheMesh", cube,
                   {"render", "--object", "cube.obj", "--mass-kg", "0.1", "--view", "overhead", "--out", "v.png",
                    "--camera-out", "cube.obj"},
                   "cube.obj"});
  cases.push_back({"SimTrialOutputIsTheConfig", config,
                   {"sim", "trial", "--object", "cube", "--seeds", "1", "--config", "config.yaml", "--output",
                    "config.yaml"},
                   "config.yaml"});
  cases.push_back({"BumpPitchOfANanometre", nothing,
                   {"sim", "tilts", "--object", "cube", "--seeds", "1", "--bump-pitch-m", "1e-9"}, "pitch"});
  cases.push_back({"BumpRadiusOfAMetre", nothing,
                   {"sim", "tilts", "--object", "cube", "--seeds", "1", "--bump-radius-m", "1"}, "--bump-radius-m"});
  cases.push_back({"ABillionCloudPoints", nothing,
                   {"sim", "cloud", "--object", "cube", "--seed", "1", "--points", "1000000000", "--output", "c.ply"},
                   "--points"});
  cases.push_back({"GripperOpeningOfAKilometre", nothing,
                   {"sim", "drop", "--object", "cube", "--seed", "1", "--gripper-max-opening-m", "1e6"},
                   "--gripper-max-opening-m"});
  cases.push_back({"GripperOpeningOf1e300", nothing,
                   {"sim", "drop", "--object", "cube", "--seed", "1", "--gripper-max-opening-m", "1e300"},
                   "--gripper-max-opening-m"});
  cases.push_back({"AllSixtyFourBitSeeds", nothing,
                   {"sim", "trial", "--object", "cube", "--seeds", "0..18446744073709551615"}, "--seeds"});
  cases.push_back({"TiltsOverTooManySeeds", nothing,
                   {"sim", "tilts", "--object", "cube", "--seeds", "5..200000"}, "--seeds"});
  cases.push_back({"NegativeSeed", nothing, {"sim", "drop", "--object", "cube", "--seed", "-1"}, "--seed"});
  cases.push_back({"SeedOfTwoToTheSixtyFour", nothing,
                   {"sim", "drop", "--object", "cube", "--seed", "18446744073709551616"}, "--seed"});
  cases.push_back({"RenderNegativeSeed", nothing,
                   {"render", "--object", "cube", "--view", "overhead", "--out", "v.png", "--seed", "-1"}, "--seed"});
  cases.push_back({"RenderNegativeNoiseSeed", nothing,
                   {"render", "--object", "cube", "--view", "overhead", "--out", "v.png", "--noise-seed", "-5"},
                   "--noise-seed"});
  cases.push_back({"RotationStddevOf1e300", nothing,
                   {"sim", "trial", "--object", "cube", "--seeds", "1", "--rotation-stddev-rad", "1e300"},
                   "--rotation-stddev-rad"});
  cases.push_back({"MassNan", cube, {"sim", "drop", "--object", "cube.obj", "--mass-kg", "nan", "--seed", "1"},
                   "--mass-kg"});
  cases.push_back({"GraspJsonIsADirectory", [](const fs::path& dir) { fs::create_directory(dir / "plan.json"); },
                   {"sim", "grasp", "--object", "cube", "--seed", "1", "--grasp", "plan.json"}, "plan.json"});
  cases.push_back({"GraspJsonIsNotJson", [](const fs::path& dir) { WriteText(dir / "plan.json", "{\"grasps\": [1, 2"); },
                   {"sim", "grasp", "--object", "cube", "--seed", "1", "--grasp", "plan.json"}, "plan.json"});
  cases.push_back({"GraspJsonWithANanPose",
                   [](const fs::path& dir) {
                     WriteText(dir / "plan.json",
                               R"({"grasps": [{"X_WG": [[1,0,0,0],[0,1,0,0],[0,0,1,"x"],[0,0,0,1]],)"
                               R"( "approach_point": [0, 0, 0.1]}]})");
                   },
                   {"sim", "grasp", "--object", "cube", "--seed", "1", "--grasp", "plan.json"}, "X_WG"});

  cases.push_back({"GraspAKilometreAway",
                   [](const fs::path& dir) {
                     WriteText(dir / "plan.json",
                               R"({"grasps": [{"X_WG": [[1,0,0,1000],[0,1,0,0],[0,0,1,0.05],[0,0,0,1]],)"
                               R"( "approach_point": [1000, 0, 0.1]}]})");
                   },
                   {"sim", "grasp", "--object", "cube", "--seed", "1", "--grasp", "plan.json"}, "plan.json"});

  // -- meshes: open, degenerate, absurd sizes are refused by our own one line --
  cases.push_back({"TwoTriangleMesh", [](const fs::path& dir) { WriteText(dir / "two.obj", CubeObj(0.025, true)); },
                   {"sim", "drop", "--object", "two.obj", "--mass-kg", "0.1", "--seed", "1"}, "two.obj"});
  cases.push_back({"OpenBoxMeshForDrop", [](const fs::path& dir) { WriteText(dir / "open.obj", OpenBoxObj(0.025)); },
                   {"sim", "drop", "--object", "open.obj", "--mass-kg", "0.1", "--seed", "1"}, "open.obj"});
  cases.push_back({"OpenBoxMeshForRender", [](const fs::path& dir) { WriteText(dir / "open.obj", OpenBoxObj(0.025)); },
                   {"render", "--object", "open.obj", "--mass-kg", "0.1", "--view", "overhead", "--out", "v.png"},
                   "open.obj"});
  cases.push_back({"TwoKilometreMesh", [](const fs::path& dir) { WriteText(dir / "big.obj", CubeObj(1000.0)); },
                   {"sim", "drop", "--object", "big.obj", "--mass-kg", "0.1", "--seed", "1"}, "big.obj"});
  cases.push_back({"MicrometreMesh", [](const fs::path& dir) { WriteText(dir / "tiny.obj", CubeObj(1e-6)); },
                   {"sim", "drop", "--object", "tiny.obj", "--mass-kg", "0.1", "--seed", "1"}, "tiny.obj"});
#endif

#ifdef GRASP_TEST_CAMERA
  cases.push_back({"PngDeclaringTenGigapixels",
                   [](const fs::path& dir) {
                     WriteText(dir / "huge.png", PngHeader(100000, 100000) + PngChunk("IEND", ""));
                   },
                   {"calibrate", "--image", "huge.png"}, "huge.png"});
  cases.push_back({"ImageFromDevZero", nothing, {"calibrate", "--image", "/dev/zero"}, "/dev/zero: not an image file"});
  cases.push_back({"PngWithACorruptAncillaryChunk",
                   [](const fs::path& dir) {
                     // libpng warns about the tEXt chunk's CRC on stderr, then the missing IDAT fails the decode.
                     WriteText(dir / "bad.png", PngHeader(8, 8) + PngChunk("tEXt", std::string("Comment\0hi", 10), true) +
                                                    PngChunk("IEND", ""));
                   },
                   {"calibrate", "--image", "bad.png"}, "bad.png"});
  // grasp model: a capture folder that is not one (docs/formats.md "Capture folder").
  cases.push_back({"ModelOfAMissingCapture", nothing, {"model", "nowhere", "--output", "m.ply"}, "nowhere"});
  cases.push_back({"ModelOfAFolderWithoutManifest", [](const fs::path& dir) { fs::create_directory(dir / "cap"); },
                   {"model", "cap", "--output", "m.ply"}, "capture.yaml"});
  cases.push_back({"ModelOfAManifestThatIsNotYaml",
                   [](const fs::path& dir) {
                     fs::create_directory(dir / "cap");
                     WriteText(dir / "cap" / "capture.yaml", "format: [grasp-capture\n");
                   },
                   {"model", "cap", "--output", "m.ply"}, "capture.yaml"});
  cases.push_back({"ModelOfAManifestWithNoViews",
                   [](const fs::path& dir) {
                     fs::create_directory(dir / "cap");
                     WriteText(dir / "cap" / "capture.yaml",
                               "format: grasp-capture\nversion: 1\ncentre_W_m: [0, 0]\ncalibration: cal.yaml\nviews: []\n");
                     WriteText(dir / "cap" / "cal.yaml", "format: grasp-tsai-calibration\nversion: 1\nviewpoints: {}\n");
                   },
                   {"model", "cap", "--output", "m.ply"}, "cap"});
  cases.push_back({"ModelOutputWithABadExtension", [](const fs::path& dir) { fs::create_directory(dir / "cap"); },
                   {"model", "cap", "--output", "m.txt"}, "m.txt"});
#endif
#ifdef GRASP_TEST_SIM
  cases.push_back({"CaptureOverAnExistingFolder", [](const fs::path& dir) { fs::create_directory(dir / "cap"); },
                   {"capture", "--object", "cube", "--seed", "1", "--output", "cap"}, "cap: --output already exists"});
  cases.push_back({"CaptureFramesOverAnExistingFolder", [](const fs::path& dir) { fs::create_directory(dir / "frames"); },
                   {"capture", "--object", "cube", "--seed", "1", "--output", "cap", "--frames-out", "frames"},
                   "frames: --frames-out already exists"});
  cases.push_back({"CaptureCalibrationOutIsTheCalibration",
                   [](const fs::path& dir) { WriteText(dir / "cal.yaml", "format: grasp-viewpoint-calibration\n"); },
                   {"capture", "--object", "cube", "--seed", "1", "--output", "cap", "--calibration", "cal.yaml",
                    "--calibration-out", "cal.yaml"},
                   "cal.yaml"});
  // grasp capture --workcell: the viewpoint calibration is read (and refused) before the workcell's devices are made.
  const auto workcell = [](const fs::path& dir) {
    WriteText(dir / "cell.yaml", "workcell:\n  clock: manual\n  arm: {backend: kinematic}\n");
  };
  cases.push_back({"CaptureWorkcellWithAMissingCalibration", workcell,
                   {"capture", "--workcell", "cell.yaml", "--calibration", "none.yaml", "--output", "cap"}, "none.yaml"});
  cases.push_back({"CaptureWorkcellWithACameraCalibration",
                   [=](const fs::path& dir) {
                     workcell(dir);
                     WriteText(dir / "cal.yaml", "format: grasp-tsai-calibration\nversion: 1\nviewpoints: {}\n");
                   },
                   {"capture", "--workcell", "cell.yaml", "--calibration", "cal.yaml", "--output", "cap"},
                   "cal.yaml.format: expected grasp-viewpoint-calibration"});
  cases.push_back({"CaptureWorkcellAndObjectTogether", workcell,
                   {"capture", "--workcell", "cell.yaml", "--object", "cube", "--output", "cap"}, "--object"});
  const auto experiment = [](const fs::path& dir) {
    WriteText(dir / "exp.yaml", "model: oracle\nruns:\n  - {object: cube, trials: 2}\n");
  };
  cases.push_back({"ExperimentFileMissing", [](const fs::path&) {}, {"experiment", "nope.yaml", "--output", "run"}, "nope.yaml"});
  cases.push_back({"ExperimentFileIsAFolder", [](const fs::path& dir) { fs::create_directory(dir / "exp.yaml"); },
                   {"experiment", "exp.yaml", "--output", "run"}, "exp.yaml"});
  cases.push_back({"ExperimentTrialsNaN",
                   [](const fs::path& dir) { WriteText(dir / "exp.yaml", "runs:\n  - {object: cube, trials: .nan}\n"); },
                   {"experiment", "exp.yaml", "--output", "run"}, "runs[0].trials = '.nan'"});
  cases.push_back({"ExperimentUnknownObject",
                   [](const fs::path& dir) { WriteText(dir / "exp.yaml", "runs:\n  - {object: sphere, trials: 1}\n"); },
                   {"experiment", "exp.yaml", "--output", "run"}, "runs[0] (sphere)"});
  cases.push_back({"ExperimentOutputIsTheFile", experiment, {"experiment", "exp.yaml", "--output", "exp.yaml"}, "exp.yaml"});
  cases.push_back({"ExperimentMergeOfAFolderThatIsNoRun",
                   [](const fs::path& dir) { fs::create_directory(dir / "empty"); },
                   {"experiment", "merge", "empty", "--output", "merged"}, "empty: not a run folder"});
  cases.push_back({"ReportOfAFolderThatIsNoRun", [](const fs::path& dir) { fs::create_directory(dir / "empty"); },
                   {"report", "empty", "--output", "report"}, "empty: not a run folder"});
#endif
  return cases;
}

// The folder's files (relative names) with their contents.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    if (entry.is_regular_file() && entry.file_size() > (std::uintmax_t{64} << 20)) {
      files[name] = "<large file of " + std::to_string(entry.file_size()) + " bytes>";
    } else {
      files[name] = entry.is_regular_file() ? ReadFile(entry.path()) : "<directory>";
    }
  }
  return files;
}

// What ctest shows for a case (instead of its bytes).
void PrintTo(const HostileCase& c, std::ostream* os) {
  *os << "grasp";
  for (const auto& a : c.args) *os << ' ' << a;
}

class HostileInput : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileInput, ExitsTwoWithOneLineAndLeavesNothingBehind) {
  const HostileCase& c = GetParam();
  const fs::path dir = ScratchDir();
  c.setup(dir);
  const auto before = Snapshot(dir);
  const CliResult r = RunCliLimited(c.args, dir, kTimeoutS, c.stdout_to);
  ASSERT_FALSE(r.timed_out) << "still running after " << kTimeoutS << " s";
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_THAT(r.err.substr(0, 2000), ::testing::StartsWith("grasp: "));
  EXPECT_THAT(r.err.substr(0, 2000), ::testing::HasSubstr(c.names));
  EXPECT_LT(r.err.size(), 600u) << "the one line should quote at most a short prefix of the user's text";
  EXPECT_LE(r.peak_rss_kib / 1024, kPeakRssMiB) << "peak resident memory " << r.peak_rss_kib / 1024 << " MiB";
  const auto after = Snapshot(dir);
  EXPECT_EQ(after.size(), before.size()) << "files were left behind";
  for (const auto& [name, contents] : before) {
    const auto it = after.find(name);
    ASSERT_NE(it, after.end()) << name << " was removed";
    EXPECT_TRUE(it->second == contents) << name << " was changed";
  }
  for (const auto& [name, contents] : after) EXPECT_TRUE(before.count(name)) << name << " was left behind";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, HostileInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<HostileCase>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace grasp

#ifdef GRASP_TEST_SIM
namespace grasp {
namespace {

// Ctrl-C in the middle of a long `sim trial --output`: the process ends by the
// signal, the old output is untouched and no temporary is left (the CLI's
// signal handler removes it; RemoveTemporariesOnSignals).
TEST(InterruptedRun, CtrlCLeavesTheOldOutputAndNoTemporary) {
  const fs::path dir = ScratchDir();
  WriteText(dir / "t.jsonl", "old run\n");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    ::execl(GRASP_CLI_PATH, GRASP_CLI_PATH, "sim", "trial", "--object", "cube", "--seeds", "1..5000", "--quiet",
            "--output", "t.jsonl", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Wait until the temporary holds at least one trial, then interrupt.
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      started = started || (name.rfind(".t.jsonl.", 0) == 0 && entry.file_size() > 0);
    }
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(started) << "the run never wrote its temporary";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status;
  const auto files = Snapshot(dir);
  std::string names;
  for (const auto& entry : files) names += " " + entry.first;
  ASSERT_EQ(files.size(), 1u) << "files now:" << names;
  EXPECT_EQ(files.at("t.jsonl"), "old run\n");
}

}  // namespace
}  // namespace grasp
#endif
