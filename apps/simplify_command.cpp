// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify`: read, repair, simplify, evaluate, write every output or none.
#include "commands.h"
#include "early_eigenpairs.h"
#include "progress_line.h"
#include "report_html.h"
#include "validators.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace specsimp::cli {

RepairOptions repair_options(bool repair, bool drop_nonorientable) {
  RepairOptions options;
  options.split_non_manifold = repair;
  options.non_orientable = drop_nonorientable ? NonOrientable::Drop
                           : repair           ? NonOrientable::Cut
                                              : NonOrientable::Refuse;
  return options;
}

PrepareOptions file_prepare_options(const std::string& name, const ReadInfo& read_info,
                                    const RepairOptions& repair) {
  PrepareOptions o;
  o.repair = repair;
  o.name = name;
  o.source_to_mesh = read_info.file_to_mesh;
  o.face_to_source = read_info.face_to_file;
  o.index_note = "0-based vertex indices of the file";
  o.face_source = "the file";
  o.split_hint = "--repair splits it into a manifold mesh";
  o.non_orientable_hint = "--repair cuts it open along a seam, --drop-nonorientable removes it";
  o.all_dropped_hint = "--repair cuts them open instead";
  auto counted = [](Index n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (read_info.triangulated_polygons > 0)
    o.earlier_changes =
        "triangulated " + counted(read_info.triangulated_polygons, "polygon", "polygons");
  if (read_info.dropped_unreferenced > 0)
    o.earlier_changes += (o.earlier_changes.empty() ? "" : ", ") + std::string("dropped ") +
                         counted(read_info.dropped_unreferenced, "unreferenced vertex",
                                 "unreferenced vertices") +
                         " of the file";
  return o;
}

Mesh prepare_input(const std::string& path, const RepairOptions& repair,
                   const std::function<void(const std::string&)>& warn) {
  ReadInfo read_info;
  Mesh mesh = read_mesh(path, &read_info);
  naming_file(path, [&] { check_far_outlier(mesh, read_info.file_to_mesh); });
  const std::string changes =
      prepare_mesh(mesh, file_prepare_options(path, read_info, repair)).changes;
  if (changes.empty()) return mesh;
  const std::string line = "specsimp: warning: " + printable(path) + ": " + printable(changes);
  if (warn)
    warn(line);
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  return mesh;
}

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// Signals that end the process (Ctrl-C, kill, hang-up, quit).
constexpr int kTerminationSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
volatile sig_atomic_t g_writing = 0;  // outputs are being written
volatile sig_atomic_t g_pending = 0;  // signal received meanwhile (0: none)

void on_termination(int sig) {
  if (g_writing) {
    g_pending = sig;
    return;
  }
  signal(sig, SIG_DFL);  // the default action: terminate, with the usual status
  raise(sig);
}

/// While alive, a termination signal waits until the outputs are written and renamed,
/// so an interrupted run never leaves a temporary output behind (each output is a
/// temporary file renamed into place; interrupted before the writes, nothing is left).
class TerminationDeferred {
 public:
  TerminationDeferred() { g_writing = 1; }
  ~TerminationDeferred() {
    g_writing = 0;
    if (g_pending) on_termination(g_pending);
  }
  TerminationDeferred(const TerminationDeferred&) = delete;
  TerminationDeferred& operator=(const TerminationDeferred&) = delete;
};

}  // namespace

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodInfo& m : simplify_methods()) names.push_back(m.name);
  return names;
}

std::string methods_help() {
  std::string help;
  for (const MethodInfo& m : simplify_methods())
    help += (help.empty() ? "" : "; ") + std::string(m.name) + " (" +
            (help.empty() ? "default: " : "") + m.summary + ")";
  return help;
}

std::string method_defaults(int MethodInfo::*field) {
  // Methods sharing a value are named together: "30 for fast, 15 for partition and lowpass".
  std::vector<std::pair<int, std::vector<std::string>>> groups;
  for (const MethodInfo& m : simplify_methods()) {
    if (m.*field == 0) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == m.*field; });
    if (it == groups.end())
      groups.push_back({m.*field, {m.name}});
    else
      it->second.push_back(m.name);
  }
  std::string text;
  for (const auto& [value, names] : groups) {
    text += (text.empty() ? "" : ", ") + std::to_string(value) + " for ";
    for (size_t i = 0; i < names.size(); ++i)
      text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return text;
}

void install_termination_handlers() {
  for (int sig : kTerminationSignals) signal(sig, on_termination);
  // Past a file size limit (ulimit -f) a write then fails with EFBIG, which the writers
  // report in one line, instead of the process being killed without a word.
  signal(SIGXFSZ, SIG_IGN);
}

CLI::App* add_simplify_command(CLI::App& app, SimplifyArgs& args) {
  CLI::App* simp_cmd = app.add_subcommand(
      "simplify", "Simplify a mesh, preserving its Laplacian spectrum (default: the fast engine)");
  // --help lists the options in these groups, in this order. An option whose value is
  // absent or chosen per method unless given shows no "=default" (the help says it).
  const std::string essentials = "Essentials", output = "Output", evaluation = "Evaluation",
                    input_repair = "Input repair", tuning = "Engine tuning",
                    fast = "Engine tuning: fast", exact = "Engine tuning: partition (thesis)";
  simp_cmd->add_option("input", args.input, "Input mesh (.obj .off .ply .stl)")->required();
  simp_cmd->add_option("-o,--output", args.output, "Output mesh (.obj .off .ply)")
      ->required()
      ->group(essentials);
  auto* target_opt = simp_cmd
                         ->add_option("--target", args.options.target_vertices,
                                      "Vertices to keep (this or --ratio)")
                         ->check(integer_in(1, std::numeric_limits<Index>::max()))
                         ->default_str("")
                         ->group(essentials);
  auto* ratio_opt = simp_cmd
                        ->add_option("--ratio", args.options.ratio,
                                     "Fraction of vertices to keep, in (0, 1) (this or --target)")
                        ->check(real_in(0.0, 1.0, true, true))
                        ->default_str("")
                        ->group(essentials);
  target_opt->excludes(ratio_opt);
  simp_cmd->add_option("--method", args.method, methods_help())
      ->check(CLI::IsMember(method_names()))
      ->group(essentials);
  simp_cmd
      ->add_option("--k", args.options.k,
                   "Eigenvalues preserved per partition (default: " +
                       method_defaults(&MethodInfo::default_k) + ")")
      ->check(integer_in(1, 500))
      ->default_str("")
      ->group(essentials);
  simp_cmd
      ->add_option("--partitions", args.options.partitions,
                   "Partitions at the finest level (default: one per N input vertices, N = " +
                       method_defaults(&MethodInfo::vertices_per_partition) + ")")
      ->check(integer_in(0, 1000000))
      ->default_str("")
      ->group(essentials);
  simp_cmd->add_option("--threads", args.options.threads, "Worker threads (0: all cores)")
      ->check(integer_in(0, 1024))
      ->group(essentials);

  simp_cmd->add_option("--P", args.P, "Write the projection P (Matrix Market .mtx)")
      ->default_str("")
      ->group(output);
  simp_cmd->add_option("--report", args.report, "Write a JSON report")
      ->default_str("")
      ->group(output);
  simp_cmd
      ->add_option("--report-html", args.report_html,
                   "Write an interactive HTML report: input and output side by side")
      ->default_str("")
      ->group(output);
  simp_cmd
      ->add_flag("--overwrite", args.overwrite,
                 "Allow an output to replace the input file (otherwise refused)")
      ->group(output);
  simp_cmd->add_flag("-q,--quiet", args.quiet, "Print nothing but errors")->group(output);
  simp_cmd->add_flag("-v,--verbose", args.verbose, "Print per-level details")->group(output);

  simp_cmd->add_option("--eval-k", args.eval_k, "Eigenvectors in the evaluation's functional map")
      ->check(integer_in(1, 2000))
      ->group(evaluation);
  simp_cmd->add_flag("--no-eval", args.no_eval, "Skip the spectral evaluation")->group(evaluation);

  simp_cmd
      ->add_flag("--repair", args.repair,
                 "Split non-manifold edges into a manifold mesh and cut non-orientable "
                 "components open along a seam (otherwise such input is refused)")
      ->group(input_repair);
  simp_cmd
      ->add_flag("--drop-nonorientable", args.drop_nonorientable,
                 "Remove the components that cannot be oriented (a Moebius strip) "
                 "instead of refusing the mesh or cutting them open")
      ->group(input_repair);

  simp_cmd->add_option("--cost", args.cost, "Eigenvalue distance")
      ->check(CLI::IsMember({"levd", "l2"}))
      ->group(tuning);
  simp_cmd
      ->add_option("--max-dihedral", args.options.legality.max_dihedral_degrees,
                   "Dihedral-angle limit in degrees (legality rule 4)")
      ->check(real_in(0.0, 180.0))
      ->group(tuning);
  simp_cmd
      ->add_flag("--no-surface-check", args.no_surface_check,
                 "Allow collapses that turn a triangle against the input surface where "
                 "it lies (legality rule 5 off; every method)")
      ->group(tuning);

  simp_cmd
      ->add_option("--placements", args.options.fast.placements,
                   "Merged positions tried, as alpha in (1-alpha) u + alpha v")
      ->delimiter(',')
      ->check(real_in(0.0, 1.0))
      ->group(fast);
  simp_cmd
      ->add_option("--refresh", args.options.fast.refresh_fraction,
                   "Exact eigensolve after losing this fraction of a partition")
      ->check(real_in(0.001, 1.0))
      ->group(fast);
  simp_cmd
      ->add_option("--placement-margin", args.options.fast.placement_margin,
                   "Correct only the placements whose screened cost is within this "
                   "relative margin of the best one (negative: all)")
      ->check(finite_real())
      ->group(fast);
  simp_cmd
      ->add_option("--global-stage", args.options.fast.global_stage,
                   "Partitioned meshes: the partitions stop at this many times the "
                   "target (automatic partitions: no later than at 1,000 vertices each, "
                   "20,000 in all) and one partition over the whole mesh finishes (<= 1: "
                   "none)")
      ->check(real_in(0.0, 1000.0))
      ->group(fast);
  simp_cmd
      ->add_option("--final-stage", args.options.fast.final_stage,
                   "One-partition meshes: the level stops at this many times the target "
                   "and a final stage with more eigenvalues finishes (<= 1: none)")
      ->check(real_in(0.0, 1000.0))
      ->group(fast);
  simp_cmd
      ->add_option("--global-k", args.options.fast.global_k,
                   "Eigenvalues of the global or final stage (0: target/20 in [k, 100] "
                   "when partitioned, 2k on one partition; at most target/3)")
      ->check(integer_in(0, 500))
      ->group(fast);
  simp_cmd
      ->add_option("--cost-head", args.options.fast.cost_head,
                   "Eigenvalues the key weighs by L_evd's terms, those beyond by their "
                   "relative error (-1: k/2 in the final stage, none elsewhere; 0: none)")
      ->check(integer_in(-1, 500))
      ->group(fast);
  simp_cmd
      ->add_option("--step-weight", args.options.fast.step_weight,
                   "Weight of a collapse's own spectral change (L_evd between the "
                   "spectra before and after) beside its change of the distance to the input's "
                   "spectrum (-1: 2 on one-partition meshes, 0 on partitioned ones; 0: that "
                   "change alone)")
      ->check(real_in(-1.0, 1e12))
      ->group(fast);
  simp_cmd
      ->add_option("--geometric-weight", args.options.fast.geometric_weight,
                   "Weight of the plane-quadric (shape) error beside the spectral cost "
                   "in a collapse's key (-1: 30 on one-partition meshes, 300 on partitioned "
                   "ones; 0: spectral cost alone)")
      ->check(real_in(-1.0, 1e12))
      ->group(fast);
  simp_cmd
      ->add_option("--rescore-every", args.options.fast.rescore_every,
                   "Re-estimate all candidates after this many collapses (0: local only)")
      ->check(integer_in(0, 1000000000))
      ->group(fast);
  simp_cmd
      ->add_flag("--no-screening", args.no_screening,
                 "Correct every candidate's estimate, not only the one at the top "
                 "of the queue (slower, slightly better)")
      ->group(fast);
  simp_cmd
      ->add_flag("--no-local-correction", args.no_local_correction,
                 "Plain first-order estimates (no local enrichment)")
      ->group(fast);
  simp_cmd
      ->add_flag("--raw-eigenvalues", args.raw_eigenvalues,
                 "Compare eigenvalues as they are, not at the scale of the input's "
                 "area (a collapse that shrinks the surface is then not charged for it)")
      ->group(fast);

  simp_cmd
      ->add_option("--similar", args.options.exact.similar,
                   "Similar collapses after each full sweep (x)")
      ->check(integer_in(0, 1000))
      ->group(exact);
  simp_cmd
      ->add_option("--candidates", args.options.exact.candidates,
                   "Candidate set for the similar collapses (n)")
      ->check(integer_in(1, 100000))
      ->group(exact);
  return simp_cmd;
}

int run_simplify(SimplifyArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  args.options.legality.check_input_surface = !args.no_surface_check;
  args.options.fast.screening = !args.no_screening;
  args.options.fast.local_correction = !args.no_local_correction;
  args.options.fast.scale_invariant = !args.raw_eigenvalues;
  args.options.method = method_from_name(args.method);
  args.options.cost = args.cost == "l2" ? SpectralCost::L2 : SpectralCost::Levd;
  check_writable(args.output, {".obj", ".off", ".ply"}, "-o", "the output mesh");
  if (!args.P.empty()) check_writable(args.P, {".mtx"}, "--P", "the projection");
  if (!args.report.empty()) check_writable(args.report, {".json"}, "--report", "the report");
  if (!args.report_html.empty())
    check_writable(args.report_html, {".html"}, "--report-html", "the HTML report");
  const std::pair<const char*, const std::string*> outputs_given[] = {
      {"-o", &args.output},
      {"--P", &args.P},
      {"--report", &args.report},
      {"--report-html", &args.report_html}};
  for (const auto& [option, path] : outputs_given)
    if (!path->empty()) check_not_input(args.input, *path, option, args.overwrite);
  args.options.threads = specsimp::cli::capped_threads(args.options.threads, args.quiet);

  ProgressLine line(!args.quiet, t0);
  line.phase("reading and repairing " + printable(fs::path(args.input).filename().string()));
  const RepairOptions repair = repair_options(args.repair, args.drop_nonorientable);
  Mesh input = specsimp::cli::prepare_input(args.input, repair,
                                            [&](const std::string& w) { line.print(w); });
  const Index target = resolve_target(input.num_vertices(), args.options);  // validates
  // One warning line suggests a faster setting when a run of the exact engine looks long.
  const bool exact = args.options.method == SimplifyMethod::Exact;
  bool warned_slow = false;
  args.options.progress = [&](const SimplifyProgress& p) {
    line.update(p);
    if (!exact || warned_slow || args.quiet || p.seconds_left < kSlowRunSeconds) return true;
    warned_slow = true;
    char text[200];
    std::snprintf(text, sizeof text,
                  "specsimp: warning: the thesis engine needs about %.0f more minutes here; "
                  "--method fast (the default) or more --partitions is much faster",
                  std::ceil(p.seconds_left / 60.0));
    line.print(text);
    return true;
  };
  // The evaluation and the HTML report's metrics take the same eigenpairs of the input.
  EarlyEigenpairs early(
      input, args.eval_k,
      (!args.no_eval || !args.report_html.empty()) &&
          EarlyEigenpairs::worth(input, target, args.eval_k, args.options.threads));
  const SimplifyResult r = naming_file(args.input, [&] { return simplify(input, args.options); });

  SpectralEvaluation e;
  double eval_seconds = 0;  // after the simplification (the early eigenpairs: during it)
  if (!args.no_eval) {
    const auto te = std::chrono::steady_clock::now();
    const std::string k = " (k " + std::to_string(args.eval_k) + ")";
    line.phase("evaluation: eigenpairs of the input" + k);
    const bool early_pairs = naming_file(args.input, [&] { return early.pairs() != nullptr; });
    line.phase(early_pairs ? "evaluation: eigenpairs of the output" + k
                           : "evaluation: eigenpairs of the input and the output" + k);
    EvaluationOptions eo;
    eo.k_eval = args.eval_k;
    e = naming_file(args.input, [&] { return early.evaluate(r.mesh, r.P, eo); });
    eval_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
  }

  // Every output is made in memory first, then all are written together: all or none.
  line.phase("writing");
  std::vector<FileContents> outputs{{args.output, mesh_file_contents(args.output, r.mesh)}};
  std::vector<std::pair<std::string, std::string>> written{{args.output, "the mesh"}};
  if (!args.P.empty()) {
    outputs.push_back({args.P, matrix_market_contents(args.P, r.P)});
    written.push_back({args.P, "the projection P"});
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!args.report.empty()) {
    specsimp::cli::ReportInputs in;
    in.input = args.input;
    in.output = args.output;
    in.method = args.method;
    in.cost = args.cost;
    in.options = &args.options;
    in.repair = args.repair;
    in.nonorientable = non_orientable_name(repair.non_orientable);
    in.eval_k = args.no_eval ? 0 : args.eval_k;
    in.evaluation = &e;
    in.eval_seconds = eval_seconds;
    in.wall_seconds = total;
    const json j = specsimp::cli::simplify_report_json(r, in);
    outputs.push_back({args.report, json_text(j, 2) + "\n"});
    written.push_back({args.report, "the JSON report"});
  }
  if (!args.report_html.empty()) {
    line.phase("HTML report: eigenpairs and fields of both meshes (k " +
               std::to_string(args.eval_k) + ")");
    const std::string page = specsimp::cli::simplify_report_html(
        args.input, input, args.method, r.mesh, r.P, args.eval_k, total, early.pairs());
    if (!page.empty()) {
      outputs.push_back({args.report_html, page});
      written.push_back({args.report_html, "the HTML report"});
    }
  }
  line.phase("writing");
  {
    TerminationDeferred deferred;  // Ctrl-C or kill now waits until the outputs are renamed
    write_files_atomic(outputs);
  }
  line.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!r.reached_target)
    std::fprintf(stderr, "specsimp: warning: %s\n", printable(r.message).c_str());
  if (!args.quiet) {
    std::printf(
        "%s: %d -> %d vertices in %.2f s wall (reading and repair %.2f s, simplify "
        "%.2f s, evaluation %.2f s, %ld eigensolves)\n",
        printable(args.output).c_str(), r.input_vertices, r.mesh.num_vertices(), wall,
        total - r.seconds_total - eval_seconds, r.seconds_total, eval_seconds, r.eigensolves);
    if (args.verbose)
      for (const LevelReport& l : r.levels)
        std::printf(
            "  level: %d partitions, %d batches, %d -> %d vertices, %ld eigensolves, %.2f s\n",
            l.partitions, l.batches, l.vertices_before, l.vertices_after, l.eigensolves, l.seconds);
    if (!args.no_eval) {
      std::printf(
          "||C||_L %.6g  ||C||_D %.6g  (k=%d)  L_evd(1-%d) %.6g  eig. rel. err. 1-%d %.4g  "
          "1-%d %.4g\n",
          e.CL, e.CD, e.k_used, e.k_levd_used, e.levd15, e.k_levd_used, e.eig_rel_err_15,
          e.compared, e.eig_rel_err_100);
      if (!e.hks_diag_err.empty())
        std::printf("diag. HKS rel. err. %s\n", hks_diag_text(e).c_str());
      print_cut_note(e);
      if (const std::string words = quality_words(e); !words.empty())
        std::printf("%s\n", words.c_str());
    }
    std::printf("%s\n", written_files_line(written).c_str());
  }
  return r.reached_target ? 0 : 3;
}

}  // namespace specsimp::cli
