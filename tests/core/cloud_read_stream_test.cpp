// The cloud readers read a file as they parse it, a window of about 1 MiB at
// a time, and parse text without a string or a vector per line. These tests
// pin down that this changed nothing a caller can see: the exact error
// messages of hostile input (the same strings the whole-file readers of
// e2f75dc gave; this file passes against both), lines and binary records that
// straddle the window, lines longer than it, a pipe, and the binary vertex
// fast path (an element of scalars only) against the generic path (the same
// vertices with a list property in the element).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "common/expect_error.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "test_util.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using test::Put;
using test::ScratchDir;
using test::WriteBytes;

// Reading `content` as `file_name` throws FileError "<path>: <expected>", exactly.
void ExpectMessage(const std::string& file_name, const std::string& content, const std::string& expected) {
  const auto path = ScratchDir() / file_name;
  WriteBytes(path, content);
  EXPECT_EQ(ThrownMessage<FileError>([&] { ReadPointCloud(path); }), path.string() + ": " + expected)
      << "file: " << file_name;
}

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\nend_header\n";

TEST(ReadPlyMessages, AsciiValues) {
  ExpectMessage("garbage.ply", kPlyHeader + "1 2 3\n4 5 6x\n",
                "line 9: vertex 1 property 'z' is '6x'; expected a double value");
  ExpectMessage("leading_garbage.ply", kPlyHeader + "1 2 3\nx4 5 6\n",
                "line 9: vertex 1 property 'x' is 'x4'; expected a double value");
  ExpectMessage("many.ply", kPlyHeader + "1 2 3\n4 5 6 7\n", "line 9: vertex 1 has 4 values; the header declares 3");
  ExpectMessage("few.ply", kPlyHeader + "1 2 3\n4 5\n", "line 9: vertex 1 has 2 values; property 'z' is missing");
  ExpectMessage("nan.ply", kPlyHeader + "1 2 3\n4 nan 6\n",
                "line 9: vertex 1 has y = nan; expected finite coordinates");
  ExpectMessage("inf.ply", kPlyHeader + "-inf 2 3\n4 5 6\n",
                "line 8: vertex 0 has x = -inf; expected finite coordinates");
  ExpectMessage("overflow.ply", kPlyHeader + "1 2 3\n4 5 1e999\n",
                "line 9: vertex 1 property 'z' is '1e999'; expected a double value");
  ExpectMessage("plus_minus.ply", kPlyHeader + "1 2 3\n4 +-5 6\n",
                "line 9: vertex 1 property 'y' is '+-5'; expected a double value");
  ExpectMessage("hex.ply", kPlyHeader + "0x1p3 2 3\n4 5 6\n",
                "line 8: vertex 0 property 'x' is '0x1p3'; expected a double value");
  ExpectMessage("comma.ply", kPlyHeader + "1,5 2 3\n4 5 6\n",
                "line 8: vertex 0 property 'x' is '1,5'; expected a double value");
  ExpectMessage("short.ply", kPlyHeader + "1 2 3\n\n  \n",
                "ascii PLY body ends after line 10: element 'vertex' has 1 of the 2 items the header declares");
  ExpectMessage("float_range.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                "end_header\n1 2 1e39\n",
                "line 8: vertex 0 property 'z' is '1e39'; expected a float value");
}

TEST(ReadPlyMessages, AsciiIntegersAndLists) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty int id\nproperty list uchar float extra\nend_header\n";
  ExpectMessage("uchar.ply", header + "1 2 3 256 0 0\n",
                "line 11: vertex 0 property 'red' is '256'; expected a uchar value");
  ExpectMessage("negative_uchar.ply", header + "1 2 3 -1 0 0\n",
                "line 11: vertex 0 property 'red' is '-1'; expected a uchar value");
  ExpectMessage("int.ply", header + "1 2 3 0 2147483648 0\n",
                "line 11: vertex 0 property 'id' is '2147483648'; expected an int value");
  ExpectMessage("fraction.ply", header + "1 2 3 1.5 0 0\n",
                "line 11: vertex 0 property 'red' is '1.5'; expected a uchar value");
  ExpectMessage("list.ply", header + "1 2 3 0 0 3 1 2\n",
                "line 11: vertex 0 list 'extra' declares 3 values but the line has 2 more");
  ExpectMessage("list_value.ply", header + "1 2 3 0 0 2 1 two\n",
                "line 11: vertex 0 property 'extra' is 'two'; expected a float value");
  ExpectMessage("after_list.ply", header + "1 2 3 0 0 1 1 9\n",
                "line 11: vertex 0 has 8 values; the header declares 7");
  ExpectMessage("no_list.ply", header + "1 2 3 0 0\n", "line 11: vertex 0 has 5 values; property 'extra' is missing");
}

TEST(ReadPlyMessages, Binary) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  std::string body;
  for (const float v : {1.0f, 2.0f, 3.0f, 4.0f}) Put(body, v, false);
  ExpectMessage("truncated.ply", header + body,
                "binary PLY body is truncated: element 'vertex' declares 2 items of 12 bytes (24 bytes) but only 16 "
                "bytes follow the header");
  std::string inf_body;
  for (const float v : {1.0f, 2.0f, 3.0f, 4.0f, std::numeric_limits<float>::infinity(), 6.0f}) Put(inf_body, v, false);
  ExpectMessage("inf.ply", header + inf_body, "vertex 1 has y = inf; expected finite coordinates");
  const std::string list_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty list uchar float extra\n"
      "property float y\nproperty float z\nend_header\n";
  std::string list_body;
  Put(list_body, 1.0f, false);
  Put<std::uint8_t>(list_body, 5, false);
  Put(list_body, 1.0f, false);
  const std::string file = list_header + list_body;
  ExpectMessage("list_truncated.ply", file,
                "binary PLY body is truncated: element 'vertex' item 0 of 1 runs past the end of the file (" +
                    std::to_string(file.size()) + " bytes)");
}

const std::string kPcdHeader =
    "VERSION 0.7\nFIELDS x normal_x y z normal_y normal_z\nSIZE 8 4 8 8 4 4\nTYPE F F F F F F\nWIDTH 2\n"
    "POINTS 2\nDATA ascii\n";

TEST(ReadPcdMessages, Ascii) {
  ExpectMessage("garbage.pcd", kPcdHeader + "1 0 2 3 0 1\n4 0 5 6x 0 1\n",
                "line 9: point 1 field 'z' is '6x'; expected a number");
  ExpectMessage("many.pcd", kPcdHeader + "1 0 2 3 0 1\n4 0 5 6 0 1 7\n",
                "line 9: point 1 has 7 values; expected 6 (one per FIELDS entry and COUNT)");
  ExpectMessage("few.pcd", kPcdHeader + "1 0 2 3 0 1\n4 0 5\n",
                "line 9: point 1 has 3 values; expected 6 (one per FIELDS entry and COUNT)");
  // Values are read x, normal_x, y, normal_y, z, normal_z: normal_x is named before y.
  ExpectMessage("order.pcd", kPcdHeader + "1 0 2 3 0 1\n4 n y 6 0 1\n",
                "line 9: point 1 field 'normal_x' is 'n'; expected a number");
  ExpectMessage("inf.pcd", kPcdHeader + "1 0 2 3 0 1\n4 0 inf 6 0 1\n",
                "line 9: point 1 has y = inf; expected a finite number (NaN marks a dropped point)");
  ExpectMessage("inf_normal.pcd", kPcdHeader + "1 0 2 3 0 1\n4 0 5 6 -inf 1\n",
                "line 9: point 1 has a valid position but normal_y = -inf; expected a finite normal");
  ExpectMessage("float_range.pcd", kPcdHeader + "1 0 2 3 0 1\n4 1e39 5 6 0 1\n",
                "line 9: point 1 field 'normal_x' is '1e39'; expected a number");
  ExpectMessage("short.pcd", kPcdHeader + "1 0 2 3 0 1\n\n",
                "ascii PCD data ends after line 9 with 1 of the 2 points the header declares");
}

TEST(ReadPcdMessages, NanPointsAreDroppedInText) {
  const auto path = ScratchDir() / "nan.pcd";
  WriteBytes(path, kPcdHeader + "nan 0 2 3 0 1\n4 0 5 6 0 1\n");
  const CloudReadResult read = ReadPointCloudDetailed(path);
  EXPECT_EQ(read.dropped_nan_points, 1u);
  ASSERT_EQ(read.cloud.size(), 1u);
  EXPECT_EQ(read.cloud.points.col(0), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(read.cloud.normals.col(0), Eigen::Vector3d(0, 0, 1));
}

TEST(ReadXyzMessages, Lines) {
  ExpectMessage("garbage.xyz", "1 2 3\n4 5 6x\n", "line 2: z is '6x'; expected a number");
  ExpectMessage("first.xyz", "x y z\n1 2 3\n", "line 1: x is 'x'; expected a number (is this an XYZ text file?)");
  ExpectMessage("few.xyz", "1 2 3\n4,5\n", "line 2: point has 2 values; expected at least 3 (x y z)");
  ExpectMessage("one.xyz", "1 2 3\n4 # 5 6\n", "line 2: point has 1 value; expected at least 3 (x y z)");
  ExpectMessage("nan.xyz", "1 2 3\n4 nan 6\n", "line 2: y = nan; expected a finite coordinate");
  ExpectMessage("overflow.xyz", "1 2 3\n4 5 -1e400\n", "line 2: z is '-1e400'; expected a number");
}

// ------------------------------------------------------------ the window

// Awkward values (17 significant digits in text), seeded.
Eigen::Matrix3Xd MakePoints(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Matrix3Xd points(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      points(k, i) = rng.Uniform(-1.0, 1.0) * std::pow(10.0, static_cast<double>(rng.UniformInt(-7, 2)));
  }
  return points;
}

std::string Digits(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// 200k points (about 12 MB, a dozen windows) with lines of every length:
// Windows line ends, tabs, blank lines, and two lines longer than the window
// (1.5 MiB of spaces), so that lines and line ends straddle window boundaries.
TEST(ReadCloudWindow, LongAsciiFileReadsExactly) {
  constexpr Eigen::Index kPoints = 200'000;
  const Eigen::Matrix3Xd points = MakePoints(kPoints, 5);
  std::string body;
  for (Eigen::Index i = 0; i < kPoints; ++i) {
    const std::string pad(static_cast<std::size_t>(i % 7), ' ');
    if (i == 1000 || i == 150'000) body += std::string(3 << 19, ' ') + "\n";  // a blank line longer than the window
    body += pad + Digits(points(0, i)) + (i % 3 == 0 ? "\t" : " ") + Digits(points(1, i)) + " " + pad +
            Digits(points(2, i));
    if (i == 2000) body += std::string(3 << 19, ' ');  // trailing spaces longer than the window
    body += i % 5 == 0 ? "\r\n" : "\n";
  }
  const auto dir = ScratchDir();
  const std::string ply_header = "ply\nformat ascii 1.0\ncomment " + std::string(2 << 20, 'c') + "\nelement vertex " +
                                 std::to_string(kPoints) +
                                 "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  WriteBytes(dir / "long.ply", ply_header + body);
  WriteBytes(dir / "long.xyz", body);
  WriteBytes(dir / "long.pcd",
             "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH " + std::to_string(kPoints) + "\nDATA ascii\n" + body);
  for (const char* name : {"long.ply", "long.xyz", "long.pcd"}) {
    const PointCloud cloud = ReadPointCloud(dir / name);
    ASSERT_EQ(cloud.points.cols(), kPoints) << name;
    EXPECT_TRUE(cloud.points == points) << name;
  }
  // A bad value far into the file is reported on its own line.
  std::string bad = body;
  const std::size_t last_line = bad.rfind('\n', bad.size() - 2);
  bad.insert(last_line + 1, "1 2 oops\n");
  WriteBytes(dir / "bad.xyz", bad);
  EXPECT_THAT(ThrownMessage<FileError>([&] { ReadPointCloud(dir / "bad.xyz"); }),
              ::testing::HasSubstr(": line " + std::to_string(kPoints + 2) + ": "));  // + the two long blank lines
}

// A 28-byte record (x y z double, a float) does not divide the window: records straddle it.
TEST(ReadCloudWindow, BinaryRecordsStraddleTheWindow) {
  constexpr Eigen::Index kPoints = 100'000;
  const Eigen::Matrix3Xd points = MakePoints(kPoints, 6);
  for (const bool big_endian : {false, true}) {
    std::string bytes = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex " + std::to_string(kPoints) +
                        "\nproperty double x\nproperty double y\nproperty double z\nproperty float intensity\n"
                        "end_header\n";
    for (Eigen::Index i = 0; i < kPoints; ++i) {
      for (int k = 0; k < 3; ++k) Put(bytes, points(k, i), big_endian);
      Put(bytes, 0.5f, big_endian);
    }
    const auto path = ScratchDir() / "records.ply";
    WriteBytes(path, bytes);
    const PointCloud cloud = ReadPointCloud(path);
    EXPECT_TRUE(cloud.points == points) << "big endian " << big_endian;
  }
  std::string pcd =
      "FIELDS x y z intensity\nSIZE 8 8 8 4\nTYPE F F F F\nWIDTH " + std::to_string(kPoints) + "\nDATA binary\n";
  for (Eigen::Index i = 0; i < kPoints; ++i) {
    for (int k = 0; k < 3; ++k) Put(pcd, points(k, i), false);
    Put(pcd, 0.5f, false);
  }
  const auto path = ScratchDir() / "records.pcd";
  WriteBytes(path, pcd);
  EXPECT_TRUE(ReadPointCloud(path).points == points);
}

// The fast path (a vertex element of scalars only) and the generic path (the
// same element with a list property) read the same vertices, in every
// encoding, float and double, with normals.
TEST(ReadCloudWindow, BinaryFastPathAgreesWithGenericPath) {
  constexpr Eigen::Index kPoints = 50'000;
  const Eigen::Matrix3Xd points = MakePoints(kPoints, 7);
  const Eigen::Matrix3Xd normals = MakePoints(kPoints, 8);
  for (const bool big_endian : {false, true}) {
    for (const bool single : {false, true}) {
      std::string results[2];
      for (const bool with_list : {false, true}) {
        const char* type = single ? "float" : "double";
        std::string bytes =
            std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
            " 1.0\nelement vertex " + std::to_string(kPoints) + "\nproperty uchar red\nproperty " + type +
            " nx\nproperty " + type + " x\n" + (with_list ? "property list uchar int extra\n" : "") + "property " +
            type + " y\nproperty " + type + " ny\nproperty " + type + " z\nproperty " + type + " nz\nend_header\n";
        for (Eigen::Index i = 0; i < kPoints; ++i) {
          const auto put = [&](double v) {
            if (single) {
              Put(bytes, static_cast<float>(v), big_endian);
            } else {
              Put(bytes, v, big_endian);
            }
          };
          Put<std::uint8_t>(bytes, 7, big_endian);
          put(normals(0, i));
          put(points(0, i));
          if (with_list) {
            Put<std::uint8_t>(bytes, static_cast<std::uint8_t>(i % 3), big_endian);
            for (Eigen::Index j = 0; j < i % 3; ++j) Put<std::int32_t>(bytes, -1, big_endian);
          }
          put(points(1, i));
          put(normals(1, i));
          put(points(2, i));
          put(normals(2, i));
        }
        const auto path = ScratchDir() / (with_list ? "generic.ply" : "fast.ply");
        WriteBytes(path, bytes);
        const PointCloud cloud = ReadPointCloud(path);
        ASSERT_TRUE(cloud.has_normals());
        const Eigen::Matrix3Xd want_points = single ? Eigen::Matrix3Xd(points.cast<float>().cast<double>()) : points;
        const Eigen::Matrix3Xd want_normals = single ? Eigen::Matrix3Xd(normals.cast<float>().cast<double>()) : normals;
        EXPECT_TRUE(cloud.points == want_points) << "list " << with_list << " single " << single;
        EXPECT_TRUE(cloud.normals == want_normals) << "list " << with_list << " single " << single;
        results[with_list ? 1 : 0] = std::string(reinterpret_cast<const char*>(cloud.points.data()),
                                                 static_cast<std::size_t>(cloud.points.size()) * sizeof(double));
      }
      EXPECT_EQ(results[0], results[1]);
    }
  }
}

// A pipe has no size: it is read whole, then parsed the same way.
TEST(ReadCloudWindow, FifoReadsLikeAFile) {
  const auto dir = ScratchDir();
  const auto fifo = dir / "pipe.ply";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Eigen::Matrix3Xd points = MakePoints(20'000, 9);
  std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 20000\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n";
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    bytes += Digits(points(0, i)) + " " + Digits(points(1, i)) + " " + Digits(points(2, i)) + "\n";
  }
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
  const PointCloud cloud = ReadPointCloud(fifo);
  writer.join();
  EXPECT_TRUE(cloud.points == points);
}

// A header that declares far more vertices than the body holds allocates no
// more than the body could hold, and fails on the missing data.
TEST(ReadCloudWindow, LyingCountFailsOnTheData) {
  ExpectMessage("lying.ply",
                "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
                "property double z\nend_header\n1 2 3\n",
                "ascii PLY body ends after line 8: element 'vertex' has 1 of the 2000000000 items the header "
                "declares");
  ExpectMessage("lying.pcd", "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 2000000000\nDATA ascii\n1 2 3\n",
                "ascii PCD data ends after line 6 with 1 of the 2000000000 points the header declares");
}

// Hostile sizes found in review: none may size an allocation, and every one is a FileError.
TEST(ReadCloudWindow, AHugeBinaryListCountIsATruncatedBody) {
  // Over 1 MiB, so that the window does not already hold the rest of the file: the list count
  // 0xFFFFFFFF would have had the window grow to 16 GiB.
  const int pad = 400000;
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement pad " + std::to_string(pad) +
                             "\nproperty float v\nelement vertex 1\nproperty float x\nproperty float y\n"
                             "property float z\nproperty list uint int extra\nend_header\n";
  std::string body(static_cast<std::size_t>(pad) * 4, '\0');
  for (const float v : {1.0f, 2.0f, 3.0f}) Put(body, v, false);
  Put<std::uint32_t>(body, 0xFFFFFFFFu, false);
  const std::string file = header + body + std::string(64, '\0');
  ExpectMessage("huge_list.ply", file,
                "binary PLY body is truncated: element 'vertex' item 0 of 1 runs past the end of the file (" +
                    std::to_string(file.size()) + " bytes)");
}

TEST(ReadCloudWindow, AHugeAsciiPcdCountSizesNothing) {
  // 200 fields of COUNT 1000000 each: 2·10^8 tokens per point, claimed by a header of a few kB.
  // A table of one int per token would take 800 MB (and raise the peak resident set by as much).
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  std::string fields = "FIELDS x y z", sizes = "SIZE 4 4 4", types = "TYPE F F F", counts = "COUNT 1 1 1";
  for (int k = 0; k < 200; ++k) {
    fields += " f" + std::to_string(k);
    sizes += " 4";
    types += " F";
    counts += " 1000000";
  }
  ExpectMessage("huge_count.pcd", fields + "\n" + sizes + "\n" + types + "\n" + counts + "\nWIDTH 1\nDATA ascii\n1 2 3\n",
                "line 7: point 0 has 3 values; expected 200000003 (one per FIELDS entry and COUNT)");
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 100L * 1024) << "kB";  // the peak grew by less than 100 MiB
}

TEST(ReadCloudWindow, ARejectedFileLeavesNoDescriptorOpen) {
  // Rejected by its head after the stream had opened it (a 200 kB file, so not read to its end).
  const auto path = ScratchDir() / "not_a_cloud.ply";
  WriteBytes(path, "solid cube\n" + std::string(200000, 'x'));
  auto open_descriptors = [] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
    return n;
  };
  const std::size_t before = open_descriptors();
  for (int k = 0; k < 20; ++k) EXPECT_THROW(ReadPointCloud(path), FileError);
  EXPECT_EQ(open_descriptors(), before);
}

}  // namespace
}  // namespace grasp
