#pragma once
// Helpers of the hardware suite: scratch folders and test images.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace grasp::test {

/// A fresh, empty folder named after the running test.
inline std::filesystem::path ScratchDir(const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("grasp_hw_") + info->test_suite_name() + "_" + info->name() + suffix;
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes a width × height PNG filled with (r, g, b).
inline void WriteSolidPng(const std::filesystem::path& path, int width, int height, int r, int g, int b) {
  const cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(b, g, r));  // OpenCV stores B, G, R
  ASSERT_TRUE(cv::imwrite(path.string(), bgr)) << path;
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

}  // namespace grasp::test
