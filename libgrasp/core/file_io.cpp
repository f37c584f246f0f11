#include "grasp/core/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "grasp/core/error.hpp"
#include "io_util.hpp"

namespace grasp {
namespace {

constexpr std::size_t kHeadBytes = 64 * 1024;
constexpr std::size_t kChunkBytes = 64 * 1024;  // per read of a pipe or device
constexpr std::size_t kStreamChunkBytes = 1 << 20;  // per read of internal::ByteStream

std::string ErrnoText(int error) { return std::generic_category().message(error); }

// Closes a POSIX file descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// What a path names now.
enum class TargetKind { kMissing, kRegular, kDirectory, kOther };

TargetKind KindOf(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return TargetKind::kMissing;
  if (S_ISREG(st.st_mode)) return TargetKind::kRegular;
  if (S_ISDIR(st.st_mode)) return TargetKind::kDirectory;
  return TargetKind::kOther;
}

std::string FormatBytes(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t{1} << 30)) return fmt::format("{:.3g} GiB", static_cast<double>(bytes) / (1 << 30));
  if (bytes >= (std::uint64_t{1} << 20)) return fmt::format("{:.3g} MiB", static_cast<double>(bytes) / (1 << 20));
  return fmt::format("{} bytes", bytes);
}

// The folder a new file at `path` goes into must exist; a directory is no file.
void CheckWritableTarget(const std::filesystem::path& path, const std::string& what) {
  if (path.empty()) throw InvalidArgumentError(fmt::format("{}: empty path", what));
  if (KindOf(path) == TargetKind::kDirectory) {
    throw FileError(fmt::format("{}: is a directory, not a file", path.string()));
  }
  const std::filesystem::path parent = path.parent_path().empty() ? "." : path.parent_path();
  if (KindOf(parent) != TargetKind::kDirectory) {
    throw FileError(fmt::format("{}: cannot write {}: folder {} does not exist", path.string(), what, parent.string()));
  }
}

// Writes all bytes to fd, retrying short writes; false (errno set) on failure.
bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

void SyncParentFolder(const std::filesystem::path& path) {
  const std::filesystem::path parent = path.parent_path().empty() ? "." : path.parent_path();
  Fd dir{::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (dir.fd >= 0) ::fsync(dir.fd);  // best effort: the rename is already visible
}

void RenameOver(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int error = errno;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError(fmt::format("{}: cannot replace the file: {}", target.string(), ErrnoText(error)));
  }
  SyncParentFolder(target);
}

void CheckNotInput(const std::filesystem::path& input, const std::filesystem::path& output, const std::string& option) {
  if (SameFile(input, output)) {
    throw InvalidArgumentError(
        fmt::format("{} {}: is an input of this command; refusing to overwrite it", option, output.string()));
  }
}

// ---- temporaries removed when a terminating signal arrives ----
// Fixed slots, so that the signal handler touches nothing but lock-free
// atomics, a char array and unlink(2) (all async-signal-safe).
constexpr int kTemporarySlots = 64;
constexpr std::size_t kTemporaryPathMax = 4096;
struct TemporarySlot {
  std::atomic<bool> used{false};
  char path[kTemporaryPathMax] = {};
};
TemporarySlot g_temporaries[kTemporarySlots];
std::mutex g_temporaries_mutex;

extern "C" void RemoveTemporariesAndDie(int signal_number) {
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.used.load()) ::unlink(slot.path);
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

}  // namespace

namespace internal {

int RegisterTemporary(const std::filesystem::path& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  if (ec || absolute.size() >= kTemporaryPathMax) return -1;
  const std::lock_guard<std::mutex> lock(g_temporaries_mutex);
  for (int i = 0; i < kTemporarySlots; ++i) {
    if (!g_temporaries[i].used.load()) {
      std::memcpy(g_temporaries[i].path, absolute.c_str(), absolute.size() + 1);
      g_temporaries[i].used.store(true);
      return i;
    }
  }
  return -1;  // all slots taken: this temporary is not removed on a signal (it is on every other failure)
}

void UnregisterTemporary(int slot) {
  if (slot >= 0 && slot < kTemporarySlots) g_temporaries[slot].used.store(false);
}

std::filesystem::path TemporaryPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string name = fmt::format(".{}.{}-{}.tmp{}", target.filename().string(), ::getpid(), ++counter,
                                       target.extension().string());
  return target.parent_path() / name;
}

bool SyncFile(const std::filesystem::path& path) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  return file.fd >= 0 && ::fsync(file.fd) == 0;
}

}  // namespace internal

namespace internal {

ByteStream::ByteStream(std::string_view bytes)
    : memory_(bytes.data() != nullptr ? bytes : std::string_view("", 0)), end_(bytes.size()), size_(bytes.size()) {}

ByteStream::ByteStream(const std::filesystem::path& path, const char* what, const FileReadLimits& limits)
    : max_bytes_(limits.max_bytes), at_end_(false), name_(path.string()), what_(what) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) {
    const int error = errno;
    throw FileError(fmt::format("{}: cannot open {} file ({})", name_, what, ErrnoText(error)));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw FileError(fmt::format("{}: cannot read {} file", name_, what));
  if (S_ISDIR(st.st_mode)) throw FileError(fmt::format("{}: cannot open {} file: it is a directory", name_, what));
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<std::uint64_t>(st.st_size) > limits.max_bytes) {
    throw FileError(
        fmt::format("{}: {} file is larger than the limit of {}", name_, what, FormatBytes(limits.max_bytes)));
  }
  size_ = regular ? static_cast<std::uint64_t>(st.st_size) : 0;  // a pipe or device: unknown until its end
  fd_ = file.fd;
  file.fd = -1;
  // From here the stream owns the descriptor; a constructor that throws runs no destructor.
  try {
    ReadHead(regular, limits);
  } catch (...) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void ByteStream::ReadHead(bool regular, const FileReadLimits& limits) {
  const char* what = what_;
  // The head first, checked before anything else is read.
  buffer_.resize(regular ? static_cast<std::size_t>(std::min<std::uint64_t>(kHeadBytes, size_ + 1)) : kHeadBytes);
  while (end_ < kHeadBytes && Fill(kHeadBytes - end_)) {
  }
  if (end_ == 0) throw FileError(fmt::format("{}: {} file is empty (0 bytes)", name_, what));
  const std::string_view head(buffer_.data(), std::min(end_, kHeadBytes));
  if (limits.text && head.find('\0') != std::string_view::npos) {
    throw FileError(fmt::format("{}: not a {} text file: it holds binary data (a NUL byte at offset {})", name_, what,
                                head.find('\0')));
  }
  if (limits.check_head) limits.check_head(head);
  if (regular) {
    // Then a window of kStreamChunkBytes, or of the file's size (+1 byte to see its end) when that is smaller.
    buffer_.resize(
        std::max(buffer_.size(), static_cast<std::size_t>(std::min<std::uint64_t>(kStreamChunkBytes, size_ + 1))));
  } else {
    // A pipe or device is read whole now (from the descriptor already open:
    // reopening a FIFO would lose its writer), so that its size is known.
    while (Fill(kStreamChunkBytes)) {
    }
  }
}

ByteStream::~ByteStream() {
  if (fd_ >= 0) ::close(fd_);
}

bool ByteStream::Fill(std::size_t want) {
  if (at_end_) return false;
  if (begin_ > 0 && buffer_.size() - end_ < want) {  // move the window to the front
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  // Grow only when the room left holds neither `want` nor the rest of the
  // file by its size at open (+1 byte to see its end).
  const std::size_t room = buffer_.size() - end_;
  const std::uint64_t unread = size_ > read_ ? size_ - read_ : 0;
  if (room < want && room < unread + 1) buffer_.resize(end_ + std::max(want, kStreamChunkBytes));
  while (true) {
    const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      throw FileError(fmt::format("{}: cannot read {} file ({})", name_, what_, ErrnoText(error)));
    }
    if (n == 0) {
      at_end_ = true;
      size_ = read_;  // the file's true size, if it changed since it was opened
      ::close(fd_);
      fd_ = -1;
      return false;
    }
    end_ += static_cast<std::size_t>(n);
    read_ += static_cast<std::uint64_t>(n);
    if (read_ > max_bytes_) {
      throw FileError(
          fmt::format("{}: {} file is larger than the limit of {}", name_, what_, FormatBytes(max_bytes_)));
    }
    return true;
  }
}

std::string_view ByteStream::Peek(std::size_t n) {
  while (end_ - begin_ < n && Fill(n - (end_ - begin_))) {
  }
  return {data() + begin_, end_ - begin_};
}

std::uint64_t ByteStream::Skip(std::uint64_t n) {
  std::uint64_t skipped = 0;
  while (skipped < n) {
    const std::string_view window = Peek(1);
    if (window.empty()) break;
    const auto take = static_cast<std::size_t>(std::min<std::uint64_t>(window.size(), n - skipped));
    Consume(take);
    skipped += take;
  }
  return skipped;
}

bool ByteStream::NextLine(std::string_view& line) {
  std::size_t searched = 0;  // bytes of the window known to hold no '\n'
  while (true) {
    const char* base = data() + begin_;
    const std::size_t available = end_ - begin_;
    const void* found = searched < available ? std::memchr(base + searched, '\n', available - searched) : nullptr;
    if (found != nullptr || (!Fill(kStreamChunkBytes) && (end_ - begin_) == available)) {
      base = data() + begin_;  // Fill may have moved the window
      if (found == nullptr && available == 0) return false;
      const std::size_t length =
          found != nullptr ? static_cast<std::size_t>(static_cast<const char*>(found) - base) : available;
      line = std::string_view(base, length);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      Consume(found != nullptr ? length + 1 : length);
      ++line_number_;
      return true;
    }
    searched = available;
  }
}

}  // namespace internal

std::string ReadFileBytes(const std::filesystem::path& path, const char* what, const FileReadLimits& limits) {
  const std::string name = path.string();
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) {
    const int error = errno;
    throw FileError(fmt::format("{}: cannot open {} file ({})", name, what, ErrnoText(error)));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw FileError(fmt::format("{}: cannot read {} file", name, what));
  if (S_ISDIR(st.st_mode)) throw FileError(fmt::format("{}: cannot open {} file: it is a directory", name, what));
  const bool regular = S_ISREG(st.st_mode);
  const auto too_large = [&] {
    return FileError(fmt::format("{}: {} file is larger than the limit of {}", name, what, FormatBytes(limits.max_bytes)));
  };
  if (regular && static_cast<std::uint64_t>(st.st_size) > limits.max_bytes) throw too_large();

  std::string bytes;
  if (regular) bytes.reserve(static_cast<std::size_t>(st.st_size) + 1);  // + 1: the read that sees the end
  bool head_checked = false;
  const auto check_head = [&] {
    head_checked = true;
    const std::string_view head = std::string_view(bytes).substr(0, kHeadBytes);
    if (limits.text && head.find('\0') != std::string_view::npos) {
      throw FileError(fmt::format("{}: not a {} text file: it holds binary data (a NUL byte at offset {})", name, what,
                                  head.find('\0')));
    }
    if (limits.check_head) limits.check_head(head);
  };
  // Straight into the string (no staging buffer): the head first, so that it
  // is checked before the rest; then a regular file's remaining size (+1 to
  // see its end), or chunks of a pipe or device.
  while (true) {
    std::size_t want = kHeadBytes - bytes.size();
    if (head_checked) {
      const std::size_t remaining =
          regular && static_cast<std::size_t>(st.st_size) > bytes.size() ? static_cast<std::size_t>(st.st_size) - bytes.size() : 0;
      // The one byte more that was reserved sees the end of a regular file
      // without growing the string (a 64 KiB read there used to double its
      // capacity and copy the whole file).
      const bool room = bytes.size() < bytes.capacity();
      want = remaining > 0 ? remaining + 1 : regular && room ? bytes.capacity() - bytes.size() : kChunkBytes;
    }
    const std::size_t old_size = bytes.size();
    bytes.resize(old_size + want);
    const ssize_t n = ::read(file.fd, bytes.data() + old_size, want);
    bytes.resize(old_size + static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      throw FileError(fmt::format("{}: cannot read {} file ({})", name, what, ErrnoText(error)));
    }
    if (n == 0) break;
    if (bytes.size() > limits.max_bytes) throw too_large();
    if (!head_checked && bytes.size() >= kHeadBytes) check_head();
  }
  if (bytes.empty()) throw FileError(fmt::format("{}: {} file is empty (0 bytes)", name, what));
  if (!head_checked) check_head();
  return bytes;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes, const char* what) {
  CheckWritableTarget(path, what);
  const std::string name = path.string();
  if (KindOf(path) == TargetKind::kOther) {
    // /dev/stdout, /dev/null, a FIFO: no rename possible; write in place and check every write.
    Fd out{::open(path.c_str(), O_WRONLY | O_CLOEXEC)};
    if (out.fd < 0) {
      const int error = errno;
      throw FileError(fmt::format("{}: cannot open for writing the {} file ({})", name, what, ErrnoText(error)));
    }
    if (!WriteAll(out.fd, bytes)) {
      const int error = errno;
      throw FileError(fmt::format("{}: writing the {} file failed ({})", name, what, ErrnoText(error)));
    }
    return;
  }
  const std::filesystem::path temporary = internal::TemporaryPathFor(path);
  const internal::TemporaryRegistration registration(temporary);
  Fd out{::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666)};
  if (out.fd < 0) {
    const int error = errno;
    throw FileError(fmt::format("{}: cannot create the {} file ({})", name, what, ErrnoText(error)));
  }
  const bool ok = WriteAll(out.fd, bytes) && ::fsync(out.fd) == 0;
  const int error = errno;
  const bool closed = ::close(out.fd) == 0;
  out.fd = -1;
  if (!ok || !closed) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError(fmt::format("{}: writing the {} file failed ({}); the old file, if any, is unchanged", name, what,
                                ErrnoText(ok ? EIO : error)));
  }
  RenameOver(temporary, path);
}

void RemoveTemporariesOnSignals() {
  struct sigaction action {};
  action.sa_handler = RemoveTemporariesAndDie;
  sigemptyset(&action.sa_mask);
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal_number, &action, nullptr);
}

bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) {
    return std::filesystem::equivalent(a, b, ec);
  }
  const auto ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) return a.lexically_normal() == b.lexically_normal();
  const auto cb = std::filesystem::weakly_canonical(b, ec);
  if (ec) return a.lexically_normal() == b.lexically_normal();
  return ca == cb;
}

// ---- OutputFiles ----

OutputFiles::~OutputFiles() {
  for (const Entry& e : entries_) {
    if (!committed_ && !e.temporary.empty()) {
      std::error_code ignored;
      std::filesystem::remove(e.temporary, ignored);
    }
    internal::UnregisterTemporary(e.signal_slot);
  }
}

void OutputFiles::AddInput(const std::filesystem::path& path) {
  if (!path.empty()) inputs_.push_back(path);
}

std::filesystem::path OutputFiles::Add(const std::filesystem::path& path, const std::string& option) {
  GRASP_CHECK(!committed_, "OutputFiles::Add after Commit");
  if (path.empty()) return {};
  for (const auto& input : inputs_) CheckNotInput(input, path, option);
  for (const Entry& e : entries_) {
    if (SameFile(e.target, path)) {
      throw InvalidArgumentError(
          fmt::format("{} {}: is also given as {}; each output needs its own file", option, path.string(), e.option));
    }
  }
  CheckWritableTarget(path, "output");
  Entry entry{path, {}, option, -1};
  if (KindOf(path) != TargetKind::kOther) {
    entry.temporary = internal::TemporaryPathFor(path);
    entry.signal_slot = internal::RegisterTemporary(entry.temporary);
  }
  entries_.push_back(entry);
  return entry.temporary.empty() ? entry.target : entry.temporary;
}

void OutputFiles::Commit() {
  GRASP_CHECK(!committed_, "OutputFiles::Commit twice");
  // First make sure every temporary exists and is on disk, then rename: a
  // failure before the first rename leaves every old output untouched.
  for (const Entry& e : entries_) {
    if (e.temporary.empty()) continue;
    if (KindOf(e.temporary) != TargetKind::kRegular) {
      throw FileError(fmt::format("{} {}: the output was not written", e.option, e.target.string()));
    }
    if (!internal::SyncFile(e.temporary)) {
      throw FileError(fmt::format("{} {}: cannot flush the file to disk", e.option, e.target.string()));
    }
  }
  for (Entry& e : entries_) {
    if (!e.temporary.empty()) RenameOver(e.temporary, e.target);
    internal::UnregisterTemporary(e.signal_slot);
    e.signal_slot = -1;
  }
  committed_ = true;
}

// ---- AtomicOutputStream ----

AtomicOutputStream::AtomicOutputStream(const std::filesystem::path& path, const std::string& option,
                                       const std::vector<std::filesystem::path>& inputs)
    : target_(path), option_(option) {
  for (const auto& input : inputs) CheckNotInput(input, path, option);
  CheckWritableTarget(path, "output");
  if (KindOf(path) != TargetKind::kOther) {
    temporary_ = internal::TemporaryPathFor(path);
    signal_slot_ = internal::RegisterTemporary(temporary_);
  }
  const std::filesystem::path& open_path = temporary_.empty() ? target_ : temporary_;
  out_.open(open_path, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError(fmt::format("{} {}: cannot open for writing", option_, target_.string()));
}

AtomicOutputStream::~AtomicOutputStream() {
  if (!committed_ && !temporary_.empty()) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
  internal::UnregisterTemporary(signal_slot_);
}

void AtomicOutputStream::Commit() {
  GRASP_CHECK(!committed_, "AtomicOutputStream::Commit twice");
  out_.close();
  if (!out_) throw FileError(fmt::format("{} {}: write failed", option_, target_.string()));
  if (!temporary_.empty()) {
    if (!internal::SyncFile(temporary_)) {
      throw FileError(fmt::format("{} {}: cannot flush the file to disk", option_, target_.string()));
    }
    RenameOver(temporary_, target_);
  }
  internal::UnregisterTemporary(signal_slot_);
  signal_slot_ = -1;
  committed_ = true;
}

}  // namespace grasp
