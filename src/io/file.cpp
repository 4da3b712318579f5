// SPDX-License-Identifier: GPL-3.0-or-later
/// @file file.cpp
/// Reading input files under the shared rules, and writing outputs atomically: every
/// output goes to a temporary in the target's directory and is renamed into place only
/// when complete, so a failure or a signal never leaves a partial file behind.
///
/// Temporaries are unnamed (O_TMPFILE) while they are written, so a process killed while
/// writing leaves nothing; they get a name (".<file>.tmp.<pid>.<n>") only for the moment
/// between linking them into the directory and renaming them onto the target. A name of
/// that pattern left by a process that no longer exists is removed on the next write of
/// the same file.
#include "file.h"

#include "text.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace specsimp {

namespace io_detail {

std::string read_file_bytes(const std::string& path) {
  // O_NONBLOCK: opening a FIFO without a writer must not block; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(path, "cannot open file: " + errno_message(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    fail(path, "cannot read file: " + errno_message(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) fail(path, "is a directory, not a file");
    fail(path, "is not a regular file (a device, FIFO or socket cannot be read as a mesh)");
  }
  const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
  if (size > kMaxInputBytes) {
    ::close(fd);
    fail(path, "file is " + std::to_string(size) + " bytes, larger than the " +
                   std::to_string(kMaxInputBytes >> 30) + " GiB limit");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(path, "cannot read file: " + errno_message(err));
    }
    if (n == 0) break;  // the file shrank while being read: keep what is there
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(got);
  return bytes;
}

}  // namespace io_detail

namespace {

using io_detail::errno_message;

InputError write_error(const std::string& path, const std::string& what) {
  return InputError("cannot write " + path + ": " + what);
}

/// Directory part ("" or ending in '/') and file name of a path.
std::pair<std::string, std::string> split_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return {"", path};
  return {path.substr(0, slash + 1), path.substr(slash + 1)};
}

/// The file an output path names: a symbolic link is followed to the regular file it
/// names (so the link stays a link). Throws unless the result may be replaced.
std::string resolve_output(const std::string& path) {
  const auto [dir, base] = split_path(path);
  if (base.empty() || base == "." || base == "..") throw write_error(path, "is a directory");
  const std::string directory = dir.empty() ? "." : dir;
  auto check_directory_writable = [&] {
    if (::access(directory.c_str(), W_OK) != 0)
      throw write_error(path, "directory is not writable");
  };
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) != 0) {
    if (errno != ENOENT) throw write_error(path, errno_message(errno));
    struct stat dst {};
    if (::stat(directory.c_str(), &dst) != 0 || !S_ISDIR(dst.st_mode))
      throw write_error(path, "no such directory");
    check_directory_writable();
    return path;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw write_error(path, "is a dangling symbolic link");
  if (S_ISDIR(st.st_mode)) throw write_error(path, "is a directory");
  if (!S_ISREG(st.st_mode))
    throw write_error(path, "exists and is not a regular file (a device, FIFO or socket)");
  if (!S_ISLNK(lst.st_mode)) {
    check_directory_writable();
    return path;
  }
  char* real = ::realpath(path.c_str(), nullptr);
  if (!real) throw write_error(path, errno_message(errno));
  std::string target(real);
  std::free(real);
  return resolve_output(target);
}

/// Removes ".<base>.tmp.<pid>.<n>" files in `dir` whose process no longer runs.
void remove_stale_temporaries(const std::string& dir, const std::string& base) {
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return;
  const std::string prefix = "." + base + ".tmp.";
  while (const dirent* entry = ::readdir(d)) {
    const std::string_view name(entry->d_name);
    if (name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = name.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    long long pid = 0;
    if (dot == std::string_view::npos || !io_detail::parse_integer(rest.substr(0, dot), &pid) ||
        pid <= 0 || pid > INT_MAX)
      continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    ::unlink((dir + std::string(name)).c_str());
  }
  ::closedir(d);
}

/// One output being written: its target, and the temporary holding its contents.
class PendingFile {
 public:
  explicit PendingFile(const std::string& path) : path_(path), target_(resolve_output(path)) {}
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  PendingFile(PendingFile&& o) noexcept
      : path_(std::move(o.path_)),
        target_(std::move(o.target_)),
        temp_(std::move(o.temp_)),
        fd_(o.fd_) {
    o.fd_ = -1;
    o.temp_.clear();
  }
  ~PendingFile() { abandon(); }

  /// Writes the contents to an unnamed (or, where unsupported, a named) temporary.
  void write(const std::string& contents) {
    const auto [dir, base] = split_path(target_);
    remove_stale_temporaries(dir, base);
#ifdef O_TMPFILE
    fd_ = ::open(dir.empty() ? "." : dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
#endif
    if (fd_ < 0) open_named(dir, base);
    const char* p = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(errno);
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail(errno);
  }

  /// Gives the temporary a name beside the target (an unnamed one is linked in).
  void name() {
    if (!temp_.empty()) return;
    const auto [dir, base] = split_path(target_);
    const std::string fd_link = "/proc/self/fd/" + std::to_string(fd_);
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const std::string temp = temp_name(dir, base);
      if (::linkat(AT_FDCWD, fd_link.c_str(), AT_FDCWD, temp.c_str(), AT_SYMLINK_FOLLOW) == 0) {
        temp_ = temp;
        return;
      }
      if (errno != EEXIST) fail(errno);
    }
    fail(EEXIST);
  }

  /// Renames the named temporary onto the target.
  void commit() {
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) fail(errno);
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
    temp_.clear();
  }

  /// Closes and removes the temporary, if any.
  void abandon() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temp_.empty()) ::unlink(temp_.c_str());
    temp_.clear();
  }

 private:
  static constexpr int kAttempts = 100;

  static std::string temp_name(const std::string& dir, const std::string& base) {
    static std::atomic<unsigned> counter{0};
    return dir + "." + base + ".tmp." + std::to_string(::getpid()) + "." +
           std::to_string(counter.fetch_add(1));
  }

  void open_named(const std::string& dir, const std::string& base) {
    for (int attempt = 0; attempt < kAttempts && fd_ < 0; ++attempt) {
      temp_ = temp_name(dir, base);
      fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ < 0 && errno != EEXIST) {
        temp_.clear();
        fail(errno);
      }
    }
    if (fd_ < 0) {
      temp_.clear();
      fail(EEXIST);
    }
  }

  [[noreturn]] void fail(int err) {
    abandon();
    throw write_error(path_, errno_message(err));
  }

  std::string path_;    ///< as given (for messages)
  std::string target_;  ///< the regular file replaced
  std::string temp_;    ///< named temporary, or empty
  int fd_ = -1;
};

}  // namespace

void check_output_path(const std::string& path) { resolve_output(path); }

void write_files_atomic(const std::vector<FileContents>& files) {
  std::vector<PendingFile> pending;
  pending.reserve(files.size());
  for (const FileContents& f : files) pending.emplace_back(f.path);
  for (std::size_t i = 0; i < files.size(); ++i) pending[i].write(files[i].contents);
  for (PendingFile& p : pending) p.name();
  for (PendingFile& p : pending) p.commit();
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  write_files_atomic({{path, contents}});
}

}  // namespace specsimp
