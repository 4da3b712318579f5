// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify IN --levels N,N,... -o OUT_{n}.EXT`: every level's mesh and P from
// one run, all or none; the report and the HTML page list the levels.
#include "cli_run.h"

#include <specsimp/io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using test::expect_one_line;
using test::run_cli;
using test::slurp;

std::string data(const std::string& name) {
  return std::string(SPECSIMP_TEST_DATA_DIR) + "/" + name;
}

TEST(CliHierarchy, EveryLevelItsPAndTheReport) {
  const fs::path dir = test::fresh_dir("cli_hierarchy");
  const auto r = run_cli("simplify " + data("bunny.off") + " --levels 2000,1000,500 -o " +
                         (dir / "b_{n}.obj").string() + " --P " + (dir / "P_{n}.mtx").string() +
                         " --P-step " + (dir / "S_{n}.mtx").string() + " --prolongation " +
                         (dir / "R_{n}.mtx").string() + " --report " +
                         (dir / "r.json").string() + " --eval-k 20");
  ASSERT_EQ(r.code, 0) << r.err;
  Index before = 3485;
  for (int n : {2000, 1000, 500}) {
    const std::string s = std::to_string(n);
    const Mesh m = read_mesh((dir / ("b_" + s + ".obj")).string());
    EXPECT_EQ(m.num_vertices(), n);
    const auto P = read_matrix_market((dir / ("P_" + s + ".mtx")).string());
    EXPECT_EQ(P.rows(), n);
    EXPECT_EQ(P.cols(), 3485);
    const auto S = read_matrix_market((dir / ("S_" + s + ".mtx")).string());
    EXPECT_EQ(S.rows(), n);
    EXPECT_EQ(S.cols(), before);
    const auto R = read_matrix_market((dir / ("R_" + s + ".mtx")).string());
    EXPECT_EQ(R.rows(), before);
    EXPECT_EQ(R.cols(), n);
    before = n;
  }
  const auto report = nlohmann::json::parse(slurp(dir / "r.json"));
  ASSERT_EQ(report.at("hierarchy").size(), 3u);
  for (const auto& l : report["hierarchy"]) {
    EXPECT_TRUE(l.at("reached_target").get<bool>());
    EXPECT_EQ(l.at("metrics").at("k_eval").get<int>(), 20);
    EXPECT_GT(l.at("metrics").at("CL").get<double>(), 0.0);
  }
  EXPECT_EQ(report.at("output_vertices").get<int>(), 500);
  EXPECT_EQ(report.at("output").get<std::string>(), (dir / "b_500.obj").string());
  // The levels one per line, then the coarsest's metrics.
  EXPECT_NE(r.out.find("level 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("level 2"), std::string::npos) << r.out;
}

TEST(CliHierarchy, FractionsOfTheInput) {
  const fs::path dir = test::fresh_dir("cli_hierarchy_fractions");
  const auto r = run_cli("simplify " + data("bunny.off") + " --levels 0.5,0.2 -o " +
                         (dir / "b_{n}.off").string() + " --no-eval -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_mesh((dir / "b_1743.off").string()).num_vertices(), 1743);  // 0.5 x 3485
  EXPECT_EQ(read_mesh((dir / "b_697.off").string()).num_vertices(), 697);
}

TEST(CliHierarchy, BadLevelsAreOneLineAndNoFile) {
  const fs::path dir = test::fresh_dir("cli_hierarchy_bad");
  const std::string in = data("bunny.off") + " ";
  const std::string out = (dir / "b_{n}.off").string();
  expect_one_line(run_cli("simplify " + in + "--levels 1000 -o " + (dir / "b.off").string()), 2,
                  {"{n}"});
  expect_one_line(run_cli("simplify " + in + "--levels 1000,x -o " + out), 2, {"'x'"});
  expect_one_line(run_cli("simplify " + in + "--levels 1000,0.5 -o " + out), 2, {"not both"});
  expect_one_line(run_cli("simplify " + in + "--levels 1000,1000 -o " + out), 2, {"twice"});
  expect_one_line(run_cli("simplify " + in + "--levels 5000 -o " + out), 2, {"5000"});
  expect_one_line(run_cli("simplify " + in + "--levels 1000 --target 500 -o " + out), 2,
                  {"--levels"});
  expect_one_line(run_cli("simplify " + in + "--target 500 --P-step s.mtx -o " +
                          (dir / "b.off").string()),
                  2, {"--P-step"});
  expect_one_line(run_cli("simplify " + in + "--target 500 --prolongation r.mtx -o " +
                          (dir / "b.off").string()),
                  2, {"--prolongation"});
  expect_one_line(run_cli("simplify " + in + "--levels 1000 --P " + (dir / "P.mtx").string() +
                          " -o " + out),
                  2, {"--P"});
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace specsimp
