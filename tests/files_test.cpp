// SPDX-License-Identifier: GPL-3.0-or-later
// Input files that are not regular files, and outputs written all or none
// (include/specsimp/io.h: read_mesh, check_output_path, write_files_atomic).
#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

TEST_F(FilesTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  // A process that has exited: its pid names a stale temporary.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const std::string stale = ".out.obj.tmp." + std::to_string(child) + ".0";
  const std::string live = ".out.obj.tmp." + std::to_string(::getpid()) + ".999";
  const std::string other = ".other.obj.tmp." + std::to_string(child) + ".0";
  for (const std::string& n : {stale, live, other}) std::ofstream(path(n)) << "partial";
  write_mesh(path("out.obj"), test::tetrahedron());
  std::vector<std::string> kept{live, other, "out.obj"};
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(names(), kept);
}

TEST_F(FilesTest, SeveralFilesAreWrittenAndNoTemporaryIsLeft) {
  write_files_atomic({{path("one"), "1"}, {path("two"), "22"}});
  EXPECT_EQ(contents("one"), "1");
  EXPECT_EQ(contents("two"), "22");
  EXPECT_EQ(names(), (std::vector<std::string>{"one", "two"}));
}

}  // namespace
}  // namespace specsimp
