// The file rules of grasp/core/file_io.hpp: bounded reads that check the head
// first, atomic writes (temporary, fsync, rename), outputs that never name an
// input, and errors that keep their class when a caller adds context.
#include "grasp/core/file_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "test_util.hpp"

using grasp::testing::ThrownMessage;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::ReadBytes;
using test::ScratchDir;
using test::WriteBytes;

std::size_t FilesIn(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(ReadFileBytes, ReadsTheWholeFileAcrossChunks) {
  const auto dir = ScratchDir();
  std::string bytes(3 * (1 << 20) + 17, 'a');  // more than the 64 KiB head and several 1 MiB chunks
  for (std::size_t i = 0; i < bytes.size(); i += 4097) bytes[i] = static_cast<char>('a' + i % 26);
  WriteBytes(dir / "f.bin", bytes);
  EXPECT_EQ(ReadFileBytes(dir / "f.bin", "test"), bytes);
}

TEST(ReadFileBytes, RefusesALargeFileBeforeReadingIt) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "sparse.ply").close();
  fs::resize_file(dir / "sparse.ply", std::uintmax_t{2} << 30);  // 2 GiB, sparse: nothing is read
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes(dir / "sparse.ply", "point-cloud"); },
                                           "larger than the limit of 1 GiB"));
}

TEST(ReadFileBytes, StopsReadingADeviceAtTheLimit) {
  FileReadLimits limits;
  limits.max_bytes = 3 << 20;
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes("/dev/zero", "points", limits); },
                                           "/dev/zero: points file is larger"));
}

TEST(ReadFileBytes, ATextFormatRefusesBinaryDataInItsHead) {
  FileReadLimits limits;
  limits.text = true;
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes("/dev/zero", "points", limits); },
                                           "binary data (a NUL byte at offset 0)"));
}

TEST(ReadFileBytes, TheHeadCheckSeesTheFirstBytesAndCanRefuse) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "a.ply", "not a ply\n" + std::string(200000, 'x'));
  FileReadLimits limits;
  std::size_t seen = 0;
  limits.check_head = [&](std::string_view head) {
    seen = head.size();
    if (head.substr(0, 3) != "ply") throw FileError("refused");
  };
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes(dir / "a.ply", "mesh", limits); }, "refused"));
  EXPECT_EQ(seen, 64u * 1024u);
  WriteBytes(dir / "b.ply", "ply\n");  // shorter than the head: checked once at the end
  EXPECT_EQ(ReadFileBytes(dir / "b.ply", "mesh", limits), "ply\n");
  EXPECT_EQ(seen, 4u);
}

TEST(ReadFileBytes, MissingEmptyAndDirectoryAreOneLineErrorsNamingThePath) {
  const auto dir = ScratchDir();
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes(dir / "missing.xyz", "point-cloud"); },
                                           "missing.xyz: cannot open"));
  WriteBytes(dir / "empty.xyz", "");
  EXPECT_TRUE(
      ThrowsWithMessage<FileError>([&] { ReadFileBytes(dir / "empty.xyz", "point-cloud"); }, "empty (0 bytes)"));
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReadFileBytes(dir, "options"); }, "it is a directory"));
}

TEST(WriteFileAtomically, ReplacesTheFileAndLeavesNoTemporary) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "out.txt", "old");
  WriteFileAtomically(dir / "out.txt", "new contents", "test");
  EXPECT_EQ(ReadBytes(dir / "out.txt"), "new contents");
  EXPECT_EQ(FilesIn(dir), 1u);
}

TEST(WriteFileAtomically, AFullDiskIsAnError) {
  EXPECT_TRUE(
      ThrowsWithMessage<FileError>([] { WriteFileAtomically("/dev/full", "data", "test"); }, "/dev/full: writing"));
  WriteFileAtomically("/dev/null", "data", "test");  // a device that accepts is written in place
}

TEST(WriteFileAtomically, AMissingFolderOrADirectoryTargetIsAnError) {
  const auto dir = ScratchDir();
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { WriteFileAtomically(dir / "no" / "x.txt", "data", "test"); },
                                           "does not exist"));
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { WriteFileAtomically(dir, "data", "test"); }, "is a directory"));
  EXPECT_EQ(FilesIn(dir), 0u);
}

TEST(OutputFiles, RefusesAnOutputThatIsAnInputUnderAnotherName) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "in.ply", "ply\n");
  fs::create_symlink(dir / "in.ply", dir / "link.ply");
  OutputFiles outputs;
  outputs.AddInput(dir / "in.ply");
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { outputs.Add(dir / "." / "in.ply", "--output"); }, "is an input"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { outputs.Add(dir / "link.ply", "--mesh"); }, "--mesh"));
  EXPECT_EQ(ReadBytes(dir / "in.ply"), "ply\n");
}

TEST(OutputFiles, RefusesTwoOutputsInOneFile) {
  const auto dir = ScratchDir();
  OutputFiles outputs;
  outputs.Add(dir / "a.json", "--output");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { outputs.Add(dir / "sub" / ".." / "a.json", "--mesh"); },
                                                      "is also given as --output"));
}

TEST(OutputFiles, WithoutCommitNoOutputAppearsAndOldFilesStay) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "a.txt", "old a");
  {
    OutputFiles outputs;
    WriteFileAtomically(outputs.Add(dir / "a.txt", "--a"), "new a", "test");
    WriteFileAtomically(outputs.Add(dir / "b.txt", "--b"), "new b", "test");
    EXPECT_EQ(FilesIn(dir), 3u);  // a.txt and two temporaries
    // A failure here (an exception) leaves the scope without Commit().
  }
  EXPECT_EQ(ReadBytes(dir / "a.txt"), "old a");
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  EXPECT_EQ(FilesIn(dir), 1u);
}

TEST(OutputFiles, CommitRenamesEveryOutputAndKeepsTheExtension) {
  const auto dir = ScratchDir();
  OutputFiles outputs;
  const fs::path a = outputs.Add(dir / "a.ply", "--mesh");
  const fs::path b = outputs.Add(dir / "b.json", "--output");
  EXPECT_EQ(a.extension(), ".ply");  // writers that choose the format by extension still see it
  EXPECT_EQ(a.parent_path(), dir);   // same folder: the rename cannot cross file systems
  WriteFileAtomically(a, "A", "test");
  WriteFileAtomically(b, "B", "test");
  outputs.Commit();
  EXPECT_EQ(ReadBytes(dir / "a.ply"), "A");
  EXPECT_EQ(ReadBytes(dir / "b.json"), "B");
  EXPECT_EQ(FilesIn(dir), 2u);
}

TEST(OutputFiles, CommitFailsWhenAnOutputWasNeverWritten) {
  const auto dir = ScratchDir();
  OutputFiles outputs;
  outputs.Add(dir / "a.txt", "--a");
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { outputs.Commit(); }, "--a"));
  EXPECT_EQ(FilesIn(dir), 0u);
}

TEST(AtomicOutputStream, AnAbandonedStreamLeavesTheOldFile) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "trials.jsonl", "old run\n");
  {
    AtomicOutputStream out(dir / "trials.jsonl", "--output");
    out.stream() << "half of a new run\n";
  }
  EXPECT_EQ(ReadBytes(dir / "trials.jsonl"), "old run\n");
  EXPECT_EQ(FilesIn(dir), 1u);
  {
    AtomicOutputStream out(dir / "trials.jsonl", "--output");
    out.stream() << "a whole new run\n";
    out.Commit();
  }
  EXPECT_EQ(ReadBytes(dir / "trials.jsonl"), "a whole new run\n");
  EXPECT_EQ(FilesIn(dir), 1u);
}

TEST(AtomicOutputStream, RefusesAnInputAndReportsAFullDisk) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "config.yaml", "x: 1\n");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { AtomicOutputStream out(dir / "config.yaml", "--output", {dir / "config.yaml"}); }, "is an input"));
  AtomicOutputStream full("/dev/full", "--output");
  full.stream() << std::string(1 << 16, 'x');
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { full.Commit(); }, "--output /dev/full: write failed"));
}

TEST(RethrowWithContext, KeepsTheClassAndPrefixesOnce) {
  EXPECT_EQ(ThrownMessage<DegenerateInputError>([] {
              WithErrorContext("cloud.ply", [] { throw DegenerateInputError("all 5 points lie on one line"); });
            }),
            "cloud.ply: all 5 points lie on one line");
  EXPECT_EQ(ThrownMessage<FileError>(
                [] { WithErrorContext("cloud.ply", [] { throw FileError("cloud.ply: cannot open"); }); }),
            "cloud.ply: cannot open");  // already names it
  EXPECT_EQ(WithErrorContext("x", [] { return 7; }), 7);
}

TEST(QuoteForMessage, ShortensAndMakesPrintable) {
  EXPECT_EQ(QuoteForMessage("abc"), "'abc'");
  EXPECT_EQ(QuoteForMessage(std::string("a\0b\n", 4)), "'a?b?'");
  const std::string quoted = QuoteForMessage(std::string(10 << 20, 'x'));
  EXPECT_EQ(quoted, "'" + std::string(40, 'x') + "...'");
}

}  // namespace
}  // namespace grasp
