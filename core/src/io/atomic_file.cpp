#include "adaseg/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace adaseg {

namespace {

std::string error_text(int error) { return std::strerror(error); }

// The permissions a newly created file would get (0666 less the umask), read once: mkstemp
// makes its file 0600, which would otherwise become the permissions of the result.
mode_t default_file_mode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty name");
  std::vector<char> name(path.begin(), path.end());
  const std::string suffix = ".tmp-XXXXXX";
  name.insert(name.end(), suffix.begin(), suffix.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    const int error = errno;
    throw std::runtime_error(path + ": cannot create a temporary file in " + folder_of(path) +
                             ": " + error_text(error));
  }
  temporary_ = name.data();
  ::fchmod(fd, default_file_mode());  // best effort: mode 0600 is still a usable file
  ::close(fd);
  out_.open(temporary_, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!out_) {
    ::unlink(temporary_.c_str());
    throw std::runtime_error(path + ": cannot open the temporary file " + temporary_);
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  ::unlink(temporary_.c_str());
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": writing failed (disk full?)");
  out_.close();
  if (out_.fail()) throw std::runtime_error(path_ + ": closing the temporary file failed");

  // Make the bytes durable before the rename makes them visible under the final name.
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw std::runtime_error(path_ + ": cannot reopen the temporary file " + temporary_ + ": " +
                             error_text(error));
  }
  const int sync_result = ::fsync(fd);
  const int sync_error = errno;
  ::close(fd);
  if (sync_result != 0 && sync_error != EINVAL && sync_error != EROFS)
    throw std::runtime_error(path_ + ": flushing to disk failed: " + error_text(sync_error));

  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    throw std::runtime_error(path_ + ": cannot rename " + temporary_ + " to it: " +
                             error_text(error));
  }
  committed_ = true;

  // Persist the rename itself; failing here loses nothing already visible.
  const int dir = ::open(folder_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace adaseg
