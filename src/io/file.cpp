// SPDX-License-Identifier: GPL-3.0-or-later
/// @file file.cpp
/// Reading input files under the shared rules, and writing outputs atomically: every
/// output goes to a temporary in the target's directory and is renamed into place only
/// when complete, so a failure or a signal never leaves a partial file behind.
///
/// Temporaries are unnamed (O_TMPFILE) while they are written, so a process killed while
/// writing leaves nothing; they get a name (".<file>.specsimp-<pid>-<token>.tmp") only for
/// the moment between linking them into the directory and renaming them onto the target.
///
/// Several outputs (write_files_atomic) change together: each target's previous contents
/// are kept beside it (".<file>.specsimp-<pid>-<token>.old", a hard link) until every
/// rename has succeeded; when one fails, those already made are undone. What remains is
/// the moment of the renames themselves: a process killed by SIGKILL (or a power cut)
/// between the first rename and the last can leave new outputs beside old ones, with the
/// previous versions in the ".old" files. (The CLI defers Ctrl-C, SIGTERM, SIGHUP and
/// SIGQUIT over that moment.)
#include "file.h"

#include "text.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <random>
#include <string_view>

namespace specsimp {

namespace io_detail {

namespace {

RenameFunction g_rename = &::rename;  // rename(2), or what a test put in its place

/// No file name holds a NUL character: the system would see the name up to it, another file.
constexpr const char* kNulInName = "the file name contains a NUL character";

bool has_nul(const std::string& path) { return path.find('\0') != std::string::npos; }

}  // namespace

void set_rename_for_testing(RenameFunction rename) { g_rename = rename ? rename : &::rename; }

std::string read_file_bytes(const std::string& path) {
  if (has_nul(path)) fail(printable(path), kNulInName);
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
  if (io_detail::has_nul(path)) throw write_error(printable(path), io_detail::kNulInName);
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
  if (::stat(path.c_str(), &st) != 0)
    throw write_error(path, errno == ENOENT  ? "is a dangling symbolic link"
                            : errno == ELOOP ? "too many levels of symbolic links (a loop?)"
                                             : errno_message(errno));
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

/// The names this program gives the files it keeps beside a target for a moment:
/// ".<base>.specsimp-<pid>-<token>.<kind>", the token 16 random hex digits, the kind "tmp"
/// (a new file about to be renamed onto the target) or "old" (the previous target, kept
/// until every output of write_files_atomic is in place).
constexpr std::string_view kTag = ".specsimp-";
constexpr std::size_t kTokenDigits = 16;

std::string side_name(const std::string& dir, const std::string& base, const char* kind) {
  static std::mt19937_64 random{std::random_device{}()};
  static std::mutex mutex;
  std::uint64_t token = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    token = random();
  }
  char hex[kTokenDigits + 1];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(token));
  return dir + "." + base + std::string(kTag) + std::to_string(::getpid()) + "-" + hex + "." + kind;
}

/// A temporary left by a process that was killed between naming it and renaming it is
/// removed on the next write of the same file, but only when its name is exactly one this
/// program makes (side_name(), kind "tmp"), it is a regular file older than a day, and its
/// process does not exist: a user's file, or a file of a run in another PID namespace
/// (where a live process may look dead), is never touched. Kept previous versions ("old")
/// are never removed: they may be the only copy of a user's file.
constexpr std::time_t kStaleSeconds = 24 * 60 * 60;

void remove_stale_temporaries(const std::string& dir, const std::string& base) {
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return;
  const std::string prefix = "." + base + std::string(kTag);
  const std::time_t now = std::time(nullptr);
  while (const dirent* entry = ::readdir(d)) {
    const std::string_view name(entry->d_name);
    if (name.substr(0, prefix.size()) != prefix) continue;
    std::string_view rest = name.substr(prefix.size());  // <pid>-<token>.tmp
    const std::size_t dash = rest.find('-');
    long long pid = 0;
    if (dash == std::string_view::npos || !io_detail::parse_integer(rest.substr(0, dash), &pid) ||
        pid <= 0 || pid > INT_MAX || rest.substr(0, dash).find('+') != std::string_view::npos)
      continue;
    rest.remove_prefix(dash + 1);
    if (rest.size() != kTokenDigits + 4 || rest.substr(kTokenDigits) != ".tmp" ||
        !std::all_of(rest.begin(), rest.begin() + kTokenDigits,
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); }))
      continue;
    const std::string full = dir + std::string(name);
    struct stat st {};
    if (::lstat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
        now - st.st_mtime < kStaleSeconds)
      continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    ::unlink(full.c_str());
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
        previous_(std::move(o.previous_)),
        fd_(o.fd_),
        committed_(o.committed_) {
    o.fd_ = -1;
    o.temp_.clear();
    o.previous_.clear();
    o.committed_ = false;
  }
  ~PendingFile() { abandon(); }

  const std::string& path() const { return path_; }
  const std::string& target() const { return target_; }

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
      const std::string temp = side_name(dir, base, "tmp");
      if (::linkat(AT_FDCWD, fd_link.c_str(), AT_FDCWD, temp.c_str(), AT_SYMLINK_FOLLOW) == 0) {
        temp_ = temp;
        return;
      }
      if (errno != EEXIST) fail(errno);
    }
    fail(EEXIST);
  }

  /// Keeps the target's current contents, if it exists, under a name beside it (a hard
  /// link; a copy where the file system has none), so that commit() can be undone.
  void keep_previous() {
    struct stat st {};
    if (::lstat(target_.c_str(), &st) != 0) {
      if (errno == ENOENT) return;  // nothing to keep: undoing removes the new file
      fail(errno);
    }
    const auto [dir, base] = split_path(target_);
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const std::string previous = side_name(dir, base, "old");
      if (::link(target_.c_str(), previous.c_str()) == 0) {
        previous_ = previous;
        return;
      }
      if (errno == EEXIST) continue;
      std::error_code ec;
      if (std::filesystem::copy_file(target_, previous, ec)) {
        previous_ = previous;
        return;
      }
      if (ec == std::errc::file_exists) continue;
      std::error_code ignored;
      std::filesystem::remove(previous, ignored);  // a partial copy
      fail(ec.value() ? ec.value() : EIO);
    }
    fail(EEXIST);
  }

  /// Renames the named temporary onto the target.
  void commit() {
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) fail(errno);
    if (io_detail::g_rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
    temp_.clear();
    committed_ = true;
  }

  /// After a commit(): puts the previous contents back (or removes the new file when
  /// there was none). Returns "", or the name under which the previous contents stay
  /// when putting them back failed.
  std::string undo() noexcept {
    if (!committed_) return "";
    committed_ = false;
    std::string kept;
    if (previous_.empty())
      ::unlink(target_.c_str());
    else if (io_detail::g_rename(previous_.c_str(), target_.c_str()) != 0)
      kept = previous_;
    previous_.clear();
    return kept;
  }

  /// Once every output is in place: the kept previous contents are no longer needed.
  void forget_previous() noexcept {
    if (!previous_.empty()) ::unlink(previous_.c_str());
    previous_.clear();
    committed_ = false;
  }

  /// Closes and removes the temporary and a kept previous version not needed by undo.
  void abandon() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temp_.empty()) ::unlink(temp_.c_str());
    temp_.clear();
    if (!committed_) forget_previous();
  }

 private:
  static constexpr int kAttempts = 100;

  void open_named(const std::string& dir, const std::string& base) {
    for (int attempt = 0; attempt < kAttempts && fd_ < 0; ++attempt) {
      temp_ = side_name(dir, base, "tmp");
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

  std::string path_;      ///< as given (for messages)
  std::string target_;    ///< the regular file replaced
  std::string temp_;      ///< named temporary, or empty
  std::string previous_;  ///< the target's previous contents, kept by keep_previous()
  int fd_ = -1;
  bool committed_ = false;  ///< renamed onto the target, previous_ not yet forgotten
};

}  // namespace

void check_output_path(const std::string& path) { resolve_output(path); }

void write_files_atomic(const std::vector<FileContents>& files) {
  std::vector<PendingFile> pending;
  pending.reserve(files.size());
  for (const FileContents& f : files) {
    pending.emplace_back(f.path);
    for (std::size_t i = 0; i + 1 < pending.size(); ++i) {
      std::error_code ec;
      if (pending[i].target() == pending.back().target() ||
          std::filesystem::equivalent(pending[i].target(), pending.back().target(), ec))
        throw write_error(f.path, "is the same file as the output " + pending[i].path());
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) pending[i].write(files[i].contents);
  for (PendingFile& p : pending) p.name();
  // Every target's previous contents are kept until all renames succeeded: a failing
  // rename puts back those already made, so the outputs change all together or not at all.
  // (The last rename needs nothing kept: when it fails, the others are undone.)
  for (std::size_t i = 0; i + 1 < pending.size(); ++i) pending[i].keep_previous();
  for (std::size_t i = 0; i < pending.size(); ++i) {
    try {
      pending[i].commit();
    } catch (const InputError& e) {
      std::string kept;
      for (std::size_t j = i; j-- > 0;)
        if (const std::string name = pending[j].undo(); !name.empty())
          kept += "; the previous " + pending[j].path() + " is kept as " + name;
      throw InputError(std::string(e.what()) + (kept.empty() ? "; no output was changed" : kept));
    }
  }
  for (PendingFile& p : pending) p.forget_previous();
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  write_files_atomic({{path, contents}});
}

}  // namespace specsimp
