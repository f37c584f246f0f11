#pragma once
// Files in and out, by the rules that every libgrasp reader and writer and
// every `grasp` command keeps (docs/cli.md, "Files"):
//
// Reading
//  - a size limit, checked on a regular file before anything is allocated and
//    while reading from a pipe or a device (so /dev/zero ends with an error,
//    not with bad_alloc);
//  - the first bytes are checked (a format's magic line, or "no NUL bytes" for
//    a text format) before the rest of the file is read;
//  - every error is a FileError whose message starts with the path.
//
// Writing
//  - bytes go to a temporary file in the target's folder (".NAME.PID-N.tmpEXT",
//    so a writer that picks its format from the extension still sees it), are
//    flushed and fsync'd, and the temporary is renamed over the target only
//    when it is complete. A failed write (disk full, EIO, a missing folder)
//    removes the temporary and leaves an old target untouched;
//  - a target that exists and is not a regular file (/dev/stdout, /dev/null,
//    a FIFO) is written in place, every write and the final flush checked, so
//    /dev/full is an error, never a silent loss;
//  - OutputFiles commits several outputs of one command together and refuses
//    an output that is one of the command's inputs or another output.
//
// Thread safety: the functions are reentrant; one OutputFiles or
// AtomicOutputStream object is used by one thread at a time.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace grasp {

/// Default limit of a data file (clouds, meshes, images): 1 GiB.
inline constexpr std::uint64_t kMaxDataFileBytes = std::uint64_t{1} << 30;
/// Default limit of a text file written by hand (YAML, JSON, points files): 64 MiB.
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t{64} << 20;

struct FileReadLimits {
  /// Larger files are refused before they are read.
  std::uint64_t max_bytes = kMaxDataFileBytes;
  /// A text format: a NUL byte in the first 64 KiB is refused as "binary data".
  bool text = false;
  /// Called with the first bytes (up to 64 KiB, fewer for a shorter file)
  /// before the rest is read; throws to refuse the file (a wrong magic line).
  std::function<void(std::string_view head)> check_head;
};

/// The whole file. Throws FileError "<path>: …" when it is missing, a
/// directory, unreadable, empty (0 bytes), larger than `limits.max_bytes`, or
/// refused by the head check. `what` names the kind of file ("point-cloud").
std::string ReadFileBytes(const std::filesystem::path& path, const char* what, const FileReadLimits& limits = {});

/// Writes `bytes` to `path` by the rule above. Throws FileError naming the path.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes, const char* what);

/// For programs (the `grasp` CLI calls it first): SIGINT, SIGTERM and SIGHUP
/// remove the temporaries of unfinished outputs (OutputFiles,
/// AtomicOutputStream, WriteFileAtomically), then end the process by the same
/// signal — so an interrupted `sim trial` leaves no temporary behind and the
/// old output untouched. A library user who handles these signals keeps its own.
void RemoveTemporariesOnSignals();

/// True when two paths name the same file: the same inode when both exist,
/// else the same path after resolving the existing part (symlinks, "..").
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

/// The output files of one command, written to temporaries and committed
/// together, so that a command that fails leaves no output behind and no old
/// output damaged:
///
///   OutputFiles outputs;
///   outputs.AddInput(cloud_path);
///   const auto mesh_tmp = outputs.Add(mesh_path, "--mesh");     // checks now
///   const auto json_tmp = outputs.Add(json_path, "--output");
///   WriteMesh(mesh_tmp, mesh);   // any writer of libgrasp
///   ...
///   outputs.Commit();            // renames both; the destructor removes temporaries otherwise
class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// An input of the command: no output may name the same file. Empty paths are ignored.
  void AddInput(const std::filesystem::path& path);

  /// Declares the output `path` given by `option` (for messages, e.g.
  /// "--output") and returns the path to write it to: a temporary beside it,
  /// or `path` itself when it exists and is not a regular file; an empty path
  /// (an optional output not asked for) is ignored and returns "". Throws
  /// InvalidArgumentError when it names an input or an earlier output, and
  /// FileError when its folder does not exist or it is a directory.
  std::filesystem::path Add(const std::filesystem::path& path, const std::string& option);

  /// Flushes each temporary to disk and renames it over its target, in the
  /// order added. Throws FileError naming the target on failure.
  void Commit();

 private:
  struct Entry {
    std::filesystem::path target;
    std::filesystem::path temporary;  // empty: written in place
    std::string option;
    int signal_slot = -1;  // internal::RegisterTemporary
  };
  std::vector<std::filesystem::path> inputs_;
  std::vector<Entry> entries_;
  bool committed_ = false;
};

/// One output written as a stream (the JSONL of a long run) by the same rule:
/// stream() writes to a temporary, Commit() checks, fsyncs and renames it; an
/// object destroyed without Commit() removes the temporary.
class AtomicOutputStream {
 public:
  /// Opens the temporary. Throws InvalidArgumentError when `path` names one
  /// of `inputs`, FileError naming `path` (as `option`) when it cannot be opened.
  AtomicOutputStream(const std::filesystem::path& path, const std::string& option,
                     const std::vector<std::filesystem::path>& inputs = {});
  ~AtomicOutputStream();
  AtomicOutputStream(const AtomicOutputStream&) = delete;
  AtomicOutputStream& operator=(const AtomicOutputStream&) = delete;

  std::ostream& stream() { return out_; }
  /// Throws FileError when a write failed.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;  // empty: written in place
  std::string option_;
  std::ofstream out_;
  int signal_slot_ = -1;  // internal::RegisterTemporary
  bool committed_ = false;
};

namespace internal {
/// The temporary's name for `target`: ".NAME.PID-N.tmpEXT" in the same folder.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& target);
/// fsync of the file at `path` (opened read-only); false on failure.
bool SyncFile(const std::filesystem::path& path);
/// Adds a temporary to what RemoveTemporariesOnSignals' handler removes;
/// returns its slot (-1 when the 64 slots are taken or the path is too long).
int RegisterTemporary(const std::filesystem::path& path);
/// Forgets a slot of RegisterTemporary (-1: nothing).
void UnregisterTemporary(int slot);
/// RegisterTemporary for a scope.
class TemporaryRegistration {
 public:
  explicit TemporaryRegistration(const std::filesystem::path& path) : slot_(RegisterTemporary(path)) {}
  ~TemporaryRegistration() { UnregisterTemporary(slot_); }
  TemporaryRegistration(const TemporaryRegistration&) = delete;
  TemporaryRegistration& operator=(const TemporaryRegistration&) = delete;

 private:
  int slot_;
};
}  // namespace internal

}  // namespace grasp
