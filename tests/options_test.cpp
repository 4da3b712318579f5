// SPDX-License-Identifier: GPL-3.0-or-later
// The option table (options.h): every row readable and settable, its ranges checked at
// their ends, its texts parsed back, and the front ends and docs listing every option.
#include "cli_run.h"
#include "test_meshes.h"

#include <specsimp/errors.h>
#include <specsimp/job.h>
#include <specsimp/options.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace specsimp {
namespace {

using Value = std::optional<OptionValue>;

TEST(OptionTable, EveryRowIsNamedDocumentedAndUnique) {
  std::set<std::string> keys, flags;
  for (const OptionSpec& s : simplify_option_table()) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.key;
    EXPECT_TRUE(flags.insert(s.flag).second) << s.flag;
    EXPECT_EQ(s.flag.rfind("--", 0), 0u) << s.flag;
    EXPECT_FALSE(s.help.empty() && s.key != "method") << s.key;
    EXPECT_TRUE(s.get && s.set) << s.key;
    // The default is a value the row takes.
    EXPECT_NO_THROW(check_option(s, s.get(SimplifyOptions{}), s.key)) << s.key;
    if (!s.automatic_help.empty()) EXPECT_FALSE(s.get(SimplifyOptions{})) << s.key;
  }
  for (const char* key :
       {"method", "target", "ratio", "k", "partitions", "threads", "cost", "placements",
        "refresh_fraction", "global_k", "cost_head", "step_weight", "geometric_weight", "similar",
        "candidates", "max_dihedral", "surface_check", "scale_invariant"})
    EXPECT_EQ(keys.count(key), 1u) << key;
}

TEST(OptionTable, SetThenGetRoundTrips) {
  SimplifyOptions o;
  simplify_option("refresh_fraction").set(o, OptionValue(0.25));
  EXPECT_EQ(o.fast.refresh_fraction, 0.25);
  simplify_option("global_k").set(o, OptionValue(40LL));
  ASSERT_TRUE(o.fast.global_k);
  EXPECT_EQ(*o.fast.global_k, 40);
  EXPECT_EQ(std::get<long long>(*simplify_option("global_k").get(o)), 40);
  simplify_option("global_k").set(o, std::nullopt);
  EXPECT_FALSE(o.fast.global_k);
  simplify_option("screening").set(o, OptionValue(false));
  EXPECT_FALSE(o.fast.screening);
  simplify_option("method").set(o, OptionValue(std::string("exact")));
  EXPECT_EQ(o.method, SimplifyMethod::Exact);
  simplify_option("placements").set(o, OptionValue(std::vector<double>{0.5}));
  EXPECT_EQ(o.fast.placements, std::vector<double>{0.5});
  simplify_option("max_dihedral").set(o, OptionValue(120.0));
  EXPECT_EQ(o.legality.max_dihedral_degrees, 120.0);
}

TEST(OptionTable, RangesAreCheckedAtTheirEnds) {
  const OptionSpec& refresh = simplify_option("refresh_fraction");  // [0.001, 1]
  EXPECT_NO_THROW(check_option(refresh, OptionValue(0.001), "x"));
  EXPECT_NO_THROW(check_option(refresh, OptionValue(1.0), "x"));
  EXPECT_THROW(check_option(refresh, OptionValue(1.0000001), "x"), ParameterError);
  EXPECT_THROW(check_option(refresh, OptionValue(std::nan("")), "x"), ParameterError);
  EXPECT_THROW(check_option(refresh, std::nullopt, "x"), ParameterError);  // not automatic
  const OptionSpec& ratio = simplify_option("ratio");                      // (0, 1)
  EXPECT_THROW(check_option(ratio, OptionValue(0.0), "x"), ParameterError);
  EXPECT_THROW(check_option(ratio, OptionValue(1.0), "x"), ParameterError);
  EXPECT_NO_THROW(check_option(ratio, OptionValue(0.5), "x"));
  const OptionSpec& global_k = simplify_option("global_k");  // [1, 500] or automatic
  EXPECT_NO_THROW(check_option(global_k, std::nullopt, "x"));
  EXPECT_THROW(check_option(global_k, OptionValue(0LL), "x"), ParameterError);
  EXPECT_THROW(check_option(global_k, OptionValue(501LL), "x"), ParameterError);
  EXPECT_THROW(check_option(global_k, OptionValue(40.0), "x"), ParameterError);  // not an integer
  try {
    check_option(global_k, OptionValue(0LL), "--global-k");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "--global-k: expected an integer in [1, 500], or left automatic, got 0");
  }
  const OptionSpec& placements = simplify_option("placements");
  EXPECT_THROW(check_option(placements, OptionValue(std::vector<double>{}), "x"), ParameterError);
  EXPECT_THROW(check_option(placements, OptionValue(std::vector<double>{0.5, 1.5}), "x"),
               ParameterError);
  EXPECT_THROW(check_option(simplify_option("cost"), OptionValue(std::string("l1")), "x"),
               ParameterError);
  // The exact engine's former name is still a method.
  EXPECT_NO_THROW(
      check_option(simplify_option("method"), OptionValue(std::string("partition")), "x"));
  EXPECT_EQ(method_from_name("partition"), SimplifyMethod::Exact);
  EXPECT_STREQ(method_name(SimplifyMethod::Exact), "exact");
}

TEST(OptionTable, TextsParseBack) {
  for (const OptionSpec& s : simplify_option_table()) {
    const Value v = s.get(SimplifyOptions{});
    if (!v) continue;
    EXPECT_EQ(option_value_text(parse_option_value(s, option_value_text(v), s.key)),
              option_value_text(v))
        << s.key;
  }
  const OptionSpec& placements = simplify_option("placements");
  EXPECT_EQ(std::get<std::vector<double>>(*parse_option_value(placements, "0.25,1", "x")),
            (std::vector<double>{0.25, 1.0}));
  EXPECT_THROW(parse_option_value(placements, "0.25,", "x"), ParameterError);
  EXPECT_FALSE(parse_option_value(simplify_option("global_k"), "auto", "x"));
  EXPECT_THROW(parse_option_value(simplify_option("refresh_fraction"), "auto", "x"),
               ParameterError);
  EXPECT_THROW(parse_option_value(simplify_option("k"), "12abc", "x"), ParameterError);
  EXPECT_THROW(parse_option_value(simplify_option("k"), "99999999999999999999", "x"),
               ParameterError);
}

TEST(OptionTable, SimplifyChecksEveryOption) {
  const Mesh sphere = test::icosphere(2);
  SimplifyOptions o;
  o.target_vertices = 100;
  o.ratio = 0.5;
  EXPECT_THROW(simplify(sphere, o), ParameterError);  // both
  o.ratio.reset();
  o.fast.step_weight = -0.5;
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.fast.step_weight.reset();
  o.exact.candidates = 0;
  EXPECT_THROW(simplify(sphere, o), ParameterError);  // every method's options, used or not
}

/// The report's "options": every option the method reads, as given (null: automatic).
TEST(SimplifyJob, ReportListsTheOptionsOfItsMethod) {
  SimplifyJobOptions job;
  job.simplify.target_vertices = 100;
  job.simplify.fast.cost_head = 3;
  job.evaluate = false;
  const SimplifyJobResult r = run_simplify_job(test::icosphere(2), job);
  EXPECT_EQ(r.result.mesh.num_vertices(), 100);
  const nlohmann::json report = nlohmann::json::parse(simplify_report_json(r, job, {}));
  const nlohmann::json& given = report.at("options");
  for (const OptionSpec& s : simplify_option_table())
    EXPECT_EQ(given.contains(s.key), s.used_by(SimplifyMethod::Fast)) << s.key;
  EXPECT_EQ(given.at("cost_head"), 3);
  EXPECT_TRUE(given.at("global_k").is_null());
  EXPECT_FALSE(given.contains("similar"));  // the exact engine's
  EXPECT_TRUE(report.at("input").is_null());
  EXPECT_FALSE(report.contains("metrics"));
}

/// `simplify --help` and docs/cli.md list every option of the table.
TEST(OptionTable, HelpAndDocsListEveryOption) {
  const test::CliRun help = test::run_cli("simplify --help");
  ASSERT_EQ(help.code, 0) << help.err;
  std::ifstream docs(std::string(SPECSIMP_TEST_DATA_DIR) + "/../../docs/cli.md");
  std::stringstream text;
  text << docs.rdbuf();
  ASSERT_FALSE(text.str().empty());
  for (const OptionSpec& s : simplify_option_table()) {
    EXPECT_NE(help.out.find(s.flag), std::string::npos) << s.flag;
    EXPECT_NE(text.str().find("`" + s.flag), std::string::npos) << s.flag << " in docs/cli.md";
  }
}

}  // namespace
}  // namespace specsimp
