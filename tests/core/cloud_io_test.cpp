#include "grasp/core/cloud_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "test_util.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using test::Put;
using test::ScratchDir;
using test::WriteBytes;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Awkward values: magnitudes from 1e-7 to 1e2 m, negative zero, a third, 0.1.
PointCloud MakeCloud(Eigen::Index n, std::uint64_t seed, bool with_normals) {
  Rng rng(seed);
  PointCloud cloud;
  cloud.points.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      cloud.points(k, i) = rng.Uniform(-1.0, 1.0) * std::pow(10.0, static_cast<double>(rng.UniformInt(-7, 2)));
    }
  }
  if (n > 0) cloud.points.col(0) << -0.0, 1.0 / 3.0, 0.1;
  if (with_normals) {
    cloud.normals.resize(3, n);
    for (Eigen::Index i = 0; i < n; ++i) cloud.normals.col(i) = rng.UnitVector();
  }
  return cloud;
}

// What a float32 file can hold of the values.
Eigen::Matrix3Xd AsFloat(const Eigen::Matrix3Xd& m) { return m.cast<float>().cast<double>(); }

double MaxDifference(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  if (a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  return a.cols() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

// Reading `path` throws FileError whose message starts with the path and contains `expected`.
void ExpectReadError(const std::filesystem::path& path, const std::string& expected) {
  EXPECT_THAT(ThrownMessage<FileError>([&] { ReadPointCloud(path); }),
              AllOf(StartsWith(path.string()), HasSubstr(expected)))
      << "file: " << path;
}

void ExpectContentError(const std::string& file_name, const std::string& content, const std::string& expected) {
  const auto path = ScratchDir() / file_name;
  WriteBytes(path, content);
  ExpectReadError(path, expected);
}

// ------------------------------------------------------------ round trips

struct WriteMode {
  const char* name;
  const char* extension;
  bool binary;
  bool single_precision;
  bool big_endian;
  bool holds_normals;
};

// Names the case in failure messages instead of dumping its bytes.
void PrintTo(const WriteMode& value, std::ostream* os) { *os << value.name; }

class CloudRoundTrip : public ::testing::TestWithParam<WriteMode> {};

TEST_P(CloudRoundTrip, ReadsBackExactlyWhatWasWritten) {
  const WriteMode& mode = GetParam();
  const PointCloud cloud = MakeCloud(200, 11, /*with_normals=*/true);
  const auto path = ScratchDir() / (std::string("cloud") + mode.extension);
  CloudWriteOptions options;
  options.binary = mode.binary;
  options.single_precision = mode.single_precision;
  options.big_endian = mode.big_endian;
  WritePointCloud(path, cloud, options);
  const CloudReadResult read = ReadPointCloudDetailed(path);
  // Exact: binary keeps the bits; text keeps 17 significant digits (enough to
  // identify a double) or the shortest digits of a float, and the reader
  // parses correctly rounded (std::from_chars) in the declared type.
  const Eigen::Matrix3Xd expected = mode.single_precision ? AsFloat(cloud.points) : cloud.points;
  ASSERT_EQ(read.cloud.size(), cloud.size());
  EXPECT_TRUE(read.cloud.points == expected) << "max difference " << MaxDifference(read.cloud.points, expected);
  EXPECT_EQ(read.declared_points, cloud.size());
  EXPECT_EQ(read.dropped_nan_points, 0u);
  if (mode.holds_normals) {
    const Eigen::Matrix3Xd expected_normals = mode.single_precision ? AsFloat(cloud.normals) : cloud.normals;
    ASSERT_TRUE(read.cloud.has_normals());
    EXPECT_TRUE(read.cloud.normals == expected_normals)
        << "max difference " << MaxDifference(read.cloud.normals, expected_normals);
  } else {
    EXPECT_FALSE(read.cloud.has_normals());
  }
}

TEST_P(CloudRoundTrip, WithoutNormalsAndEmpty) {
  const WriteMode& mode = GetParam();
  const auto dir = ScratchDir();
  CloudWriteOptions options;
  options.binary = mode.binary;
  options.single_precision = mode.single_precision;
  options.big_endian = mode.big_endian;
  options.write_normals = false;
  const PointCloud cloud = MakeCloud(5, 12, /*with_normals=*/true);
  WritePointCloud(dir / (std::string("no_normals") + mode.extension), cloud, options);
  const PointCloud read = ReadPointCloud(dir / (std::string("no_normals") + mode.extension));
  EXPECT_EQ(read.size(), 5u);
  EXPECT_EQ(read.normals.cols(), 0);

  WritePointCloud(dir / (std::string("empty") + mode.extension), PointCloud{}, options);
  EXPECT_TRUE(ReadPointCloud(dir / (std::string("empty") + mode.extension)).empty());
}

TEST_P(CloudRoundTrip, HeaderCommentsAreWrittenAndSkipped) {
  const WriteMode& mode = GetParam();
  const auto path = ScratchDir() / (std::string("commented") + mode.extension);
  CloudWriteOptions options;
  options.binary = mode.binary;
  options.single_precision = mode.single_precision;
  options.big_endian = mode.big_endian;
  options.comments = {"made by a test", "second line"};
  const PointCloud cloud = MakeCloud(3, 13, false);
  WritePointCloud(path, cloud, options);
  const std::string bytes = test::ReadBytes(path);
  const std::string prefix = std::string(mode.extension) == ".ply" ? "comment " : "# ";
  EXPECT_THAT(bytes, HasSubstr(prefix + "made by a test\n"));
  EXPECT_THAT(bytes, HasSubstr(prefix + "second line\n"));
  EXPECT_EQ(ReadPointCloud(path).size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, CloudRoundTrip,
                         ::testing::Values(WriteMode{"ply_ascii", ".ply", false, false, false, true},
                                           WriteMode{"ply_ascii_float", ".ply", false, true, false, true},
                                           WriteMode{"ply_binary", ".ply", true, false, false, true},
                                           WriteMode{"ply_binary_float", ".ply", true, true, false, true},
                                           WriteMode{"ply_big_endian", ".ply", true, false, true, true},
                                           WriteMode{"ply_big_endian_float", ".ply", true, true, true, true},
                                           WriteMode{"pcd_ascii", ".pcd", false, false, false, true},
                                           WriteMode{"pcd_ascii_float", ".pcd", false, true, false, true},
                                           WriteMode{"pcd_binary", ".pcd", true, false, false, true},
                                           WriteMode{"pcd_binary_float", ".pcd", true, true, false, true},
                                           WriteMode{"xyz", ".xyz", false, false, false, false},
                                           WriteMode{"xyz_upper_case_extension", ".XYZ", false, false, false, false}),
                         [](const ::testing::TestParamInfo<WriteMode>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(WritePointCloud, BinaryPlyLayoutIsAsDocumented) {
  const auto path = ScratchDir() / "layout.ply";
  PointCloud cloud;
  cloud.points.resize(3, 2);
  cloud.points << 1, 2, 3, 4, 5, 6;
  WritePointCloud(path, cloud, {.binary = true, .single_precision = true});
  const std::string bytes = test::ReadBytes(path);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  ASSERT_EQ(bytes.size(), header.size() + 2 * 3 * 4);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::string body;
  for (const float v : {1.0f, 3.0f, 5.0f, 2.0f, 4.0f, 6.0f}) Put(body, v, /*big_endian=*/false);
  EXPECT_EQ(bytes.substr(header.size()), body);
}

TEST(WritePointCloud, RejectsBadClouds) {
  const auto dir = ScratchDir();
  PointCloud nan_cloud;
  nan_cloud.points.resize(3, 2);
  nan_cloud.points << 0, 1, kNaN, 2, 3, 4;
  EXPECT_THROW(WritePointCloud(dir / "nan.ply", nan_cloud), DegenerateInputError);

  PointCloud mismatched = MakeCloud(4, 1, true);
  mismatched.normals.conservativeResize(3, 2);
  EXPECT_THROW(WritePointCloud(dir / "mismatch.pcd", mismatched), InvalidArgumentError);

  const PointCloud fine = MakeCloud(2, 1, false);
  EXPECT_THROW(WritePointCloud(dir / "comment.xyz", fine, {.comments = {"two\nlines"}}), InvalidArgumentError);

  PointCloud huge;
  huge.points.resize(3, 1);
  huge.points << 1e39, 0, 0;  // beyond the float32 range
  EXPECT_THROW(WritePointCloud(dir / "huge.ply", huge, {.binary = true, .single_precision = true}),
               InvalidArgumentError);

  EXPECT_THAT(ThrownMessage<FileError>([&] { WritePointCloud(dir / "no_such_dir" / "c.ply", fine); }),
              StartsWith((dir / "no_such_dir" / "c.ply").string()));
  EXPECT_THAT(ThrownMessage<FileError>([&] { WritePointCloud(dir / "c.txt", fine); }),
              AllOf(StartsWith((dir / "c.txt").string()), HasSubstr(".ply, .pcd or .xyz")));
}

// ------------------------------------------------------------ PLY written by hand

TEST(ReadPly, AsciiSkipsExtraPropertiesListsAndOtherElements) {
  const auto path = ScratchDir() / "colored.ply";
  WriteBytes(path,
             "ply\n"
             "format ascii 1.0\n"
             "comment made by hand\n"
             "obj_info scanner 7\n"
             "element face 2\n"
             "property list uchar int vertex_indices\n"
             "element vertex 3\n"
             "property float x\n"
             "property float y\n"
             "property float z\n"
             "property uchar red\n"
             "property uchar green\n"
             "property uchar blue\n"
             "property float intensity\n"
             "element edge 1\n"
             "property int vertex1\n"
             "property int vertex2\n"
             "end_header\n"
             "3 0 1 2\n"
             "4 0 1 2 0\n"
             "0.5 -1.25 2 255 0 128 0.75\n"
             "1e-3 2.5e+1 -0 0 0 0 1\n"
             "3 4 5 1 2 3 -7.5\n"
             "0 1\n");
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_FALSE(cloud.has_normals());
  Eigen::Matrix3Xd expected(3, 3);
  // float properties are parsed as float, so 1e-3 is the float nearest 0.001.
  expected << 0.5, static_cast<double>(1e-3f), 3, -1.25, 25, 4, 2, -0.0, 5;
  EXPECT_TRUE(cloud.points == expected) << cloud.points;
}

TEST(ReadPly, AsciiDoubleCoordinatesWithNormalsAndWindowsLineEnds) {
  const auto path = ScratchDir() / "double.ply";
  WriteBytes(path,
             "ply\r\n"
             "format ascii 1.0\r\n"
             "element vertex 2\r\n"
             "property double x\r\n"
             "property float64 y\r\n"
             "property double z\r\n"
             "property float32 nx\r\n"
             "property float ny\r\n"
             "property float nz\r\n"
             "end_header\r\n"
             "0.10000000000000001 0.33333333333333331 -2.5e-300 0 0 1\r\n"
             "+7 -8 9 1 0 0\r\n");
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points(0, 0), 0.1);
  EXPECT_EQ(cloud.points(1, 0), 1.0 / 3.0);
  EXPECT_EQ(cloud.points(2, 0), -2.5e-300);
  EXPECT_EQ(cloud.points.col(1), Eigen::Vector3d(7, -8, 9));
  ASSERT_TRUE(cloud.has_normals());
  EXPECT_EQ(cloud.normals.col(0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(cloud.normals.col(1), Eigen::Vector3d(1, 0, 0));
}

TEST(ReadPly, BinaryBigEndianWithFacesBeforeVertices) {
  std::string bytes =
      "ply\n"
      "format binary_big_endian 1.0\n"
      "element face 2\n"
      "property list uchar int vertex_indices\n"
      "element vertex 2\n"
      "property double x\n"
      "property uchar red\n"
      "property double y\n"
      "property double z\n"
      "property float32 intensity\n"
      "end_header\n";
  constexpr bool kBig = true;
  Put<std::uint8_t>(bytes, 3, kBig);
  for (const std::int32_t v : {0, 1, 1}) Put(bytes, v, kBig);
  Put<std::uint8_t>(bytes, 4, kBig);
  for (const std::int32_t v : {1, 0, 1, 0}) Put(bytes, v, kBig);
  const double coordinates[2][3] = {{0.1, -2.0, 1e-9}, {1.0 / 3.0, 4.5, -6.0}};
  for (const auto& p : coordinates) {
    Put(bytes, p[0], kBig);
    Put<std::uint8_t>(bytes, 200, kBig);
    Put(bytes, p[1], kBig);
    Put(bytes, p[2], kBig);
    Put(bytes, 0.5f, kBig);
  }
  const auto path = ScratchDir() / "big.ply";
  WriteBytes(path, bytes);
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(cloud.points.col(i), Eigen::Vector3d(coordinates[i][0], coordinates[i][1], coordinates[i][2]));
  }
}

TEST(ReadPly, BinaryLittleEndianWithEveryTypeAndAListInsideTheVertex) {
  std::string bytes =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "element vertex 2\n"
      "property char a\n"
      "property float x\n"
      "property short b\n"
      "property ushort c\n"
      "property list ushort float descriptor\n"
      "property float y\n"
      "property int d\n"
      "property uint e\n"
      "property int8 f\n"
      "property float z\n"
      "end_header\n";
  constexpr bool kLittle = false;
  const float coordinates[2][3] = {{1.5f, -2.25f, 3.0f}, {0.1f, 0.2f, 0.3f}};
  for (int i = 0; i < 2; ++i) {
    Put<std::int8_t>(bytes, -5, kLittle);
    Put(bytes, coordinates[i][0], kLittle);
    Put<std::int16_t>(bytes, -300, kLittle);
    Put<std::uint16_t>(bytes, 60000, kLittle);
    Put<std::uint16_t>(bytes, static_cast<std::uint16_t>(i + 2), kLittle);  // list length 2, then 3
    for (int k = 0; k < i + 2; ++k) Put(bytes, 9.0f, kLittle);
    Put(bytes, coordinates[i][1], kLittle);
    Put<std::int32_t>(bytes, -70000, kLittle);
    Put<std::uint32_t>(bytes, 4000000000u, kLittle);
    Put<std::int8_t>(bytes, 7, kLittle);
    Put(bytes, coordinates[i][2], kLittle);
  }
  const auto path = ScratchDir() / "types.ply";
  WriteBytes(path, bytes);
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(cloud.points(k, i), static_cast<double>(coordinates[i][k]));
  }
}

TEST(ReadPly, AsciiElementWithoutPropertiesTakesNoLines) {
  const auto path = ScratchDir() / "marker.ply";
  WriteBytes(path,
             "ply\nformat ascii 1.0\nelement marker 4\nelement vertex 1\nproperty double x\n"
             "property double y\nproperty double z\nend_header\n1 2 3\n");
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3d(1, 2, 3));
}

// ------------------------------------------------------------ PCD written by hand

TEST(ReadPcd, AsciiWithRgbDropsNanPoints) {
  const auto path = ScratchDir() / "organised.pcd";
  WriteBytes(path,
             "# .PCD v0.7 - Point Cloud Data file format\n"
             "VERSION 0.7\n"
             "FIELDS x y z rgb\n"
             "SIZE 4 4 4 4\n"
             "TYPE F F F F\n"
             "COUNT 1 1 1 1\n"
             "WIDTH 2\n"
             "HEIGHT 2\n"
             "VIEWPOINT 0 0 0 1 0 0 0\n"
             "POINTS 4\n"
             "DATA ascii\n"
             "0.5 0.25 0.125 4.2108e+06\n"
             "nan nan nan 4.2108e+06\n"
             "-1 2.5 3 4.2108e+06\n"
             "nan 0 0 0\n");
  const CloudReadResult read = ReadPointCloudDetailed(path);
  EXPECT_EQ(read.format, CloudFormat::kPcd);
  EXPECT_EQ(read.declared_points, 4u);
  EXPECT_EQ(read.dropped_nan_points, 2u);
  ASSERT_EQ(read.cloud.size(), 2u);
  EXPECT_EQ(read.cloud.points.col(0), Eigen::Vector3d(0.5, 0.25, 0.125));
  EXPECT_EQ(read.cloud.points.col(1), Eigen::Vector3d(-1, 2.5, 3));
}

TEST(ReadPcd, BinaryWithRgbCountedFieldNormalsAndNan) {
  std::string bytes =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z rgb histogram normal_x normal_y normal_z\n"
      "SIZE 4 4 4 4 4 8 8 8\n"
      "TYPE F F F U F F F F\n"
      "COUNT 1 1 1 1 3 1 1 1\n"
      "WIDTH 3\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 3\n"
      "DATA binary\n";
  constexpr bool kLittle = false;
  const float points[3][3] = {{0.1f, 0.2f, 0.3f}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, {-4, 5, -6}};
  const double normals[3][3] = {{0, 0, 1}, {kNaN, kNaN, kNaN}, {0.6, 0.8, 0}};
  for (int i = 0; i < 3; ++i) {
    for (const float v : points[i]) Put(bytes, v, kLittle);
    Put<std::uint32_t>(bytes, 0x00ff8000u, kLittle);
    for (int k = 0; k < 3; ++k) Put(bytes, 1.0f * static_cast<float>(k), kLittle);
    for (const double v : normals[i]) Put(bytes, v, kLittle);
  }
  const auto path = ScratchDir() / "binary.pcd";
  WriteBytes(path, bytes);
  const CloudReadResult read = ReadPointCloudDetailed(path);
  EXPECT_EQ(read.dropped_nan_points, 1u);
  ASSERT_EQ(read.cloud.size(), 2u);
  ASSERT_TRUE(read.cloud.has_normals());
  EXPECT_EQ(read.cloud.points.col(0), Eigen::Vector3d(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(read.cloud.points.col(1), Eigen::Vector3d(-4, 5, -6));
  EXPECT_EQ(read.cloud.normals.col(0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(read.cloud.normals.col(1), Eigen::Vector3d(0.6, 0.8, 0));
}

TEST(ReadPcd, DoubleFieldsAndOptionalHeaderLines) {
  // No VERSION, COUNT, HEIGHT, VIEWPOINT or POINTS: PCL's defaults apply.
  const auto path = ScratchDir() / "double.pcd";
  WriteBytes(path,
             "FIELDS x y z\n"
             "SIZE 8 8 8\n"
             "TYPE F F F\n"
             "WIDTH 2\n"
             "DATA ascii\n"
             "0.10000000000000001 -0.33333333333333331 1e-300\n"
             "\n"
             "1 2 3\n");
  const PointCloud cloud = ReadPointCloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3d(0.1, -1.0 / 3.0, 1e-300));
  EXPECT_EQ(cloud.points.col(1), Eigen::Vector3d(1, 2, 3));
}

// ------------------------------------------------------------ XYZ written by hand

TEST(ReadXyz, CommentsBlankLinesExtraColumnsAndSeparators) {
  const auto path = ScratchDir() / "scan.xyz";
  WriteBytes(path,
             "# exported by a scanner\n"
             "   \n"
             "1 2 3\n"
             "4.5\t-5.5\t6e-3 255 128 0   # colour columns are ignored\n"
             "7,8,9,0.5\r\n"
             "+1.5 -0 .25\n"
             "# trailing comment");
  const CloudReadResult read = ReadPointCloudDetailed(path);
  ASSERT_EQ(read.cloud.size(), 4u);
  EXPECT_EQ(read.declared_points, 4u);
  Eigen::Matrix3Xd expected(3, 4);
  expected << 1, 4.5, 7, 1.5, 2, -5.5, 8, -0.0, 3, 6e-3, 9, 0.25;
  EXPECT_TRUE(read.cloud.points == expected) << read.cloud.points;
  EXPECT_FALSE(read.cloud.has_normals());
}

TEST(ReadXyz, OnlyCommentsIsAnEmptyCloud) {
  const auto path = ScratchDir() / "none.xyz";
  WriteBytes(path, "# nothing measured\n\n");
  EXPECT_TRUE(ReadPointCloud(path).empty());
}

// ------------------------------------------------------------ bad input, every reader

TEST(ReadPointCloudErrors, MissingEmptyAndUnknown) {
  const auto dir = ScratchDir();
  for (const char* name : {"missing.ply", "missing.pcd", "missing.xyz"}) ExpectReadError(dir / name, "cannot open");
  for (const char* name : {"empty.ply", "empty.pcd", "empty.xyz"}) {
    WriteBytes(dir / name, "");
    ExpectReadError(dir / name, "empty");
  }
  WriteBytes(dir / "cloud.obj", "v 0 0 0\n");
  ExpectReadError(dir / "cloud.obj", "unknown point-cloud file extension");
  std::filesystem::create_directories(dir / "folder.ply");
  ExpectReadError(dir / "folder.ply", "directory");
}

const char* const kPlyXyzHeader =
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

TEST(ReadPlyErrors, HeaderProblems) {
  ExpectContentError("magic.ply", "plx\nformat ascii 1.0\n", "not a PLY file");
  ExpectContentError("binary_magic.ply", std::string("\x89PNG\r\n\x1a\n", 8), "not a PLY file");
  ExpectContentError("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "end_header");
  ExpectContentError("no_format.ply",
                     "ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n",
                     "no 'format' line");
  ExpectContentError("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unsupported PLY format");
  ExpectContentError("keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n",
                     "unknown PLY header keyword");
  ExpectContentError("orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "before any 'element'");
  ExpectContentError("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
                     "unknown PLY type");
  ExpectContentError("no_vertex.ply", "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n",
                     "no 'vertex' element");
  ExpectContentError("no_z.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
                     "no property 'z'");
  ExpectContentError("int_x.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\nproperty float z\n"
                     "end_header\n1 2 3\n",
                     "expected float or double");
  ExpectContentError("negative.ply", "ply\nformat ascii 1.0\nelement vertex -3\nproperty float x\nend_header\n",
                     "out of range");
  ExpectContentError("huge_count.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n",
                     "out of range");
  ExpectContentError("count_text.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n",
                     "expected 'element <name> <count>'");
  ExpectContentError("duplicate.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
                     "twice");
  ExpectContentError("partial_normals.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                     "property float nx\nend_header\n1 2 3 4\n",
                     "some of nx, ny, nz");
}

TEST(ReadPlyErrors, AsciiBodyProblems) {
  const std::string header = kPlyXyzHeader;
  ExpectContentError("short_data.ply", header + "1 2 3\n", "has 1 of the 2 items");
  ExpectContentError("few_values.ply", header + "1 2 3\n4 5\n", "line 9: vertex 1 has 2 values; property 'z'");
  ExpectContentError("many_values.ply", header + "1 2 3\n4 5 6 7\n", "line 9: vertex 1 has 4 values");
  ExpectContentError("text.ply", header + "1 2 3\n4 five 6\n", "property 'y' is 'five'; expected a float");
  ExpectContentError("nan.ply", header + "1 2 3\n4 nan 6\n", "line 9: vertex 1 has y = nan");
  ExpectContentError("inf.ply", header + "inf 2 3\n4 5 6\n", "vertex 0 has x = inf");
  ExpectContentError("bad_list.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                     "property float z\nproperty list uchar float descriptor\nend_header\n"
                     "1 2 3 5 0.5 0.5\n",
                     "list 'descriptor' declares 5 values but the line has 2 more");
}

TEST(ReadPlyErrors, BinaryBodyProblems) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  std::string truncated = header;
  for (int i = 0; i < 7; ++i) Put(truncated, 1.0f, false);  // 7 of 9 floats
  ExpectContentError("truncated.ply", truncated, "truncated");

  const std::string huge_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n";
  ExpectContentError("huge.ply", huge_header + std::string(48, '\0'), "declares 2000000000 items");

  std::string nan_body = header;
  for (const float v : {1.0f, 2.0f, 3.0f, 4.0f, std::numeric_limits<float>::quiet_NaN(), 6.0f, 7.0f, 8.0f, 9.0f}) {
    Put(nan_body, v, false);
  }
  ExpectContentError("nan_binary.ply", nan_body, "vertex 1 has y = nan");

  // A face list longer than the file, before the vertices.
  std::string list =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int vertex_indices\n"
      "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  Put<std::uint32_t>(list, 1000000000u, false);
  Put<std::int32_t>(list, 0, false);
  ExpectContentError("long_list.ply", list, "truncated");

  std::string negative_list =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list char int vertex_indices\nelement vertex 0\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  Put<std::int8_t>(negative_list, -1, false);
  ExpectContentError("negative_list.ply", negative_list, "negative length");
}

const char* const kPcdHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
    "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

TEST(ReadPcdErrors, HeaderProblems) {
  ExpectContentError("magic.pcd", "hello world\nFIELDS x y z\n", "not a PCD file");
  ExpectContentError("no_data.pcd", kPcdHeader, "no DATA line");
  ExpectContentError("compressed.pcd", std::string(kPcdHeader) + "DATA binary_compressed\n" + std::string(16, '\0'),
                     "binary_compressed is not supported");
  ExpectContentError("data_kind.pcd", std::string(kPcdHeader) + "DATA text\n", "unknown DATA kind");
  ExpectContentError("no_fields.pcd", "VERSION 0.7\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
                     "no FIELDS line");
  ExpectContentError("no_width.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA ascii\n1 2 3\n", "no WIDTH line");
  ExpectContentError("size_count.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
                     "SIZE has 2 entries for 3 FIELDS");
  ExpectContentError("points.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
                     "POINTS 3 does not match WIDTH 2 x HEIGHT 2");
  ExpectContentError("negative.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -2\nDATA ascii\n", "WIDTH must be");
  ExpectContentError("no_z.pcd", "FIELDS x y rgb\nSIZE 4 4 4\nTYPE F F U\nWIDTH 1\nDATA ascii\n1 2 3\n",
                     "no field 'z'");
  ExpectContentError("int_x.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
                     "expected TYPE F");
  ExpectContentError("size3.pcd", "FIELDS x y z\nSIZE 3 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
                     "expected 1, 2, 4 or 8");
  ExpectContentError("keyword.pcd", "FIELDS x y z\nSIZES 4 4 4\n", "unknown PCD header keyword");
  ExpectContentError("viewpoint.pcd", "FIELDS x y z\nVIEWPOINT 0 0 0\n", "VIEWPOINT must be 7 numbers");
}

TEST(ReadPcdErrors, BodyProblems) {
  ExpectContentError("short.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n", "with 1 of the 2 points");
  ExpectContentError("values.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n4 5\n", "point 1 has 2 values");
  ExpectContentError("text.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n4 5 six\n",
                     "field 'z' is 'six'; expected a number");
  ExpectContentError("inf.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n4 inf 6\n", "expected a finite number");
  std::string truncated = std::string(kPcdHeader) + "DATA binary\n";
  for (int i = 0; i < 5; ++i) Put(truncated, 1.0f, false);  // 5 of 6 floats
  ExpectContentError("truncated.pcd", truncated, "truncated");
  const std::string huge =
      "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 2000000000\nDATA binary\n" + std::string(24, '\0');
  ExpectContentError("huge.pcd", huge, "truncated");
  std::string nan_normal =
      "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nWIDTH 1\n"
      "DATA ascii\n1 2 3 nan nan nan\n";
  ExpectContentError("nan_normal.pcd", nan_normal, "valid position but normal_x = nan");
}

TEST(ReadXyzErrors, BadLines) {
  ExpectContentError("text.xyz", "1 2 3\n4 five 6\n", "line 2: y is 'five'; expected a number");
  ExpectContentError("few.xyz", "1 2 3\n4 5\n", "line 2: point has 2 values; expected at least 3");
  ExpectContentError("nan.xyz", "1 2 3\nnan 5 6\n", "line 2: x = nan; expected a finite coordinate");
  ExpectContentError("inf.xyz", "1 2 -inf\n", "line 1: z = -inf");
  ExpectContentError("binary.xyz", std::string("\x01\x02\x03\x00\xff", 5), "not a point-cloud text file: it holds binary data");
}

}  // namespace
}  // namespace grasp
