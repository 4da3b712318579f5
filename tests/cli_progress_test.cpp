// What `specsimp simplify` tells a person: the progress line on a terminal (each phase in
// turn, elapsed time, time left), the closing words on the quality and the files written,
// nothing of it under --quiet or without a terminal, and a grouped --help.
#include <specsimp/metrics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "cli_run.h"
#include "progress_line.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using specsimp::test::CliRun;
using specsimp::test::run_cli;

namespace {

/// Runs `specsimp ARGS` with stdout and stderr on a pseudo-terminal (util-linux's
/// script); returns what the terminal received.
std::string run_on_terminal(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "terminal.txt";
  const std::string cmd = "script -qec \"" + std::string(SPECSIMP_CLI) + " " + args +
                          "\" /dev/null >" + out.string() + " 2>&1 </dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return specsimp::test::slurp(out);
}

size_t find(const std::string& text, const std::string& what) { return text.find(what); }

/// util-linux's script (Debian's bsdutils, an essential package) makes the terminal.
bool have_script() { return std::system("command -v script >/dev/null 2>&1") == 0; }

}  // namespace

TEST(CliProgress, ATerminalSeesEveryPhaseThenTheFilesAndTheQualityInWords) {
  if (!have_script()) GTEST_SKIP() << "no script(1) to make a terminal";
  const fs::path dir = specsimp::test::fresh_dir("cli_progress");
  const std::string out = (dir / "s.off").string(), P = (dir / "s.mtx").string(),
                    report = (dir / "s.json").string();
  const std::string args = "simplify " + specsimp::test::data_path("bunny.off") + " -o " + out +
                           " --target 600 --eval-k 30 --P " + P + " --report " + report;
  const std::string tty = run_on_terminal(args, dir);
  // The phases in the order they run, each with the time since the start.
  size_t at = 0;
  for (const char* phase :
       {"reading and repairing bunny.off", "simplifying", "evaluation: ", "writing"}) {
    const size_t next = tty.find(phase, at);
    ASSERT_NE(next, std::string::npos) << phase << " after " << at << " in\n" << tty;
    at = next;
  }
  EXPECT_TRUE(std::regex_search(tty, std::regex(R"(\d+:\d\d elapsed)"))) << tty;
  EXPECT_TRUE(std::regex_search(tty, std::regex(R"( +\d+%  \d+:\d\d elapsed.*  simplifying)")))
      << tty;
  // Once a share is done, the time left (the fast engine extrapolates it).
  EXPECT_TRUE(std::regex_search(tty, std::regex(R"(~\d+:\d\d left)"))) << tty;
  // The line is cleared before the results: they start at the beginning of a line.
  EXPECT_NE(find(tty, "\r\033[K" + out + ": 3485 -> 600 vertices"), std::string::npos) << tty;
  EXPECT_NE(find(tty, "quality: "), std::string::npos) << tty;
  EXPECT_NE(find(tty, "wrote " + out + " (the mesh), " + P + " (the projection P), " + report +
                          " (the JSON report)"),
            std::string::npos)
      << tty;

  // Without a terminal: no progress at all, the same results on stdout.
  const CliRun plain = run_cli(args);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  EXPECT_NE(find(plain.out, "quality: "), std::string::npos);
  EXPECT_NE(find(plain.out, "wrote " + out), std::string::npos);
  // --quiet on a terminal: nothing.
  EXPECT_EQ(run_on_terminal(args + " --quiet", dir), "");
}

TEST(CliProgress, CompareShowsEachMethodAndItsPhases) {
  if (!have_script()) GTEST_SKIP() << "no script(1) to make a terminal";
  const fs::path dir = specsimp::test::fresh_dir("cli_progress_compare");
  const std::string out = (dir / "c").string();
  const std::string tty =
      run_on_terminal("compare " + specsimp::test::data_path("sphere.obj") +
                          " --target 200 --methods qem,uniform --k-eval 20 --no-plots --out " + out,
                      dir);
  size_t at = 0;
  for (const std::string& phase : std::vector<std::string>{
           "reading and repairing sphere.obj", "compare: method 1 of 2: qem ...",
           "compare: qem: done in ", "method 2 of 2: uniform (simplify 642 -> 200 vertices)",
           "evaluation: eigenpairs of the input", "evaluation: qem", "evaluation: uniform",
           "wrote " + out + "/report.md (this report)"}) {
    const size_t next = tty.find(phase, at);
    ASSERT_NE(next, std::string::npos) << phase << " after " << at << " in\n" << tty;
    at = next;
  }
}

TEST(CliProgress, TheVerdictFollowsTheScaleOfTheFirstEigenvalues) {
  specsimp::SpectralEvaluation e;
  e.k_levd_used = 15;
  e.compared = 100;
  e.eig_rel_err_all = 0.062;
  const auto words = [&](double err) {
    e.eig_rel_err_first = err;
    return specsimp::cli::quality_words(e);
  };
  EXPECT_EQ(words(0.0073).rfind("quality: very good: the first 15 eigenvalues are within "
                                "0.73 % of the input's on average, the first 100 within 6.2 %",
                                0),
            0u)
      << words(0.0073);
  EXPECT_EQ(words(0.01).rfind("quality: very good", 0), 0u);
  EXPECT_EQ(words(0.015).rfind("quality: good: ", 0), 0u);
  EXPECT_EQ(words(0.05).rfind("quality: fair: ", 0), 0u);
  EXPECT_EQ(words(0.14).rfind("quality: poor: ", 0), 0u) << words(0.14);
  EXPECT_NE(words(0.14).find("within 14.0 %"), std::string::npos) << words(0.14);
  EXPECT_EQ(words(0.01).find("connected pieces"), std::string::npos);
  e.fine_zero_eigenvalues = 1;
  e.coarse_zero_eigenvalues = 2;
  EXPECT_NE(words(0.01).find("the output has 2 connected pieces (zero eigenvalues), the input 1"),
            std::string::npos);
  e.k_levd_used = 0;  // nothing compared: no verdict
  EXPECT_EQ(words(0.0), "");
}

TEST(CliProgress, TextOfTheLine) {
  using specsimp::cli::clock_text;
  using specsimp::cli::progress_text;
  EXPECT_EQ(clock_text(0.4), "0:00");
  EXPECT_EQ(clock_text(78), "1:18");
  EXPECT_EQ(clock_text(3723), "1:02:03");
  EXPECT_EQ(progress_text("writing", -1, 62, -1), "1:02 elapsed  writing");
  EXPECT_EQ(progress_text("simplifying", 0.35, 42, 78),
            " 35%  0:42 elapsed, ~1:18 left  simplifying");
  EXPECT_EQ(progress_text("simplifying", 0.0, 3, -1),
            "  0%  0:03 elapsed, time left not known yet  simplifying");
  specsimp::SimplifyProgress p;
  p.phase = specsimp::SimplifyPhase::Collapsing;
  p.vertices = 88631;
  p.target = 20000;
  p.level = 0;
  p.levels = 2;
  EXPECT_EQ(specsimp::cli::simplify_phase_text(p),
            "simplifying, level 1 of 2: 88631 -> 20000 vertices");
  p.phase = specsimp::SimplifyPhase::GlobalStage;
  EXPECT_EQ(specsimp::cli::simplify_phase_text(p),
            "simplifying, global stage: 88631 -> 20000 vertices");
}

TEST(CliProgress, HelpGroupsTheOptionsAndShowsOnlyRealDefaults) {
  const CliRun help = run_cli("simplify --help");
  ASSERT_EQ(help.code, 0);
  const std::string& h = help.out;
  size_t at = 0;
  for (const char* group :
       {"Essentials:", "Output:", "Evaluation:", "Input repair:", "Engine tuning:",
        "Engine tuning: fast:", "Engine tuning: exact (thesis):"}) {
    const size_t next = h.find(std::string("\n") + group + "\n", at);
    ASSERT_NE(next, std::string::npos) << group << " in\n" << h;
    at = next;
  }
  // Each option in its group: --target among the essentials, --refresh in fast's.
  const size_t essentials = h.find("Essentials:"), output = h.find("\nOutput:"),
               fast = h.find("Engine tuning: fast:"), exact = h.find("exact (thesis):");
  const size_t target = h.find("--target"), refresh = h.find("--refresh"),
               report = h.find("--report-html"), similar = h.find("--similar");
  EXPECT_TRUE(essentials < target && target < output);
  EXPECT_TRUE(output < report && report < fast);
  EXPECT_TRUE(fast < refresh && refresh < exact && exact < similar);
  // No invented default for what has none (the target) or is chosen per method (k)...
  for (const char* line : {"--target INT", "--ratio REAL", "--k INT", "--partitions INT",
                           "--P TEXT", "--report TEXT"}) {
    const size_t l = h.find(line);
    ASSERT_NE(l, std::string::npos) << line;
    const std::string rest = h.substr(l, h.find('\n', l) - l);
    EXPECT_EQ(rest.find('='), std::string::npos) << rest;
  }
  // ...and the real ones shown.
  EXPECT_NE(h.find("--eval-k INT:in [1, 2000]=100"), std::string::npos) << h;
}
