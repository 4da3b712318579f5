// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp compare`: every method side by side on one input.
#include "commands.h"
#include "hks_colors.h"
#include "progress_line.h"
#include "report_html.h"
#include "validators.h"

#include <specsimp/dataset.h>
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

extern char** environ;

namespace specsimp::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// Outcome of one method's child process.
struct MethodRun {
  std::string name;
  int exit_code = -1;
  double wall_seconds = 0;
  double peak_mb = 0;
  double cpu_seconds = 0;  ///< user + system time of the child
  std::string message;  ///< last line of the child's stderr when it failed
};

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

/// A finished child process.
struct ChildRun {
  int exit_code = -1;  ///< exit status, or 128 + signal
  double wall_seconds = 0, cpu_seconds = 0, peak_mb = 0;
};

/// Runs argv (argv[0] a path) with stdout and stderr going to `log`, and waits for it.
/// No shell is involved, so paths may hold any character.
ChildRun run_child(std::vector<std::string> argv_s, const fs::path& log) {
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start " + argv_s[0]);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0)
    if (errno != EINTR) throw Error("lost the child process " + argv_s[0]);
  ChildRun run;
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.peak_mb = usage.ru_maxrss / 1024.0;  // Linux: kilobytes
  run.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                    1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

/// Runs `specsimp simplify` on `input` (compare's prepared copy) for one method in a child process, its stdout and stderr
/// going to DIR/<method>/log.txt; measures wall time, CPU time and the child's peak RSS.
MethodRun run_method(const CompareArgs& args, const std::string& input, const std::string& method,
                     const fs::path& dir) {
  const fs::path log = dir / "log.txt";
  std::vector<std::string> command = {self_executable(), "simplify", input,
                                      "-o", (dir / "mesh.off").string(),
                                      "--P", (dir / "P.mtx").string(),
                                      "--report", (dir / "simplify.json").string(),
                                      "--method", method,
                                      "--target", std::to_string(args.target),
                                      "--threads", std::to_string(args.threads),
                                      "--no-eval", "--quiet"};
  if (method == "fast" && args.key_seed != 0)
    command.insert(command.end(), {"--key-seed", std::to_string(args.key_seed)});
  const ChildRun child = run_child(command, log);
  MethodRun run;
  run.name = method;
  run.exit_code = child.exit_code;
  run.wall_seconds = child.wall_seconds;
  run.cpu_seconds = child.cpu_seconds;
  run.peak_mb = child.peak_mb;
  if (run.exit_code != 0) run.message = last_line(log);
  return run;
}

/// The vertex farthest from the area centroid: a tip (an ear, a finger), where the
/// heat kernel is easy to read.
Index default_hks_vertex(const Mesh& unit) {
  Index best = 0;
  unit.V.rowwise().squaredNorm().maxCoeff(&best);  // unit_area_copy centres at 0
  return best;
}

Index nearest_vertex(const Mesh& mesh, const Eigen::Vector3d& p) {
  Index best = 0;
  (mesh.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

void write_values(const fs::path& path, const Eigen::VectorXd& v) {
  std::ostringstream out;
  out.precision(17);
  for (Eigen::Index i = 0; i < v.size(); ++i) out << v[i] << "\n";
  write_file_atomic(path.string(), out.str());
}

/// The plots script: $SPECSIMP_PLOTS; else, for the executable in its build directory,
/// the source tree's scripts/specsimp_plots.py; else (installed) the one installed with it,
/// <bindir>/../share/specsimp/specsimp_plots.py.
std::string plots_script() {
  return data_file("SPECSIMP_PLOTS", SPECSIMP_SOURCE_PLOTS_SCRIPT, SPECSIMP_INSTALLED_PLOTS_SCRIPT);
}

/// The end of report.md: what each number means, which values are good (the default
/// engine and QEM on two meshes of the thesis set, bench/results/quality-thesis.md) and
/// how to read the pictures.
constexpr const char* kReadingTheNumbers = R"(
## Reading the numbers

Lower is better in every column; 0 is a perfect copy of the input's spectrum.

- **‖C‖_L** (Eq. 4.6): how far the functional map C = Φ̃ᵀ M̃ P Φ is from commuting with
  the two Laplacians, relative to |C|.
- **‖C‖_D**: how far C is from orthonormal, |CᵀC − I|. Entries of −1 on C's diagonal
  are fine: an eigenvector's sign is arbitrary, and a sign flip changes neither norm.
- **L_evd 1-15** (Eq. 3.1, the simplifiers' objective) and **err 1-15**: the first 15
  eigenvalues, the low frequencies that heat kernels, diffusion distances and shape
  descriptors rest on. **err 1-100**: the mean relative error up to k_eval, mostly the
  higher frequencies, where a coarse mesh must lose most.
- **HKS err**: the relative difference between the output's heat kernel signature and
  the input's carried over by P (t as above). It starts from one vertex (by
  default a tip, the farthest from the centroid) and weighs the output near it most; HKS
  diag weighs every vertex alike.
- **HKS diag t**: the same relative M̃-norm error, ‖h̃ − P h‖ / ‖P h‖, for the diagonal
  heat kernel signature h(x) = k_t(x, x) = Σᵢ exp(−λᵢ t) φᵢ(x)² at every vertex (the
  classic HKS descriptor; eigenpairs 1-k_eval of each mesh, through the row's P) at
  t = 0.001, 0.01, 0.1: small, middle and large scales.
- `own` and `closest` differ only in P; the eigenvalue columns do not depend on it.

What values to expect of each method on meshes of several kinds (unit area, closest-point
P, k_eval 100) is tabulated in the specsimp sources, bench/results/quality-*.md and
bench/results/hks-diag.md.

Pictures: `fmap_*.png` show C (red positive, blue negative; a good map is a diagonal
band, a blurred or broken band is where the spectra part); `eigenvalues.png` the first
k_eval eigenvalues of each mesh over the input's; `hks_*.png` the heat kernel signatures
from one reference vertex on one colour scale (HKS err says how far each is from the
input's).
`report.html` shows the same fields on the meshes, in 3D.
)";

/// The times of the diagonal HKS errors in a report's first evaluated method (every
/// method's evaluation has the same).
std::vector<double> hks_diag_times(const json& report) {
  std::vector<double> times;
  for (const json& m : report["methods"]) {
    if (!m.contains("metrics")) continue;
    for (const json& h : m["metrics"]["closest"].value("hks_diag_err", json::array()))
      times.push_back(h["t"].get<double>());
    break;
  }
  return times;
}

std::string markdown_report(const CompareArgs& args, const json& report) {
  std::ostringstream md;
  md << "# specsimp compare: " << markdown_cell(fs::path(args.input).filename().string()) << " ("
     << report["input"]["vertices"].get<int>() << " vertices) -> " << args.target
     << " vertices\n\n";
  const std::string first = "1-" + std::to_string(EvaluationOptions{}.k_levd),
                    all = "1-" + std::to_string(args.k_eval);
  md << "Metrics with k_eval " << args.k_eval
     << " on unit-area meshes (tr M = 1); L_evd and the first error over eigenvalues " << first
     << ". "
        "`own` is the method's own P (tracked through its collapses), `closest` the "
        "closest-point P. HKS error: relative M~-norm difference between the output's heat "
        "kernel signature and the input's carried by the closest-point P (t = "
     << args.hks_t
     << "); HKS diag t: the same error for the diagonal signature k_t(x, x) of every vertex "
        "(eigenpairs 1-k_eval), with the row's P.\n\n";
  const std::vector<double> diag_times = hks_diag_times(report);
  md << "| method | vertices | wall s | cpu s | peak MB | P | ‖C‖_L | ‖C‖_D | L_evd " << first
     << " | err " << first << " | err " << all << " | HKS err |";
  for (double t : diag_times) md << " HKS diag " << fmt(t, "%g") << " |";
  md << "\n|---|---|---|---|---|---|---|---|---|---|---|---|";
  for (size_t i = 0; i < diag_times.size(); ++i) md << "---|";
  md << "\n";
  for (const json& m : report["methods"]) {
    if (!m.contains("metrics")) {
      md << "| " << m["name"].get<std::string>() << " | failed | "
         << fmt(m["wall_seconds"].get<double>(), "%.2f") << " | "
         << fmt(m["cpu_seconds"].get<double>(), "%.2f") << " | "
         << fmt(m["peak_mb"].get<double>(), "%.0f") << " | | | | | | | "
         << markdown_cell(m["message"].get<std::string>()) << " |";
      for (size_t i = 0; i < diag_times.size(); ++i) md << " |";
      md << "\n";
      continue;
    }
    for (const char* kind : {"own", "closest"}) {
      const json& e = m["metrics"][kind];
      md << "| " << m["name"].get<std::string>() << " | " << m["vertices"].get<int>() << " | "
         << fmt(m["wall_seconds"].get<double>(), "%.2f") << " | "
         << fmt(m["cpu_seconds"].get<double>(), "%.2f") << " | "
         << fmt(m["peak_mb"].get<double>(), "%.0f") << " | " << kind << " | "
         << fmt(e["CL"].get<double>()) << " | " << fmt(e["CD"].get<double>()) << " | "
         << fmt(e["levd"].get<double>()) << " | " << fmt(e["eig_rel_err_first"].get<double>())
         << " | " << fmt(e["eig_rel_err_all"].get<double>()) << " | "
         << fmt(m["hks_rel_err"].get<double>()) << " |";
      for (const json& h : e.value("hks_diag_err", json::array()))
        md << " " << (h["err"].is_number() ? fmt(h["err"].get<double>()) : "") << " |";
      md << "\n";
    }
  }
  if (report.contains("cut_note") && report["cut_note"].is_string())
    md << "\nNote: " << report["cut_note"].get<std::string>() << ".\n";
  md << "\nWall time, CPU time (user + system, all threads) and peak memory are those of "
        "the `specsimp simplify` child process (reading the input included, evaluation "
        "excluded).\n";
  md << kReadingTheNumbers;
  return md.str();
}

}  // namespace

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot locate the specsimp executable (/proc/self/exe)");
  return p.string();
}

std::string data_file(const char* env_var, const std::string& in_build,
                      const std::string& installed) {
  if (const char* env = std::getenv(env_var)) return env;
  const fs::path exe_dir = fs::path(self_executable()).parent_path();
  std::error_code ec;
  if (fs::equivalent(exe_dir, SPECSIMP_BUILD_DIR, ec)) return in_build;
  return (exe_dir / installed).lexically_normal().string();
}

CLI::App* add_compare_command(CLI::App& app, CompareArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run several methods on one mesh; metrics, report and pictures");
  cmd->add_option("input", args.input, "Input mesh (.obj .off .ply .stl)")->required();
  cmd->add_option("--target", args.target, "Vertices to keep")
      ->required()
      ->check(integer_in(1, std::numeric_limits<int>::max()));
  std::string names;
  for (const std::string& n : method_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--methods", args.methods,
                  "Comma-separated: " + names + " (default: all; exact only up to " +
                      std::to_string(kExactDefaultMaxVertices) + " input vertices)")
      ->delimiter(',')
      ->transform([](const std::string& m) {  // the exact engine's former name
        return std::string(m == "partition" ? "exact" : m);
      })
      ->check(CLI::IsMember(method_names()))
      ->each([&args](const std::string&) { args.methods_given = true; });
  cmd->add_flag("--repair", args.repair,
                "Split non-manifold edges, cut non-orientable components open (as simplify "
                "--repair)");
  cmd->add_flag("--drop-nonorientable", args.drop_nonorientable,
                "Remove the components that cannot be oriented (as simplify "
                "--drop-nonorientable)");
  cmd->add_option("--out", args.out_dir, "Output directory (created if missing)")->required();
  cmd->add_option("--k-eval", args.k_eval, "Eigenvectors in the functional maps")
      ->check(integer_in(2, kMaxEvalK));
  cmd->add_option("--threads", args.threads, "Worker threads per method (0: all cores)")
      ->check(integer_in(0, 1024));
  cmd->add_option("--key-seed", args.key_seed,
                  "The fast method's --key-seed (another seed, another output of the same "
                  "expected quality; 0: none)")
      ->check(integer_in(0, 1000000000));
  cmd->add_option("--hks-t", args.hks_t, "Heat kernel time on the unit-area meshes")
      ->check(real_in(0.0, 1e6, true));
  cmd->add_option("--hks-vertex", args.hks_vertex,
                  "Reference vertex of the heat kernel signature (default: the vertex "
                  "farthest from the centroid)")
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  cmd->add_flag("--no-plots", args.no_plots, "Do not draw the PNG pictures nor write hks_*.ply");
  cmd->add_flag("--overwrite", args.overwrite,
                "Write into a directory that is not empty and not an earlier compare's "
                "output, or replace the input when it lies in the directory");
  cmd->add_flag("-q,--quiet", args.quiet, "Print nothing but errors");
  return cmd;
}

namespace {

/// The file that marks a directory as compare's output: compare replaces the files of such
/// a directory, or of a new or empty one, and of no other unless --overwrite.
constexpr const char* kMarker = ".specsimp-compare";

/// Throws ParameterError unless compare may write into `out` (already created): it is
/// empty or an earlier compare's output, and the input is not in it (compare replaces the
/// files there, input.off first); --overwrite allows both.
void check_output_directory(const CompareArgs& args, const fs::path& out) {
  if (args.overwrite) return;
  std::error_code ec;
  const fs::path dir = fs::canonical(out, ec);
  const fs::path input = fs::canonical(args.input, ec);
  if (!ec)
    for (fs::path p = input.parent_path(); !p.empty(); p = p.parent_path()) {
      if (p == dir)
        throw ParameterError("the input " + args.input + " is in the output directory " +
                             args.out_dir +
                             ", whose files compare replaces; give another --out, or "
                             "--overwrite to let compare replace them");
      if (p == p.root_path()) break;
    }
  if (fs::exists(out / kMarker, ec) || fs::is_empty(out, ec)) return;
  throw ParameterError("--out " + args.out_dir +
                       " is not empty and not the output of an earlier compare; give a new "
                       "or empty directory, or --overwrite to replace the files compare "
                       "writes there");
}

}  // namespace

int run_compare(const CompareArgs& args) {
  ProgressLine line(!args.quiet, std::chrono::steady_clock::now());
  const fs::path out(args.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw InputError("cannot create output directory " + args.out_dir);
  check_output_directory(args, out);
  check_writable((out / "report.json").string(), {".json"}, "--out", "the report");
  // The input as every method sees it: repaired as simplify repairs it, written once, so
  // that all outputs and projections refer to the same vertices.
  line.phase("reading and repairing " + printable(fs::path(args.input).filename().string()));
  const Mesh input = prepare_input(args.input, repair_options(args.repair, args.drop_nonorientable),
                                   [&](const std::string& w) { line.print(w); });
  const Index n0 = input.num_vertices();
  std::vector<std::string> methods;  // in the given order, each once
  for (const std::string& m : args.methods) {
    if (std::find(methods.begin(), methods.end(), m) != methods.end()) continue;
    if (m == "exact" && !args.methods_given && n0 > kExactDefaultMaxVertices) {
      if (!args.quiet)
        line.print("compare: the thesis engine (exact) is left out above " +
                   std::to_string(kExactDefaultMaxVertices) +
                   " vertices (one eigensolve per trial collapse: minutes); ask for it with "
                   "--methods");
      continue;
    }
    methods.push_back(m);
  }
  if (args.target >= n0)
    throw ParameterError("target " + std::to_string(args.target) + " is not below the input's " +
                         std::to_string(n0) + " vertices");
  if (args.hks_vertex >= n0)
    throw ParameterError("--hks-vertex " + std::to_string(args.hks_vertex) +
                         " is not a vertex of the input (it has " + std::to_string(n0) + ")");
  write_file_atomic((out / kMarker).string(),
                    "This directory is the output of specsimp compare, which replaces its "
                    "files when run again with this --out.\n");
  const std::string input_copy = (out / "input.off").string();
  write_mesh(input_copy, input);

  // The methods run first: a child's peak RSS, as the kernel reports it, includes the
  // memory of this process at the time of the spawn, which stays small until here.
  std::vector<MethodRun> runs;
  for (const std::string& method : methods) {
    fs::create_directories(out / method, ec);
    const std::string which = "method " + std::to_string(runs.size() + 1) + " of " +
                              std::to_string(methods.size()) + ": " + method;
    if (!args.quiet) line.print("compare: " + which + " ...");
    line.phase(which + " (simplify " + std::to_string(n0) + " -> " + std::to_string(args.target) +
               " vertices)");
    runs.push_back(run_method(args, input_copy, method, out / method));
    if (!args.quiet) {
      char done[160];
      std::snprintf(done, sizeof done, "compare: %s: %s in %.2f s", method.c_str(),
                    runs.back().exit_code == 0   ? "done"
                    : runs.back().exit_code == 3 ? "target not reached"
                                                 : "failed",
                    runs.back().wall_seconds);
      line.print(done);
    }
  }
  line.phase("evaluation: eigenpairs of the input (k " + std::to_string(args.k_eval) + ")");

  // Input spectrum and heat kernel, once.
  const Mesh unit = unit_area_copy(input);
  const int k = std::min<int>(args.k_eval, n0 - 1);
  EigenPairs fine_cut;  // with one past the cut, for the evaluations' cut_gap
  const EigenPairs fine = input_eigenpairs(unit, k, fine_cut);
  const Index ref = args.hks_vertex >= 0 ? args.hks_vertex : default_hks_vertex(unit);
  const Eigen::VectorXd hks_in = heat_kernel_signature(fine.values, fine.vectors, ref, args.hks_t);
  write_values(out / "input_hks.txt", hks_in);
  // hks_<input|method>.ply: the meshes coloured by HKS on the input's scale, with pictures.
  const HksScale hks_scale_in = hks_scale(hks_in);
  if (!args.no_plots) {
    const Eigen::MatrixXd rgb = hks_colors(hks_scale_in, hks_in);
    write_mesh((out / "hks_input.ply").string(), input, &rgb);
  }

  json report = {{"input", {{"file", args.input}, {"vertices", n0}, {"faces", input.num_faces()}}},
                 {"target", args.target},
                 {"k_eval", k},
                 {"hks", {{"t", args.hks_t}, {"reference_vertex", ref}}},
                 {"methods", json::array()}};
  json plots = {{"input",
                 {{"name", fs::path(args.input).stem().string()},
                  {"mesh", "input.off"},
                  {"vertices", n0},
                  {"eigenvalues", to_vector(fine.values)},
                  {"hks", "input_hks.txt"}}},
                {"hks", {{"t", args.hks_t}, {"reference_vertex", ref}}},
                {"k_eval", k},
                {"methods", json::array()}};
  bool all_ok = true;
  std::string narrow_cut_text;  ///< cut_note() of the evaluations (they share the input's cut)
  std::vector<HtmlMethodView> html_views;
  for (const MethodRun& run : runs) {
    const std::string& method = run.name;
    const fs::path dir = out / method;
    line.phase("evaluation: " + method + " (both projections, heat kernel signature)");
    json m = {{"name", method},
              {"exit_code", run.exit_code},
              {"wall_seconds", run.wall_seconds},
              {"peak_mb", run.peak_mb},
              {"cpu_seconds", run.cpu_seconds},
              {"message", run.message}};
    // Exit 3: written, but the target was not reached; still evaluated.
    if (run.exit_code != 0 && run.exit_code != 3) {
      all_ok = false;
      report["methods"].push_back(m);
      html_views.emplace_back();
      html_views.back().name = method;
      html_views.back().error = run.message.empty() ? "failed" : run.message;
      line.print("compare: warning: " + method + " failed: " + printable(run.message));
      continue;
    }
    if (run.exit_code == 3) all_ok = false;
    const Mesh coarse = read_mesh((dir / "mesh.off").string());
    const Eigen::SparseMatrix<double> P_own = read_matrix_market((dir / "P.mtx").string());
    const Eigen::SparseMatrix<double> P_cp = closest_point_projection(input, coarse.V);
    write_matrix_market((dir / "P_closest.mtx").string(), P_cp);
    EvaluationOptions eo;
    eo.k_eval = k;
    const SpectralEvaluation e_own =
        evaluate_spectral(fine_cut.values, fine_cut.vectors, coarse, P_own, eo);
    const SpectralEvaluation e_cp =
        evaluate_spectral(fine_cut.values, fine_cut.vectors, coarse, P_cp, eo);
    if (narrow_cut_text.empty()) narrow_cut_text = cut_note(e_cp);
    write_matrix_market((dir / "C_own.mtx").string(), e_own.C.sparseView(0.0, 0.0));
    write_matrix_market((dir / "C_closest.mtx").string(), e_cp.C.sparseView(0.0, 0.0));

    // Heat kernel on the output from the vertex nearest the input's reference.
    const Index cref = nearest_vertex(coarse, input.V.row(ref).transpose());
    const Eigen::VectorXd hks =
        heat_kernel_signature(e_cp.coarse_values, e_cp.coarse_vectors, cref, args.hks_t);
    write_values(dir / "hks.txt", hks);
    if (!args.no_plots) {
      const Eigen::MatrixXd rgb = hks_colors(hks_scale_in, hks);
      write_mesh((out / ("hks_" + method + ".ply")).string(), coarse, &rgb);
    }
    const double hks_err = transfer_error(hks, P_cp, hks_in, e_cp.coarse_mass);

    json simplify_report;
    std::ifstream(dir / "simplify.json") >> simplify_report;
    m["vertices"] = coarse.num_vertices();
    m["reached_target"] = simplify_report.value("reached_target", false);
    m["seconds"] = simplify_report["seconds"];
    m["eigensolves"] = simplify_report["eigensolves"];
    m["hks_reference_vertex"] = cref;
    m["hks_rel_err"] = hks_err;
    m["metrics"] = {{"own", metrics_json(e_own)}, {"closest", metrics_json(e_cp)}};
    m["eigenvalues"] = to_vector(e_cp.coarse_values);
    report["methods"].push_back(m);
    plots["methods"].push_back({{"name", method},
                                {"mesh", method + "/mesh.off"},
                                {"vertices", coarse.num_vertices()},
                                {"eigenvalues", to_vector(e_cp.coarse_values)},
                                {"C", {{"own", method + "/C_own.mtx"},
                                       {"closest", method + "/C_closest.mtx"}}},
                                {"hks", method + "/hks.txt"}});
    html_views.push_back({method, "", coarse, e_cp, P_cp, cref});
  }
  write_file_atomic((out / "compare.json").string(), json_text(plots, 1) + "\n");

  // Pictures (python3-matplotlib); a missing interpreter or script is a warning.
  const std::string script = plots_script();
  report["pictures"] = false;
  if (!args.no_plots) {
    line.phase("pictures (matplotlib)");
    if (!fs::exists(script) || access("/usr/bin/python3", X_OK) != 0) {
      line.print("compare: warning: pictures skipped (no /usr/bin/python3 or no plots script " +
                 script + "; set SPECSIMP_PLOTS)");
    } else {
      if (run_child({"/usr/bin/python3", script, out.string()}, out / "plots_log.txt").exit_code == 0)
        report["pictures"] = true;
      else
        line.print("compare: warning: drawing the pictures failed: " +
                   printable(last_line(out / "plots_log.txt")));
    }
  }
  // The interactive report (report_html.h); a missing template is a warning.
  // Without a template write_report_html() prints a warning of its own: the line goes first.
  if (fs::exists(report_template_path()))
    line.phase("HTML report");
  else
    line.finish();
  HtmlReport html;
  html.title = "specsimp compare: " + fs::path(args.input).filename().string() + " -> " +
               std::to_string(args.target) + " vertices";
  html.subtitle = "Metrics with k_eval " + std::to_string(k) +
                  " on unit-area meshes (tr M = 1); eigenfunctions, heat kernel signature (from "
                  "input vertex " + std::to_string(ref) + ") and curvature on unit-area meshes." +
                  (narrow_cut_text.empty() ? "" : " Note: " + narrow_cut_text + ".");
  html.input_name = fs::path(args.input).filename().string();
  html.input = input;
  html.fine = fine;
  html.hks_reference = ref;
  html.hks_t = args.hks_t;
  html.methods = std::move(html_views);
  html.table = metrics_table(report["methods"]);
  html.table_note = "own: the method's own P; closest: the closest-point P. Wall time, CPU time "
                    "and peak memory are those of the `specsimp simplify` child process.";
  report["html"] = write_report_html((out / "report.html").string(), html, "compare");
  report["cut_note"] = narrow_cut_text.empty() ? json(nullptr) : json(narrow_cut_text);
  write_file_atomic((out / "report.json").string(), json_text(report, 2) + "\n");
  if (!runs.empty() && std::none_of(runs.begin(), runs.end(),
                   [](const MethodRun& r) { return r.exit_code == 0 || r.exit_code == 3; }))
    throw InputError(args.input + ": every method failed (" + runs.front().name + ": " +
                     runs.front().message + ")");
  const std::string md = markdown_report(args, report);
  write_file_atomic((out / "report.md").string(), md);
  line.finish();
  if (!args.quiet) {
    std::fputs(md.c_str(), stdout);
    std::vector<std::pair<std::string, std::string>> written{
        {(out / "report.md").string(), "this report"},
        {(out / "report.json").string(), "its numbers"}};
    if (report["html"].get<bool>())
      written.push_back({(out / "report.html").string(), "the interactive page"});
    written.push_back({(out / "METHOD").string() + "/", "each method's mesh, P and maps"});
    std::printf("\n%s\n", written_files_line(written).c_str());
  }
  return all_ok ? 0 : 3;
}

}  // namespace specsimp::cli
