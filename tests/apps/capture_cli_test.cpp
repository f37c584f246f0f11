// The `grasp capture` contract for any backends (docs/cli.md "grasp capture"):
// a capture on the simulated rig, with its viewpoint calibration
// (--calibration-out) and every image its camera served (--frames-out),
// replayed through a workcell file of reference backends (kinematic arm,
// replay camera, static laser at the rig's X_FL) gives the same capture —
// thesis §3.2 step 1 running on nothing but the hardware interfaces. Bad
// workcell-mode inputs are one-line errors with exit 2 and write nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include <fmt/format.h>

#include "cli_runner.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::LineCount;
using testing::ReadFile;
using testing::RunCli;
using testing::ScratchDir;

void ExpectOneLineError(const testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(needle));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

/// The laser frames' displacements of a capture folder's manifest, in order.
std::vector<std::array<double, 3>> Displacements(const fs::path& capture) {
  const std::string text = ReadFile(capture / "capture.yaml");
  const std::regex row(R"(displacement_W_m: \[([^,\]]+), ([^,\]]+), ([^,\]]+)\])");
  std::vector<std::array<double, 3>> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it) {
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])});
  }
  return out;
}

std::string Xyz(const nlohmann::json& v) {
  return fmt::format("[{}, {}, {}]", v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

/// A workcell file of reference backends: the kinematic arm (default workspace), a replay camera on
/// `frames`, the static laser at xyz/rpy, the manual clock.
std::string ReplayWorkcell(const std::string& camera_name, const std::string& frames, const nlohmann::json& X_FL,
                           bool with_laser) {
  std::string text =
      "workcell:\n"
      "  clock: manual\n"
      "  arm: {backend: kinematic}\n";
  if (with_laser) {
    text += fmt::format("  laser: {{backend: static, params: {{xyz_m: {}, rpy_rad: {}}}}}\n", Xyz(X_FL["xyz_m"]),
                        Xyz(X_FL["rpy_rad"]));
  }
  text += fmt::format("  cameras:\n    {}: {{backend: replay, params: {{folder: {}, frame_rate_hz: 60}}}}\n", camera_name,
                      frames);
  return text;
}

TEST(CaptureCli, ASimulatedCaptureReplaysThroughAWorkcellFileToTheSameCapture) {
  const fs::path dir = ScratchDir();
  const testing::CliResult sim =
      RunCli({"capture", "--object", "block", "--seed", "3", "--output", (dir / "A").string(), "--calibration-out",
              (dir / "cal.yaml").string(), "--frames-out", (dir / "frames/").string()});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json a = nlohmann::json::parse(sim.out);
  ASSERT_TRUE(a.contains("X_FL")) << sim.out;
  ASSERT_GT(a["laser_frames"].get<int>(), 0) << sim.out;
  ASSERT_TRUE(fs::is_regular_file(dir / "cal.yaml"));
  EXPECT_THAT(ReadFile(dir / "cal.yaml"), HasSubstr("format: grasp-viewpoint-calibration"));
  // Every image served: the overhead search, the nine views, the scan.
  const int frames = a["frames_out"]["frames"].get<int>();
  EXPECT_GE(frames, 9 + a["laser_frames"].get<int>());
  EXPECT_TRUE(fs::is_regular_file(dir / "frames" / fmt::format("frame_{:04d}.png", frames - 1)));
  EXPECT_FALSE(fs::exists(dir / "frames" / fmt::format("frame_{:04d}.png", frames)));

  std::ofstream(dir / "cell.yaml") << ReplayWorkcell("eye_in_hand", "frames", a["X_FL"], true);
  const testing::CliResult replay = RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                                            (dir / "cal.yaml").string(), "--output", (dir / "B").string()});
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const nlohmann::json b = nlohmann::json::parse(replay.out);
  for (const char* sim_only : {"X_WO_true", "drop_status", "seed", "object", "surface", "X_FL"}) {
    EXPECT_FALSE(b.contains(sim_only)) << sim_only;
  }
  EXPECT_EQ(b["views"], a["views"]);
  EXPECT_EQ(b["skipped"], a["skipped"]);
  EXPECT_EQ(b["search_W"], a["search_W"]);
  EXPECT_EQ(b["centre_W"], a["centre_W"]);
  EXPECT_EQ(b["laser_frames"], a["laser_frames"]);
  EXPECT_EQ(b["calibration"], a["calibration"]);

  // The same capture: identical view images (PNG of the same pixels by the same encoder), the same
  // laser frames and displacements.
  for (const auto& view : a["views"]) {
    const std::string png = view.get<std::string>() + ".png";
    EXPECT_EQ(ReadFile(dir / "B" / png), ReadFile(dir / "A" / png)) << png;
  }
  const int laser_frames = a["laser_frames"].get<int>();
  for (int k = 0; k < laser_frames; k += 7) {
    const std::string png = fmt::format("laser/frame_{:04d}.png", k);
    EXPECT_EQ(ReadFile(dir / "B" / png), ReadFile(dir / "A" / png)) << png;
  }
  const auto da = Displacements(dir / "A");
  const auto db = Displacements(dir / "B");
  ASSERT_EQ(da.size(), static_cast<std::size_t>(laser_frames));
  ASSERT_EQ(db.size(), da.size());
  for (std::size_t k = 0; k < da.size(); ++k) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(db[k][i], da[k][i], 1e-9) << "frame " << k;
  }
  EXPECT_EQ(ReadFile(dir / "B" / "calibration.yaml"), ReadFile(dir / "A" / "calibration.yaml"));

  // And the same model.
  const testing::CliResult ma = RunCli({"model", (dir / "A").string(), "--output", (dir / "a.ply").string()});
  const testing::CliResult mb = RunCli({"model", (dir / "B").string(), "--output", (dir / "b.ply").string()});
  ASSERT_EQ(ma.exit_code, 0) << ma.err;
  ASSERT_EQ(mb.exit_code, 0) << mb.err;
  const auto points_a = nlohmann::json::parse(ma.out)["points"].get<int>();
  EXPECT_GT(points_a, 100);
  EXPECT_EQ(nlohmann::json::parse(mb.out)["points"].get<int>(), points_a);

  // Bad workcell-mode inputs, with the good files at hand: one line naming the file or key, nothing written.
  const auto nothing_written = [&](const char* output) { EXPECT_FALSE(fs::exists(dir / output)) << output; };
  std::ofstream(dir / "cell_eye.yaml") << ReplayWorkcell("eye", "frames", a["X_FL"], true);
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell_eye.yaml").string(), "--calibration",
                             (dir / "cal.yaml").string(), "--output", (dir / "C").string()}),
                     "cell_eye.yaml: the workcell has no camera 'eye_in_hand' (cameras: eye)");
  nothing_written("C");
  std::ofstream(dir / "cell_dark.yaml") << ReplayWorkcell("eye_in_hand", "frames", a["X_FL"], false);
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell_dark.yaml").string(), "--calibration",
                             (dir / "cal.yaml").string(), "--output", (dir / "C").string()}),
                     "cell_dark.yaml: workcell.laser is missing");
  nothing_written("C");
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "A" / "calibration.yaml").string(), "--output", (dir / "C").string()}),
                     "calibration.yaml.format: expected grasp-viewpoint-calibration, not grasp-tsai-calibration");
  nothing_written("C");
  // --config reaches the procedure: a wider scan margin asks for more laser frames than were recorded.
  std::ofstream(dir / "wide.yaml") << "capture:\n  scan_margin_m: 0.02\n";
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "cal.yaml").string(), "--config", (dir / "wide.yaml").string(), "--output",
                             (dir / "C").string()}),
                     fmt::format("all {} images", frames));
  nothing_written("C");
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "cal.yaml").string(), "--output", (dir / "C").string(), "--frames-out",
                             (dir / "F").string()}),
                     "--frames-out");
  nothing_written("C");
  nothing_written("F");
}

TEST(CaptureCli, WorkcellModeRefusalsAreOneLineAndWriteNothing) {
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "cell.yaml") << "workcell:\n  clock: manual\n  arm: {backend: kinematic}\n";
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "missing.yaml").string(), "--output", (dir / "C").string()}),
                     "missing.yaml");
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--output", (dir / "C").string()}),
                     "--calibration");
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--object", "block", "--seed", "1",
                             "--calibration", (dir / "cell.yaml").string(), "--output", (dir / "C").string()}),
                     "--object");
  // --config is read before anything runs, its keys checked by name.
  std::ofstream(dir / "config.yaml") << "capture:\n  max_laser_framez: 30\n";
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "missing.yaml").string(), "--config", (dir / "config.yaml").string(), "--output",
                             (dir / "C").string()}),
                     "max_laser_framez");
  fs::remove(dir / "config.yaml");
  ExpectOneLineError(RunCli({"capture", "--output", (dir / "C").string()}), "--workcell");
  ExpectOneLineError(RunCli({"capture", "--object", "block", "--output", (dir / "C").string()}), "--seed");
  // The calibration file given as the output folder: refused before anything runs.
  ExpectOneLineError(RunCli({"capture", "--workcell", (dir / "cell.yaml").string(), "--calibration",
                             (dir / "cell.yaml").string(), "--output", (dir / "cell.yaml").string(), "--overwrite"}),
                     "cell.yaml");
  EXPECT_FALSE(fs::exists(dir / "C"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);  // cell.yaml only: no temporaries
}

}  // namespace
}  // namespace grasp
