#pragma once
// A durable, append-only file of one-line records (JSONL): what a long run
// writes so that it can be killed at any moment and resumed.
//
// Each Append writes one whole line and fsyncs the file before it returns, so
// after a crash, a kill -9 or a power cut the file holds every record that an
// Append returned from, and at most the beginning of the next one. Opening
// the file again finds that torn tail (bytes after the last '\n') and cuts
// it off before anything is appended; the records before it are handed back.
// (The one exception to libgrasp's write-to-a-temporary rule, docs/cli.md:
// this file is the run's own state, grown in place by design.)
//
// Thread safety: one RecordLog per file and process, used by one thread.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace grasp {

class RecordLog {
 public:
  /// Opens (creating it when missing) the log at `path`. Lines are read back
  /// into records(); a last line without its '\n' is removed from the file
  /// (torn_bytes() says how many bytes). Throws FileError naming the path
  /// when it cannot be opened, read, cut or is not a regular file, and when
  /// it is larger than `max_bytes`.
  explicit RecordLog(std::filesystem::path path, std::size_t max_bytes = std::size_t{1} << 32);
  ~RecordLog();
  RecordLog(const RecordLog&) = delete;
  RecordLog& operator=(const RecordLog&) = delete;

  /// The whole lines found when the log was opened, without their '\n'.
  [[nodiscard]] const std::vector<std::string>& records() const { return records_; }
  /// Bytes of a torn last record cut off by the constructor (0: none).
  [[nodiscard]] std::size_t torn_bytes() const { return torn_bytes_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  /// Writes `record` and a '\n', then fsyncs. Throws InvalidArgumentError when
  /// `record` holds a '\n' or is empty, FileError naming the path when the
  /// write or the fsync fails; the part written is then taken back off (or,
  /// if that fails too, left as a torn record that the next open removes) and
  /// every later Append throws.
  void Append(std::string_view record);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<std::string> records_;
  std::size_t torn_bytes_ = 0;
  std::size_t size_ = 0;  // bytes of whole records in the file
  bool broken_ = false;
};

}  // namespace grasp
