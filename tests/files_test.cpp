// SPDX-License-Identifier: GPL-3.0-or-later
// Input files that are not regular files, and outputs written all or none
// (include/specsimp/io.h: read_mesh, check_output_path, write_files_atomic; a failing
// rename is simulated through src/io/file.h's set_rename_for_testing).
#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../src/io/file.h"
#include "temp_dir.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

namespace fs = std::filesystem;

class FilesTest : public test::TempDirTest {
 protected:
  std::string contents(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }
  /// Names in the directory, hidden ones included.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

/// Expects `f` to throw InputError, one line, containing `needle`.
template <class F>
void expect_input_error(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST_F(FilesTest, DevicesFifosAndDirectoriesAreNotRead) {
  const std::string zero = path("zero.obj");
  fs::create_symlink("/dev/zero", zero);
  expect_input_error([&] { read_mesh(zero); }, "not a regular file");
  const std::string fifo = path("fifo.off");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer: a blocking open would hang here (until the test's timeout).
  expect_input_error([&] { read_mesh(fifo); }, "not a regular file");
  fs::create_directory(path("dir.ply"));
  expect_input_error([&] { read_mesh(path("dir.ply")); }, "is a directory");
  expect_input_error([&] { read_matrix_market(zero); }, "not a regular file");
}

TEST_F(FilesTest, OutputsThatAreNotRegularFilesAreRefused) {
  const Mesh m = test::tetrahedron();
  const std::string to_null = path("null.obj");
  fs::create_symlink("/dev/null", to_null);
  expect_input_error([&] { write_mesh(to_null, m); }, "not a regular file");
  EXPECT_TRUE(fs::is_symlink(to_null));
  EXPECT_EQ(fs::read_symlink(to_null), "/dev/null");
  const std::string fifo = path("fifo.off");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_input_error([&] { check_output_path(fifo); }, "not a regular file");
  fs::create_directory(path("d.obj"));
  expect_input_error([&] { check_output_path(path("d.obj")); }, "is a directory");
  expect_input_error([&] { check_output_path(path("missing/x.obj")); }, "no such directory");
  fs::create_symlink(path("nowhere.obj"), path("dangling.obj"));
  expect_input_error([&] { check_output_path(path("dangling.obj")); }, "dangling");
  EXPECT_NO_THROW(check_output_path(path("new.obj")));
}

TEST_F(FilesTest, WritingThroughASymlinkReplacesItsTarget) {
  fs::create_directory(path("real"));
  std::ofstream(path("real/mesh.obj")) << "old\n";
  fs::create_symlink(path("real/mesh.obj"), path("link.obj"));
  write_mesh(path("link.obj"), test::tetrahedron());
  EXPECT_TRUE(fs::is_symlink(path("link.obj")));
  EXPECT_EQ(read_mesh(path("real/mesh.obj")).num_vertices(), 4);
}

TEST_F(FilesTest, AllOrNoneWhenOneOutputIsADirectory) {
  std::ofstream(path("a.txt")) << "old a\n";
  fs::create_directory(path("b.txt"));
  expect_input_error(
      [&] {
        write_files_atomic({{path("a.txt"), "new a\n"}, {path("b.txt"), "new b\n"}});
      },
      "is a directory");
  EXPECT_EQ(contents("a.txt"), "old a\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(FilesTest, AllOrNoneWhenTheDiskFillsUp) {
  // RLIMIT_FSIZE makes a write fail as a full disk does (EFBIG instead of ENOSPC).
  std::ofstream(path("mesh.obj")) << "old mesh\n";
  std::ofstream(path("P.mtx")) << "old P\n";
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  struct sigaction ignore {
  }, old_action{};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(::sigaction(SIGXFSZ, &ignore, &old_action), 0);
  struct rlimit small = old_limit;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    write_files_atomic(
        {{path("mesh.obj"), "new mesh\n"}, {path("P.mtx"), std::string(100000, 'x')}});
  } catch (const InputError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("P.mtx"), std::string::npos) << e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::sigaction(SIGXFSZ, &old_action, nullptr);
  EXPECT_TRUE(threw);
  EXPECT_EQ(contents("mesh.obj"), "old mesh\n");
  EXPECT_EQ(contents("P.mtx"), "old P\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"P.mtx", "mesh.obj"}));
}

/// A pid that names no process: one of a child that has exited and been waited for.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

/// Sets a file's modification time `seconds` into the past.
void age(const std::string& file, int seconds) {
  const auto t = fs::last_write_time(file);
  fs::last_write_time(file, t - std::chrono::seconds(seconds));
}

TEST_F(FilesTest, OnlyOldTemporariesOfThisProgramAreRemoved) {
  const std::string pid = std::to_string(dead_pid());
  ASSERT_NE(pid, "-1");
  const std::string token = "0123456789abcdef";
  const std::string stale = ".out.obj.specsimp-" + pid + "-" + token + ".tmp";
  const std::string young = ".out.obj.specsimp-" + pid + "-fedcba9876543210.tmp";
  const std::string kept_old = ".out.obj.specsimp-" + pid + "-" + token + ".old";
  // Names this program never makes, of a dead pid: a user's files.
  const std::vector<std::string> users = {
      ".out.obj.tmp." + pid + ".0",  // the pattern of earlier versions
      ".out.obj.specsimp-" + pid + "-" + token + ".tmp.mine",
      ".out.obj.specsimp-" + pid + "-0123.tmp",  // a short token
      ".out.obj.specsimp-+" + pid + "-" + token + ".tmp"};
  for (const std::string& n : users) std::ofstream(path(n)) << "user data";
  for (const std::string& n : {stale, young, kept_old}) std::ofstream(path(n)) << "partial";
  constexpr int kTwoDays = 2 * 24 * 60 * 60;
  for (const std::string& n : users) age(path(n), kTwoDays);
  age(path(stale), kTwoDays);
  age(path(kept_old), kTwoDays);
  write_mesh(path("out.obj"), test::tetrahedron());
  std::vector<std::string> kept = users;
  kept.insert(kept.end(), {young, kept_old, "out.obj"});
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(names(), kept) << "only the old temporary of a dead process is removed";
  for (const std::string& n : users) EXPECT_EQ(contents(n), "user data");
}

/// rename(2) that fails with EBUSY (a bind-mounted target) for targets named `busy_name`.
const char* busy_name = nullptr;
int busy_rename(const char* from, const char* to) {
  if (std::string(to).find(busy_name) != std::string::npos) {
    errno = EBUSY;
    return -1;
  }
  return ::rename(from, to);
}

class BusyRename : public FilesTest {
 protected:
  void TearDown() override {
    io_detail::set_rename_for_testing(nullptr);
    FilesTest::TearDown();
  }
};

TEST_F(BusyRename, AFailingRenameUndoesTheOthers) {
  std::ofstream(path("mesh.obj")) << "old mesh\n";
  std::ofstream(path("r.json")) << "old report\n";
  // P.mtx is new: undoing removes it.
  busy_name = "r.json";
  io_detail::set_rename_for_testing(&busy_rename);
  expect_input_error(
      [&] {
        write_files_atomic({{path("mesh.obj"), "new mesh\n"},
                            {path("P.mtx"), "new P\n"},
                            {path("r.json"), "new report\n"}});
      },
      "no output was changed");
  EXPECT_EQ(contents("mesh.obj"), "old mesh\n");
  EXPECT_EQ(contents("r.json"), "old report\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"mesh.obj", "r.json"})) << "nothing left beside";
  // The busy file in the middle: the first is undone, the last never renamed.
  busy_name = "P.mtx";
  std::ofstream(path("P.mtx")) << "old P\n";
  EXPECT_THROW(write_files_atomic({{path("mesh.obj"), "new mesh\n"},
                                   {path("P.mtx"), "new P\n"},
                                   {path("r.json"), "new report\n"}}),
               InputError);
  EXPECT_EQ(contents("mesh.obj"), "old mesh\n");
  EXPECT_EQ(contents("P.mtx"), "old P\n");
  EXPECT_EQ(contents("r.json"), "old report\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"P.mtx", "mesh.obj", "r.json"}));
  // Without the failure all three change.
  io_detail::set_rename_for_testing(nullptr);
  write_files_atomic({{path("mesh.obj"), "new mesh\n"},
                      {path("P.mtx"), "new P\n"},
                      {path("r.json"), "new report\n"}});
  EXPECT_EQ(contents("mesh.obj"), "new mesh\n");
  EXPECT_EQ(contents("r.json"), "new report\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"P.mtx", "mesh.obj", "r.json"}));
}

TEST_F(FilesTest, TwoOutputsThatAreOneFileAreRefused) {
  std::ofstream(path("a.json")) << "old\n";
  fs::create_symlink(path("a.json"), path("b.json"));
  expect_input_error(
      [&] {
        write_files_atomic({{path("a.json"), "1"}, {path("b.json"), "2"}});
      },
      "same file");
  EXPECT_EQ(contents("a.json"), "old\n");
}

TEST_F(FilesTest, NamesWithANulOrASymlinkLoopAreRefusedClearly) {
  const std::string nul = path("a.obj") + std::string(1, '\0') + ".off";
  std::ofstream(path("a.obj")) << "v 0 0 0\n";
  expect_input_error([&] { read_mesh(nul); }, "NUL character");
  expect_input_error([&] { check_output_path(nul); }, "NUL character");
  fs::create_symlink(path("loop2.obj"), path("loop1.obj"));
  fs::create_symlink(path("loop1.obj"), path("loop2.obj"));
  expect_input_error([&] { check_output_path(path("loop1.obj")); },
                     "too many levels of symbolic links");
}

TEST_F(FilesTest, SeveralFilesAreWrittenAndNoTemporaryIsLeft) {
  write_files_atomic({{path("one"), "1"}, {path("two"), "22"}});
  EXPECT_EQ(contents("one"), "1");
  EXPECT_EQ(contents("two"), "22");
  EXPECT_EQ(names(), (std::vector<std::string>{"one", "two"}));
}

}  // namespace
}  // namespace specsimp
