// SPDX-License-Identifier: GPL-3.0-or-later
// The HTML report from the command line (issue 19): what `compare` and `simplify
// --report-html` write, bad paths and a missing template. What the page shows in a
// browser is web/test/report_test.mjs's (report_html_test).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "cli_run.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

using specsimp::test::CliRun;
using specsimp::test::count_lines;
using specsimp::test::slurp;
CliRun run(const std::string& args) { return specsimp::test::run_cli(args); }

std::string data(const std::string& name) { return specsimp::test::data_path(name); }

/// A page that opens from disk: its data inlined, nothing loaded from elsewhere.
void expect_self_contained(const std::string& page) {
  EXPECT_NE(page.find("<script type=\"application/json\" id=\"specsimp-data\">{"),
            std::string::npos);
  EXPECT_EQ(page.find("@SPECSIMP_REPORT_DATA@"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("three"), std::string::npos);  // the licence comment names it
}

}  // namespace

#if SPECSIMP_TEST_REPORT_TEMPLATE
TEST(ReportHtml, SimplifyWritesOnePage) {
  const fs::path dir = specsimp::test::fresh_dir("report_html_simplify");
  const std::string html = (dir / "sphere.html").string();
  const CliRun r = run("simplify " + data("sphere.obj") + " -o " + (dir / "out.off").string() +
                       " --target 200 --eval-k 20 --quiet --report-html " + html);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string page = slurp(html);
  expect_self_contained(page);
  EXPECT_NE(page.find("specsimp simplify: sphere.obj"), std::string::npos);
  // k_eval 20 cuts the sphere's nine-fold eigenvalue: the subtitle says so.
  EXPECT_NE(page.find("eigenvalues 20 and 21"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out.off"));
}

TEST(ReportHtml, HierarchyShowsEveryLevel) {
  const fs::path dir = specsimp::test::fresh_dir("report_html_hierarchy");
  const std::string html = (dir / "h.html").string();
  const CliRun r = run("simplify " + data("sphere.obj") + " -o " + (dir / "s_{n}.off").string() +
                       " --levels 400,200 --eval-k 20 --quiet --report-html " + html);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string page = slurp(html);
  expect_self_contained(page);
  EXPECT_NE(page.find("-> 400, 200 vertices (fast, a hierarchy)"), std::string::npos);
  EXPECT_NE(page.find("\"name\":\"level 1: 400\""), std::string::npos);
  EXPECT_NE(page.find("\"name\":\"level 2: 200\""), std::string::npos);
}

TEST(ReportHtml, SamePageWithTheEvaluationsEigenpairs) {
  // With two threads the page takes the input's eigenpairs computed during the run (for
  // the evaluation, or for the page alone under --no-eval); with one it computes its
  // own. Apart from the run's wall time, CPU time and peak memory the pages are the same.
  const fs::path dir = specsimp::test::fresh_dir("report_html_shared");
  for (const char* eval : {"", " --no-eval"}) {
    SCOPED_TRACE(eval);
    std::string page[2];
    for (int threads : {1, 2}) {
      const std::string html = (dir / ("p" + std::to_string(threads) + ".html")).string();
      const CliRun r = run("simplify " + data("bunny.off") + " -o " + (dir / "out.off").string() +
                           " --target 500 --eval-k 30 --quiet --threads " +
                           std::to_string(threads) + eval + " --report-html " + html);
      ASSERT_EQ(r.code, 0) << r.err;
      page[threads - 1] = std::regex_replace(
          slurp(html), std::regex("\"(wall_seconds|cpu_seconds|peak_mb)\": *[-0-9.eE+]+"), "");
    }
    EXPECT_GT(page[0].size(), 10000u);
    EXPECT_EQ(page[0], page[1]);
  }
}

TEST(ReportHtml, CompareWritesReportHtml) {
  const fs::path dir = specsimp::test::fresh_dir("report_html_compare");
  const CliRun r =
      run("compare " + data("multiple_objects.off") +
          " --target 30 --methods fast,qem --k-eval 10 --no-plots --quiet --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_self_contained(slurp(dir / "report.html"));
  EXPECT_NE(slurp(dir / "report.json").find("\"html\": true"), std::string::npos);
}
#endif

TEST(ReportHtml, BadPathIsOneLineAndNoOutput) {
  const fs::path dir = specsimp::test::fresh_dir("report_html_bad");
  const std::string out = (dir / "out.off").string();
  const std::pair<std::string, int> cases[] = {
      {(dir / "report.txt").string(), 2},   // not .html: a usage error
      {"/nonexistent/dir/report.html", 1},  // no such directory
      {dir.string() + "/", 2}};             // a directory
  for (const auto& [path, code] : cases) {
    SCOPED_TRACE(path);
    const CliRun r = run("simplify " + data("sphere.obj") + " -o " + out +
                         " --target 200 --quiet --report-html " + path);
    EXPECT_EQ(r.code, code);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("report"), std::string::npos) << r.err;  // names the path
    EXPECT_FALSE(fs::exists(out));  // checked before any work
  }
}

TEST(ReportHtml, MissingTemplateIsOneWarningAndTheRestIsWritten) {
  const fs::path dir = specsimp::test::fresh_dir("report_html_no_template");
  const std::string html = (dir / "r.html").string();
  setenv("SPECSIMP_REPORT_TEMPLATE", "/nonexistent/template.html", 1);  // the CLI inherits it
  const CliRun r = run("simplify " + data("sphere.obj") + " -o " + (dir / "out.off").string() +
                       " --target 200 --quiet --report-html " + html);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("install-deps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(html));
  EXPECT_TRUE(fs::exists(dir / "out.off"));
  const CliRun c = run("compare " + data("multiple_objects.off") +
                       " --target 30 --methods qem --k-eval 10 --no-plots --quiet --out " +
                       (dir / "cmp").string());
  unsetenv("SPECSIMP_REPORT_TEMPLATE");
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(count_lines(c.err), 1) << c.err;
  EXPECT_FALSE(fs::exists(dir / "cmp" / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "cmp" / "report.json"));
}
