#include "grasp/core/record_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

std::string Errno() { return std::strerror(errno); }

}  // namespace

RecordLog::RecordLog(std::filesystem::path path, std::size_t max_bytes) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError(fmt::format("{}: cannot open the record log: {}", path_.string(), Errno()));
  try {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw FileError(fmt::format("{}: cannot stat: {}", path_.string(), Errno()));
    if (!S_ISREG(st.st_mode)) throw FileError(fmt::format("{}: the record log is not a regular file", path_.string()));
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size > max_bytes) {
      throw FileError(fmt::format("{}: {} bytes, more than a record log may hold ({})", path_.string(), size, max_bytes));
    }
    std::string bytes(size, '\0');
    std::size_t got = 0;
    while (got < size) {
      const ssize_t n = ::pread(fd_, bytes.data() + got, size - got, static_cast<off_t>(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw FileError(fmt::format("{}: cannot read the record log: {}", path_.string(), n < 0 ? Errno() : "short read"));
      got += static_cast<std::size_t>(n);
    }
    std::size_t start = 0;
    for (std::size_t end; (end = bytes.find('\n', start)) != std::string::npos; start = end + 1) {
      records_.emplace_back(bytes, start, end - start);
    }
    torn_bytes_ = size - start;
    if (torn_bytes_ > 0) {
      if (::ftruncate(fd_, static_cast<off_t>(start)) != 0 || ::fsync(fd_) != 0) {
        throw FileError(fmt::format("{}: cannot cut its torn last record ({} bytes): {}", path_.string(), torn_bytes_, Errno()));
      }
    }
    size_ = start;
    if (::lseek(fd_, static_cast<off_t>(size_), SEEK_SET) < 0) {
      throw FileError(fmt::format("{}: cannot seek: {}", path_.string(), Errno()));
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

RecordLog::~RecordLog() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordLog::Append(std::string_view record) {
  if (record.empty() || record.find('\n') != std::string_view::npos) {
    throw InvalidArgumentError(fmt::format("{}: a record must be one non-empty line", path_.string()));
  }
  if (broken_) throw FileError(fmt::format("{}: an earlier append failed; open the log again", path_.string()));
  std::string line;
  line.reserve(record.size() + 1);
  line.append(record).push_back('\n');
  std::size_t done = 0;
  const auto fail = [&](const std::string& what) {
    const std::string reason = Errno();
    broken_ = true;
    // Best effort: take the part written back off, so the file ends with a whole record again.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) (void)::fsync(fd_);
    throw FileError(fmt::format("{}: cannot {}: {}", path_.string(), what, reason));
  };
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("append a record");
    if (n == 0) {
      errno = EIO;
      fail("append a record");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) fail("flush a record to disk");
  size_ += line.size();
}

}  // namespace grasp
