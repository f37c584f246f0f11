// The durable record log of grasp/core/record_log.hpp: whole records survive
// reopening, a torn last record is cut off (and only it), bad records and
// files that are not logs are refused by name.
#include "grasp/core/record_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "test_util.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using test::ReadBytes;
using test::ScratchDir;
using test::WriteBytes;

TEST(RecordLog, RecordsAppendedAreThereWhenOpenedAgain) {
  const fs::path path = ScratchDir() / "trials.jsonl";
  {
    RecordLog log(path);
    EXPECT_TRUE(log.records().empty());
    log.Append(R"({"trial":0})");
    log.Append(R"({"trial":1})");
  }
  EXPECT_EQ(ReadBytes(path), "{\"trial\":0}\n{\"trial\":1}\n");
  RecordLog again(path);
  EXPECT_THAT(again.records(), ElementsAre(R"({"trial":0})", R"({"trial":1})"));
  EXPECT_EQ(again.torn_bytes(), 0u);
  again.Append(R"({"trial":2})");
  EXPECT_EQ(ReadBytes(path), "{\"trial\":0}\n{\"trial\":1}\n{\"trial\":2}\n");
}

// What a kill -9 in the middle of a write leaves: the beginning of a record without its '\n'.
TEST(RecordLog, ATornLastRecordIsCutOffAndTheNextOneFollowsTheLastWholeRecord) {
  const fs::path path = ScratchDir() / "trials.jsonl";
  WriteBytes(path, "{\"trial\":0}\n{\"trial\":1}\n{\"tri");
  RecordLog log(path);
  EXPECT_THAT(log.records(), ElementsAre(R"({"trial":0})", R"({"trial":1})"));
  EXPECT_EQ(log.torn_bytes(), 5u);
  EXPECT_EQ(ReadBytes(path), "{\"trial\":0}\n{\"trial\":1}\n");
  log.Append(R"({"trial":2})");
  EXPECT_EQ(ReadBytes(path), "{\"trial\":0}\n{\"trial\":1}\n{\"trial\":2}\n");
}

TEST(RecordLog, RefusesARecordOfSeveralLinesAndAFolder) {
  const fs::path dir = ScratchDir();
  RecordLog log(dir / "log.jsonl");
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { log.Append("a\nb"); }, "one non-empty line"));
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { log.Append(""); }, "one non-empty line"));
  EXPECT_TRUE(testing::ThrowsWithMessage<FileError>([&] { RecordLog folder(dir); }, dir.string()));
  EXPECT_TRUE(testing::ThrowsWithMessage<FileError>([&] { RecordLog missing(dir / "no" / "log.jsonl"); }, "cannot open"));
}

TEST(RecordLog, ADeviceIsNotALog) {
  if (!fs::exists("/dev/full")) GTEST_FAIL() << "/dev/full is needed by this test";  // a device: appends would be lost
  EXPECT_TRUE(testing::ThrowsWithMessage<FileError>([] { RecordLog log("/dev/full"); }, "not a regular file"));
}

}  // namespace
}  // namespace grasp
