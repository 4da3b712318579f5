// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify IN... --out DIR`: many meshes, each all or none, a failing one never
// stopping the others, outputs independent of the thread count, one summary.
#include "cli_run.h"

#include <specsimp/io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using test::run_cli;
using test::slurp;

std::string data(const std::string& name) {
  return std::string(SPECSIMP_TEST_DATA_DIR) + "/" + name;
}

/// A directory of three good meshes and one that cannot be read.
fs::path dataset(const std::string& name) {
  const fs::path dir = test::fresh_dir(name);
  fs::create_directories(dir / "in");
  for (const char* m : {"sphere.obj", "bunny.off", "multiple_objects.off"})
    fs::copy_file(data(m), dir / "in" / m);
  std::ofstream(dir / "in" / "broken.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";  // truncated
  return dir;
}

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(slurp(out / "summary.json"));
}

TEST(CliMany, EveryMeshAllOrNoneAndAFailureStopsNoOther) {
  const fs::path dir = dataset("cli_many");
  const auto r = run_cli("simplify " + (dir / "in").string() + " --out " + (dir / "out").string() +
                         " --ratio 0.5 --no-eval -q");
  EXPECT_EQ(r.code, 1) << r.err;  // one mesh failed
  EXPECT_NE(r.err.find("broken.off"), std::string::npos) << r.err;
  const nlohmann::json s = summary(dir / "out");
  ASSERT_EQ(s.at("meshes").size(), 4u);
  int ok = 0;
  for (const nlohmann::json& m : s["meshes"]) {
    const std::string stem = fs::path(m.at("input").get<std::string>()).stem().string();
    const std::string status = m.at("status");
    if (stem == "broken") {
      EXPECT_EQ(status, "failed");
      EXPECT_FALSE(m.at("message").get<std::string>().empty());
      EXPECT_FALSE(fs::exists(dir / "out" / "broken.off"));
      EXPECT_FALSE(fs::exists(dir / "out" / "broken.mtx"));
      continue;
    }
    EXPECT_EQ(status, "ok") << stem << ": " << m.at("message");
    ++ok;
    const Mesh out = read_mesh(m.at("mesh").get<std::string>());
    EXPECT_EQ(out.num_vertices(), m.at("output_vertices").get<int>());
    EXPECT_NEAR(out.num_vertices(), 0.5 * m.at("input_vertices").get<int>(), 1.0);
    EXPECT_EQ(read_matrix_market(m.at("P").get<std::string>()).rows(), out.num_vertices());
    EXPECT_TRUE(
        nlohmann::json::parse(slurp(m.at("report").get<std::string>())).at("reached_target"));
  }
  EXPECT_EQ(ok, 3);
  EXPECT_NE(slurp(dir / "out" / "summary.md").find("failed: "), std::string::npos);
}

TEST(CliMany, OutputsDoNotDependOnTheThreadsAndMetricsAreSummed) {
  const fs::path dir = dataset("cli_many_threads");
  fs::remove(dir / "in" / "broken.off");
  for (const char* t : {"1", "2"}) {
    const auto r = run_cli("simplify " + (dir / "in").string() + " --out " +
                           (dir / ("out" + std::string(t))).string() + " --ratio 0.5 --threads " +
                           t + " --eval-k 20 -q");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  for (const char* m : {"sphere.obj", "bunny.off", "multiple_objects.off"}) {
    EXPECT_EQ(slurp(dir / "out1" / m), slurp(dir / "out2" / m)) << m;
    const std::string mtx = fs::path(m).stem().string() + ".mtx";
    EXPECT_EQ(slurp(dir / "out1" / mtx), slurp(dir / "out2" / mtx)) << mtx;
  }
  const nlohmann::json s = summary(dir / "out2");  // the loop below must not outlive it
  for (const nlohmann::json& m : s.at("meshes")) {
    ASSERT_TRUE(m.contains("metrics")) << m;
    EXPECT_GT(m["metrics"].at("CL").get<double>(), 0.0);
    EXPECT_EQ(m["metrics"].at("k_eval").get<int>(), 20);
  }
}

TEST(CliMany, ListsGlobsAndRefusals) {
  const fs::path dir = dataset("cli_many_lists");
  std::ofstream(dir / "list.txt") << "# two meshes\nin/sphere.obj\n\n in/bunny.off  # a bunny\n";
  const auto listed = run_cli("simplify @" + (dir / "list.txt").string() + " --out " +
                              (dir / "a").string() + " --ratio 0.5 --no-eval -q --format ply");
  ASSERT_EQ(listed.code, 0) << listed.err;
  EXPECT_TRUE(fs::exists(dir / "a" / "sphere.ply"));
  EXPECT_TRUE(fs::exists(dir / "a" / "bunny.ply"));
  EXPECT_EQ(summary(dir / "a")["meshes"].size(), 2u);
  const auto globbed = run_cli("simplify '" + (dir / "in").string() + "/*.obj' --out " +
                               (dir / "b").string() + " --ratio 0.5 --no-eval -q");
  ASSERT_EQ(globbed.code, 0) << globbed.err;
  EXPECT_EQ(summary(dir / "b")["meshes"].size(), 1u);
  // An existing output is not replaced unasked: that mesh fails, the other is written.
  fs::create_directories(dir / "c");
  std::ofstream(dir / "c" / "sphere.obj") << "mine\n";
  const auto kept = run_cli("simplify @" + (dir / "list.txt").string() + " --out " +
                            (dir / "c").string() + " --ratio 0.5 --no-eval -q");
  EXPECT_EQ(kept.code, 1);
  EXPECT_NE(kept.err.find("exists (--overwrite replaces it)"), std::string::npos) << kept.err;
  EXPECT_EQ(slurp(dir / "c" / "sphere.obj"), "mine\n");
  EXPECT_TRUE(fs::exists(dir / "c" / "bunny.off"));
  // Two inputs that would write one file: refused before anything runs.
  fs::create_directories(dir / "other");
  fs::copy_file(data("sphere.obj"), dir / "other" / "sphere.obj");
  const auto clash = run_cli("simplify " + (dir / "in" / "sphere.obj").string() + " " +
                             (dir / "other" / "sphere.obj").string() + " --out " +
                             (dir / "d").string() + " --ratio 0.5");
  test::expect_one_line(clash, 2, {"two inputs would write"});
  EXPECT_FALSE(fs::exists(dir / "d" / "summary.json"));
  // An input without an extension fails alone (its output would have been .ply).
  fs::copy_file(data("sphere.obj"), dir / "in" / "noext");
  const auto bare = run_cli("simplify " + (dir / "in" / "noext").string() + " " +
                            (dir / "in" / "sphere.obj").string() + " --out " +
                            (dir / "f").string() + " --ratio 0.5 --no-eval -q");
  EXPECT_EQ(bare.code, 1) << bare.err;
  EXPECT_NE(bare.err.find("unknown mesh format"), std::string::npos) << bare.err;
  EXPECT_TRUE(fs::exists(dir / "f" / "sphere.obj"));
  EXPECT_FALSE(fs::exists(dir / "f" / "noext.ply"));
  // One-file options name one file.
  const auto one = run_cli("simplify " + (dir / "in").string() + " --out " + (dir / "e").string() +
                           " --ratio 0.5 --report r.json");
  test::expect_one_line(one, 2, {"--report names one file"});
  // -o takes one input.
  const auto two = run_cli("simplify " + (dir / "in" / "sphere.obj").string() + " " +
                           (dir / "in" / "bunny.off").string() + " -o x.off --ratio 0.5");
  test::expect_one_line(two, 2, {"-o writes one mesh"});
}

}  // namespace
}  // namespace specsimp
