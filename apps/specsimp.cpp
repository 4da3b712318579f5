// specsimp command-line tool: parse -> options struct -> library call -> exit code.
// Exit codes: 0 success, 1 input/numerical error, 2 usage error.
#include "commands.h"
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
#include <specsimp/version.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <thread>
#include <string>
#include <vector>


namespace specsimp::cli {

/// Reads a mesh for simplification and makes what can be repaired without guessing
/// manifold and oriented (repair_mesh), with one warning line saying what changed.
/// `split_non_manifold`: also split non-manifold elements (--repair); otherwise
/// non-manifold input is refused naming the first offending element by its index in
/// the file.
Mesh prepare_input(const std::string& path, bool split_non_manifold) {
  ReadInfo read_info;
  Mesh mesh = read_mesh(path, &read_info);
  naming_file(path, [&] { check_far_outlier(mesh, read_info.file_to_mesh); });
  std::string changes;
  if (read_info.triangulated_polygons > 0)
    changes = "triangulated " + std::to_string(read_info.triangulated_polygons) + " polygons";
  if (read_info.dropped_unreferenced > 0)
    changes += (changes.empty() ? "" : ", ") + std::string("dropped ") +
               std::to_string(read_info.dropped_unreferenced) + " unreferenced vertices of the file";
  changes = prepare_mesh(mesh, split_non_manifold, path, read_info.file_to_mesh,
                         "0-based vertex indices of the file",
                         "--repair splits it into a manifold mesh", changes)
                .changes;
  if (!changes.empty())
    std::fprintf(stderr, "specsimp: warning: %s: %s\n", path.c_str(), changes.c_str());
  return mesh;
}

}  // namespace specsimp::cli

namespace {

using json = nlohmann::json;
using namespace specsimp;
using specsimp::cli::check_writable;
using specsimp::cli::finite_real;
using specsimp::cli::integer_in;
using specsimp::cli::metrics_json;
using specsimp::cli::naming;
using specsimp::cli::naming_file;
using specsimp::cli::real_in;
using specsimp::cli::to_vector;


// ---- info -------------------------------------------------------------------------
struct InfoArgs {
  std::string input;
  int k = 10;
  bool json = false;
};

int run_info(const InfoArgs& args) {
  ReadInfo read_info;
  const Mesh mesh = read_mesh(args.input, &read_info);
  const MeshStats s = naming_file(args.input, [&] { return mesh_stats(mesh); });
  Eigen::VectorXd values;
  std::string eig_note;
  if (s.manifold && mesh.num_vertices() > args.k) {
    values = specsimp::cli::zero_round_off(naming_file(args.input, [&] {
      check_far_outlier(mesh, read_info.file_to_mesh);
      const Mesh unit = unit_area_copy(mesh);
      EigenSolverOptions eo;
      eo.compute_vectors = false;
      return generalized_eigs(cotan_laplacian(unit), barycentric_mass(unit), args.k, eo).values;
    }));
  } else {
    eig_note = s.manifold ? "too few vertices" : "not computed (non-manifold)";
  }
  // What simplify sees: the same counting after its automatic repairs (repair_mesh with
  // the default options), so that info and simplify agree on what is refused.
  Mesh repaired = mesh;
  const RepairReport repair = naming_file(args.input, [&] { return repair_mesh(repaired); });
  const MeshStats after = mesh_stats(repaired);
  const std::string verdict =
      after.manifold && repair.orientable
          ? (repair.changed() ? "accepted after repairs: " + repair.summary() : "accepted as is")
          : !after.manifold
              ? "refused without --repair: " + describe_non_manifold(after) + " after the automatic repairs"
              : "refused: not orientable";
  if (args.json) {
    json j = {{"file", args.input},
              {"simplify", {{"verdict", verdict},
                            {"manifold_after_repair", after.manifold},
                            {"non_manifold_edges_after_repair", after.non_manifold_edges},
                            {"non_manifold_vertices_after_repair", after.non_manifold_vertices}}},
              {"vertices", s.vertices},
              {"faces", s.faces},
              {"edges", s.edges},
              {"components", s.components},
              {"boundary_loops", s.boundary_loops},
              {"boundary_edges", s.boundary_edges},
              {"genus", s.genus_defined ? json(s.genus) : json(nullptr)},
              {"orientable", s.orientable},
              {"euler_characteristic", s.euler_characteristic},
              {"manifold", s.manifold},
              {"oriented", s.oriented},
              {"non_manifold_edges", s.non_manifold_edges},
              {"non_manifold_vertices", s.non_manifold_vertices},
              {"area", s.area},
              {"bbox_min", {s.bbox_min.x(), s.bbox_min.y(), s.bbox_min.z()}},
              {"bbox_max", {s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z()}},
              {"file_vertices", read_info.file_vertices},
              {"dropped_unreferenced", read_info.dropped_unreferenced},
              {"triangulated_polygons", read_info.triangulated_polygons},
              {"eigenvalues_unit_area", to_vector(values)}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("file:            %s\n", args.input.c_str());
  std::printf("vertices:        %d\n", s.vertices);
  std::printf("faces:           %d\n", s.faces);
  std::printf("edges:           %d\n", s.edges);
  std::printf("components:      %d\n", s.components);
  std::printf("boundary loops:  %d\n", s.boundary_loops);
  if (s.genus_defined)
    std::printf("genus:           %d\n", s.genus);
  else
    std::printf("genus:           not defined (%s)\n", s.manifold ? "not orientable" : "not manifold");
  std::printf("euler char.:     %d\n", s.euler_characteristic);
  std::printf("manifold:        %s", s.manifold ? "yes" : "no");
  if (!s.manifold)
    std::printf(" (%d non-manifold edges, %d non-manifold vertices)", s.non_manifold_edges,
                s.non_manifold_vertices);
  std::printf("\noriented:        %s\n", s.oriented ? "yes" : "no");
  std::printf("simplify:        %s\n", verdict.c_str());
  std::printf("area:            %.10g\n", s.area);
  if (read_info.dropped_unreferenced)
    std::printf("dropped:         %d unreferenced vertices\n", read_info.dropped_unreferenced);
  if (read_info.triangulated_polygons)
    std::printf("triangulated:    %d polygons\n", read_info.triangulated_polygons);
  if (values.size()) {
    std::printf("eigenvalues (unit area, first %d):\n ", static_cast<int>(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i) std::printf(" %.6g", values[i]);
    std::printf("\n");
  } else {
    std::printf("eigenvalues:     %s\n", eig_note.c_str());
  }
  return 0;
}

// ---- eval -------------------------------------------------------------------------
struct EvalArgs {
  std::string fine, coarse, P;
  int k = 100;
  int k_levd = 15;
  bool json = false;
};

int run_eval(const EvalArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  ReadInfo fine_info, coarse_info;
  const Mesh fine = read_mesh(args.fine, &fine_info);
  const Mesh coarse = read_mesh(args.coarse, &coarse_info);
  naming_file(args.fine, [&] { check_far_outlier(fine, fine_info.file_to_mesh); });
  naming_file(args.coarse, [&] { check_far_outlier(coarse, coarse_info.file_to_mesh); });
  Eigen::SparseMatrix<double> P;
  std::string p_source;
  if (!args.P.empty()) {
    P = read_matrix_market(args.P);
    naming_file(args.P, [&] { check_projection(P, coarse.num_vertices(), fine.num_vertices()); });
    p_source = args.P;
  } else {
    P = closest_point_projection(fine, coarse.V);
    p_source = "closest-point";
  }
  EvaluationOptions eo;
  eo.k_eval = args.k;
  eo.k_levd = args.k_levd;
  const SpectralEvaluation e = naming_file(args.coarse + " against " + args.fine,
                                           [&] { return evaluate_spectral(fine, coarse, P, eo); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (args.json) {
    json j = specsimp::cli::eval_json(args.fine, args.coarse, p_source, fine.num_vertices(),
                                      coarse.num_vertices(), e);
    j["seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("fine:    %s (%d vertices)\n", args.fine.c_str(), fine.num_vertices());
  std::printf("coarse:  %s (%d vertices)\n", args.coarse.c_str(), coarse.num_vertices());
  std::printf("P:       %s\n", p_source.c_str());
  std::printf("||C||_L (k=%d):              %.6g\n", e.k_used, e.CL);
  std::printf("||C||_D (k=%d):              %.6g\n", e.k_used, e.CD);
  if (e.fine_zero_eigenvalues > 1 || e.coarse_zero_eigenvalues > 1)
    std::printf("components (zero eigenvalues): fine %d, coarse %d; compared: one zero and "
                "the next %d eigenvalues\n",
                e.fine_zero_eigenvalues, e.coarse_zero_eigenvalues, e.compared - 1);
  std::printf("L_evd (first %d):            %.6g\n", e.k_levd_used, e.levd15);
  std::printf("mean rel. eig. error 1-%d:   %.6g\n", e.k_levd_used, e.eig_rel_err_15);
  std::printf("mean rel. eig. error 1-%d:  %.6g\n", e.compared, e.eig_rel_err_100);
  return 0;
}

// ---- simplify ---------------------------------------------------------------------
struct SimplifyArgs {
  std::string input, output, P, report;
  std::string report_html;  ///< --report-html FILE (report_html.h)
  std::string method = "fast";
  std::string cost = "levd";
  SimplifyOptions options;
  int eval_k = 100;
  bool no_eval = false;
  bool quiet = false;
  bool verbose = false;
  bool repair = false;
  bool no_surface_check = false, no_screening = false, no_local_correction = false;
};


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

/// Progress bar on stderr, only when stderr is a terminal.
class ProgressBar {
 public:
  ProgressBar(Index start, bool enabled) : start_(start), enabled_(enabled && isatty(2)) {}
  void update(Index current, Index target) {
    if (!enabled_) return;
    const double f = start_ > target ? double(start_ - current) / double(start_ - target) : 1.0;
    const int width = 40, filled = static_cast<int>(std::clamp(f, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r[%s%s] %3d%%  %d vertices", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), static_cast<int>(100 * f), current);
    if (seconds_left_ >= 0) std::fprintf(stderr, "  ~%.0f s left   ", seconds_left_);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }
  /// Shown after the count; negative: unknown.
  void set_seconds_left(double seconds) { seconds_left_ = seconds; }

 private:
  Index start_;
  bool enabled_;
  bool drawn_ = false;
  double seconds_left_ = -1;
};

int run_simplify(SimplifyArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  args.options.legality.check_input_surface = !args.no_surface_check;
  args.options.screening = !args.no_screening;
  args.options.local_correction = !args.no_local_correction;
  args.options.method = method_from_name(args.method);
  args.options.cost = args.cost == "l2" ? SpectralCost::L2 : SpectralCost::Levd;
  check_writable(args.output, {".obj", ".off", ".ply"}, "-o", "the output mesh");
  if (!args.P.empty()) check_writable(args.P, {".mtx"}, "--P", "the projection");
  if (!args.report.empty()) check_writable(args.report, {".json"}, "--report", "the report");
  if (!args.report_html.empty())
    check_writable(args.report_html, {".html"}, "--report-html", "the HTML report");
  args.options.threads = specsimp::cli::capped_threads(args.options.threads, args.quiet);

  Mesh input = specsimp::cli::prepare_input(args.input, args.repair);
  resolve_target(input.num_vertices(), args.options);  // validate before any work
  ProgressBar bar(input.num_vertices(), !args.quiet);
  // The bar shows the share done and, for the exact engine (whose cost model is worth
  // showing), the time left; one warning line suggests a faster setting when that run
  // looks long.
  const bool exact = args.options.method == SimplifyMethod::Exact;
  bool warned_slow = false;
  args.options.progress = [&](const SimplifyProgress& p) {
    if (exact) bar.set_seconds_left(p.seconds_left);
    bar.update(p.vertices, p.target);
    if (!exact || warned_slow || args.quiet || p.seconds_left < kSlowRunSeconds) return true;
    warned_slow = true;
    bar.finish();
    std::fprintf(stderr,
                 "specsimp: warning: the thesis engine needs about %.0f more minutes here; "
                 "--method fast (the default) or more --partitions is much faster\n",
                 std::ceil(p.seconds_left / 60.0));
    return true;
  };
  const SimplifyResult r = naming_file(args.input, [&] { return simplify(input, args.options); });
  bar.finish();

  SpectralEvaluation e;
  double eval_seconds = 0;
  if (!args.no_eval) {
    const auto te = std::chrono::steady_clock::now();
    EvaluationOptions eo;
    eo.k_eval = args.eval_k;
    e = naming_file(args.input, [&] { return evaluate_spectral(input, r.mesh, r.P, eo); });
    eval_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
  }

  // Every output is made in memory first, then all are written together: all or none.
  std::vector<FileContents> outputs{{args.output, mesh_file_contents(args.output, r.mesh)}};
  if (!args.P.empty()) outputs.push_back({args.P, matrix_market_contents(args.P, r.P)});
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!args.report.empty()) {
    specsimp::cli::ReportInputs in;
    in.input = args.input;
    in.output = args.output;
    in.method = args.method;
    in.cost = args.cost;
    in.options = &args.options;
    in.repair = args.repair;
    in.eval_k = args.no_eval ? 0 : args.eval_k;
    in.evaluation = &e;
    in.eval_seconds = eval_seconds;
    in.wall_seconds = total;
    const json j = specsimp::cli::simplify_report_json(r, in);
    outputs.push_back({args.report, j.dump(2) + "\n"});
  }
  if (!args.report_html.empty()) {
    const std::string page = specsimp::cli::simplify_report_html(
        args.input, input, args.method, r.mesh, r.P, args.eval_k, total);
    if (!page.empty()) outputs.push_back({args.report_html, page});
  }
  {
    TerminationDeferred deferred;  // Ctrl-C or kill now waits until the outputs are renamed
    write_files_atomic(outputs);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!r.reached_target)
    std::fprintf(stderr, "specsimp: warning: %s\n", r.message.c_str());
  if (!args.quiet) {
    std::printf("%s: %d -> %d vertices in %.2f s wall (reading and repair %.2f s, simplify "
                "%.2f s, evaluation %.2f s, %ld eigensolves)\n",
                args.output.c_str(), r.input_vertices, r.mesh.num_vertices(), wall,
                total - r.seconds_total - eval_seconds, r.seconds_total, eval_seconds,
                r.eigensolves);
    if (args.verbose)
      for (const LevelReport& l : r.levels)
        std::printf("  level: %d partitions, %d batches, %d -> %d vertices, %ld eigensolves, %.2f s\n",
                    l.partitions, l.batches, l.vertices_before, l.vertices_after, l.eigensolves,
                    l.seconds);
    if (!args.no_eval)
      std::printf("||C||_L %.6g  ||C||_D %.6g  (k=%d)  L_evd(1-%d) %.6g  eig. rel. err. 1-%d %.4g  "
                  "1-%d %.4g\n",
                  e.CL, e.CD, e.k_used, e.k_levd_used, e.levd15, e.k_levd_used, e.eig_rel_err_15,
                  e.compared, e.eig_rel_err_100);
  }
  return r.reached_target ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  for (int sig : kTerminationSignals) signal(sig, on_termination);
  CLI::App app{"specsimp: spectrum-preserving triangle mesh simplification"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", std::string("specsimp ") + specsimp::version());

  InfoArgs info;
  CLI::App* info_cmd = app.add_subcommand("info", "Print topology, area and first eigenvalues");
  info_cmd->add_option("input", info.input, "Mesh file (.obj .off .ply .stl)")->required();
  info_cmd->add_option("--k", info.k, "Number of eigenvalues to print")->check(integer_in(1, 1000));
  info_cmd->add_flag("--json", info.json, "Print JSON");

  EvalArgs eval;
  CLI::App* eval_cmd =
      app.add_subcommand("eval", "Spectral metrics of a coarse mesh against a fine one");
  eval_cmd->add_option("fine", eval.fine, "Fine (original) mesh")->required();
  eval_cmd->add_option("coarse", eval.coarse, "Coarse (simplified) mesh")->required();
  eval_cmd->add_option("--P", eval.P,
                       "Projection, Matrix Market (coarse rows x fine columns); "
                       "default: closest-point projection");
  eval_cmd->add_option("--k", eval.k, "Eigenvectors in the functional map")
      ->check(integer_in(1, 2000));
  eval_cmd->add_option("--k-levd", eval.k_levd, "Eigenvalues in L_evd and the first error")
      ->check(integer_in(1, 2000));
  eval_cmd->add_flag("--json", eval.json, "Print JSON");

  SimplifyArgs simp;
  CLI::App* simp_cmd = app.add_subcommand(
      "simplify", "Simplify a mesh, preserving its Laplacian spectrum (default: the fast engine)");
  simp_cmd->add_option("input", simp.input, "Input mesh (.obj .off .ply .stl)")->required();
  simp_cmd->add_option("-o,--output", simp.output, "Output mesh (.obj .off .ply)")->required();
  auto* target_opt = simp_cmd->add_option("--target", simp.options.target_vertices,
                                          "Vertices to keep")
                        ->check(integer_in(1, std::numeric_limits<Index>::max()));
  auto* ratio_opt = simp_cmd->add_option("--ratio", simp.options.ratio,
                                         "Fraction of vertices to keep, in (0, 1)")
                        ->check(real_in(0.0, 1.0, true, true));
  target_opt->excludes(ratio_opt);
  simp_cmd->add_option("--method", simp.method,
                       "fast (default: estimated eigenvalues, priority queue), partition "
                       "(the thesis: exact eigensolve per trial collapse), or a baseline: "
                       "qem (Garland-Heckbert), lowpass (Lescoat et al. 2020), uniform "
                       "(shortest edge)")
      ->check(CLI::IsMember(specsimp::cli::kMethodNames));
  simp_cmd->add_option("--k", simp.options.k,
                       "Eigenvalues preserved per partition (default: 30 for fast, 15 for "
                       "partition)")
      ->check(integer_in(1, 500));
  simp_cmd->add_option("--partitions", simp.options.partitions,
                       "Partitions at the finest level (default: one per 10000 vertices "
                       "for fast, 200 for partition)")
      ->check(integer_in(0, 1000000));
  simp_cmd->add_option("--similar", simp.options.similar,
                       "Similar collapses after each full sweep (x)")
      ->check(integer_in(0, 1000));
  simp_cmd->add_option("--candidates", simp.options.candidates,
                       "Candidate set for the similar collapses (n)")
      ->check(integer_in(1, 100000));
  simp_cmd->add_option("--cost", simp.cost, "Eigenvalue distance")->check(CLI::IsMember({"levd", "l2"}));
  simp_cmd->add_option("--threads", simp.options.threads, "Worker threads (0: all cores)")
      ->check(integer_in(0, 1024));
  simp_cmd->add_option("--max-dihedral", simp.options.legality.max_dihedral_degrees,
                       "Dihedral-angle limit in degrees (legality rule 4)")
      ->check(real_in(0.0, 180.0));
  simp_cmd->add_flag("--no-surface-check", simp.no_surface_check,
                     "Allow collapses that turn a triangle against the input surface where "
                     "it lies (legality rule 5 off; every method)");
  simp_cmd->add_option("--placements", simp.options.placements,
                       "fast: merged positions tried, as alpha in (1-alpha) u + alpha v")
      ->delimiter(',')
      ->check(real_in(0.0, 1.0));
  simp_cmd->add_option("--refresh", simp.options.refresh_fraction,
                       "fast: exact eigensolve after losing this fraction of a partition")
      ->check(real_in(0.001, 1.0));
  simp_cmd->add_option("--placement-margin", simp.options.placement_margin,
                       "fast: correct only the placements whose screened cost is within this "
                       "relative margin of the best one (negative: all)")
      ->check(finite_real());
  simp_cmd->add_option("--global-stage", simp.options.global_stage,
                       "fast, partitioned meshes: the partitions stop at this many times the "
                       "target and one partition over the whole mesh finishes (<= 1: none)")
      ->check(real_in(0.0, 1000.0));
  simp_cmd->add_option("--global-k", simp.options.global_k,
                       "fast: eigenvalues of the global stage (0: target/20, in [k, 100])")
      ->check(integer_in(0, 500));
  simp_cmd->add_option("--rescore-every", simp.options.rescore_every,
                       "fast: re-estimate all candidates after this many collapses (0: local only)")
      ->check(integer_in(0, 1000000000));
  simp_cmd->add_flag("--no-screening", simp.no_screening,
                     "fast: correct every candidate's estimate, not only the one at the top "
                     "of the queue (slower, slightly better)");
  simp_cmd->add_flag("--no-local-correction", simp.no_local_correction,
                     "fast: plain first-order estimates (no local enrichment)");
  simp_cmd->add_option("--P", simp.P, "Write the projection P (Matrix Market .mtx)");
  simp_cmd->add_option("--report", simp.report, "Write a JSON report");
  simp_cmd->add_option("--report-html", simp.report_html,
                       "Write an interactive HTML report: input and output side by side");
  simp_cmd->add_option("--eval-k", simp.eval_k, "Eigenvectors in the evaluation's functional map")
      ->check(integer_in(1, 2000));
  simp_cmd->add_flag("--no-eval", simp.no_eval, "Skip the spectral evaluation");
  simp_cmd->add_flag("--repair", simp.repair,
                     "Split non-manifold edges and vertices into a manifold mesh (otherwise "
                     "non-manifold input is refused)");
  simp_cmd->add_flag("-q,--quiet", simp.quiet, "Print nothing but errors");
  simp_cmd->add_flag("-v,--verbose", simp.verbose, "Print per-level details");

  specsimp::cli::CompareArgs compare;
  CLI::App* compare_cmd = specsimp::cli::add_compare_command(app, compare);

  if (const std::string problem = specsimp::cli::check_command(app, argc, argv); !problem.empty()) {
    std::fprintf(stderr, "specsimp: usage error: %s (see --help)\n", problem.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
    if (*simp_cmd && simp.options.target_vertices == 0 && simp.options.ratio == 0.0)
      throw CLI::ValidationError("simplify", "give --target N or --ratio r");
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = specsimp::cli::explain_parse_error(app, e);
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "specsimp: usage error: %s (see --help)\n", msg.c_str());
    return 2;
  }

  try {
    if (*info_cmd) return run_info(info);
    if (*eval_cmd) return run_eval(eval);
    if (*simp_cmd) return run_simplify(simp);
    if (*compare_cmd) return specsimp::cli::run_compare(compare);
  } catch (const specsimp::ParameterError& e) {
    std::fprintf(stderr, "specsimp: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "specsimp: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "specsimp: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
