// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify`: read, repair, simplify, evaluate, write every output or none.
#include "commands.h"
#include "progress_line.h"
#include "report_html.h"
#include "validators.h"

#include <specsimp/dataset.h>
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/options.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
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
  set_file_source(o, name, read_info);
  o.split_hint = "--repair splits it into a manifold mesh";
  o.non_orientable_hint = "--repair cuts it open along a seam, --drop-nonorientable removes it";
  o.all_dropped_hint = "--repair cuts them open instead";
  return o;
}

std::string repair_warning(const std::string& path, const std::string& changes) {
  return "specsimp: warning: " + printable(path) + ": " + printable(changes);
}

Mesh read_job_input(const std::string& path, const SimplifyArgs& args, SimplifyJobOptions& job,
                    const std::function<void(const std::string&)>& warn,
                    MeshAttributes& attributes) {
  ReadInfo read_info;
  attributes = {};
  Mesh input = naming_file(path, [&] {
    return args.attributes == "none" ? read_mesh(path, &read_info)
                                     : read_mesh_with_attributes(path, &attributes, &read_info);
  });
  for (const std::string& note : attributes.dropped) warn(repair_warning(path, note));
  job.prepare =
      file_prepare_options(path, read_info, repair_options(args.repair, args.drop_nonorientable));
  job.warn = [path, warn](const std::string& changes) { warn(repair_warning(path, changes)); };
  return input;
}

Mesh prepare_input(const std::string& path, const RepairOptions& repair,
                   const std::function<void(const std::string&)>& warn) {
  ReadInfo read_info;
  Mesh mesh = read_mesh(path, &read_info);
  naming_file(path, [&] { check_far_outlier(mesh, read_info.file_to_mesh); });
  const std::string changes =
      prepare_mesh(mesh, file_prepare_options(path, read_info, repair)).changes;
  if (changes.empty()) return mesh;
  const std::string line = repair_warning(path, changes);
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

void install_termination_handlers() {
  for (int sig : kTerminationSignals) signal(sig, on_termination);
  // Past a file size limit (ulimit -f) a write then fails with EFBIG, which the writers
  // report in one line, instead of the process being killed without a word.
  signal(SIGXFSZ, SIG_IGN);
}

namespace {

/// An option of the table on the command line: its flag, its help (with what is chosen
/// when it is left automatic), its default (the member initializers), the library's
/// check of its value (a usage error naming the flag).
void add_table_option(CLI::App* cmd, const OptionSpec& spec, SimplifyOptions& options) {
  std::string help = spec.help;
  if (!spec.automatic_help.empty()) help += " (default: " + spec.automatic_help + ")";
  if (spec.key == "method") help = methods_help();
  const std::string group = option_group_title(spec.group);
  if (spec.type == OptionType::Flag) {
    // Flags that turn an option off when given (--no-screening); the help says what the
    // option does and that the flag turns it off.
    const bool value = !spec.flag_negates;
    cmd->add_flag_function(
           spec.flag,
           [&options, &spec, value](std::int64_t) { spec.set(options, OptionValue(value)); },
           spec.flag_negates ? help + " (on unless this flag is given)" : help)
        ->group(group);
    return;
  }
  auto set = [&options, &spec](const std::string& text) {
    try {
      spec.set(options, parse_option_value(spec, text, spec.flag));
    } catch (const ParameterError& e) {
      throw CLI::ValidationError(e.what());
    }
  };
  const std::optional<OptionValue> initial = spec.get(SimplifyOptions{});
  CLI::Option* option = spec.type == OptionType::RealList
                            ? cmd->add_option_function<std::vector<std::string>>(
                                     spec.flag,
                                     [set](const std::vector<std::string>& parts) {
                                       std::string joined;
                                       for (const std::string& p : parts)
                                         joined += (joined.empty() ? "" : ",") + p;
                                       set(joined);
                                     },
                                     help)
                                  ->delimiter(',')
                            : cmd->add_option_function<std::string>(spec.flag, set, help);
  option->default_str(initial ? option_value_text(initial) : "")->group(group);
  // The value's kind and range in --help: "INT in [1, 500] or auto".
  std::string kind = spec.type == OptionType::Integer    ? "INT"
                     : spec.type == OptionType::Real     ? "REAL"
                     : spec.type == OptionType::RealList ? "REAL,..."
                                                         : "TEXT";
  const std::string range = spec.range_text();  // "an integer in [1, 500]", "a positive integer"
  if (range.find(" in ") != std::string::npos)
    kind += range.substr(range.find(" in "));
  else if (range == "a positive integer")
    kind += " > 0";
  if (!spec.automatic_help.empty()) kind += " or auto";
  option->type_name(kind);
  if (spec.type == OptionType::Choice && spec.key != "method")
    option->check(CLI::IsMember(spec.choices));
}

}  // namespace

CLI::App* add_simplify_command(CLI::App& app, SimplifyArgs& args) {
  CLI::App* simp_cmd = app.add_subcommand(
      "simplify", "Simplify a mesh, preserving its Laplacian spectrum (default: the fast engine)");
  // --help lists the options in these groups, in this order; the simplification's own
  // options come from the library's table (options.h), in its order and groups.
  const std::string essentials = option_group_title(OptionGroup::Essentials), output = "Output",
                    evaluation = "Evaluation", input_repair = "Input repair";
  simp_cmd
      ->add_option("input", args.inputs,
                   "Input mesh (.obj .off .ply .stl); with --out any number of meshes, "
                   "directories, quoted glob patterns and @list files")
      ->required();
  auto* output_opt =
      simp_cmd->add_option("-o,--output", args.output, "Output mesh (.obj .off .ply)")
          ->group(essentials);
  auto* out_opt =
      simp_cmd
          ->add_option(
              "--out", args.out_dir,
              "Many meshes: write each into this directory (NAME.EXT, NAME.mtx, NAME.json) "
              "and a summary (summary.md, summary.json)")
          ->excludes(output_opt)
          ->group(essentials);
  simp_cmd
      ->add_option("--format", args.output_format,
                   "With --out: the meshes' format (default: the input's; .stl as .ply)")
      ->check(CLI::IsMember({"obj", "off", "ply"}))
      ->group(essentials);
  SimplifyOptions& options = args.job.simplify;
  for (const OptionSpec& spec : simplify_option_table()) {
    if (spec.group != OptionGroup::Essentials) continue;
    add_table_option(simp_cmd, spec, options);
  }
  simp_cmd->get_option("--target")->excludes(simp_cmd->get_option("--ratio"));
  simp_cmd
      ->add_option("--levels", args.levels,
                   "A hierarchy from one run: every level's vertex count (20000,5000,1000) or "
                   "fraction of the input (0.1,0.01); -o, --P and --P-step then hold {n}, "
                   "replaced by each level's count")
      ->delimiter(',')
      ->type_name("N,N,... or r,r,...")
      ->excludes(simp_cmd->get_option("--target"))
      ->excludes(simp_cmd->get_option("--ratio"))
      ->group(essentials);
  auto* keep_opt =
      simp_cmd
          ->add_option("--keep", args.keep,
                       "Vertices to keep (landmarks), never removed nor moved: a file of "
                       "0-based vertex indices of the input, one a line, '#' comments")
          ->check(CLI::ExistingFile)
          ->excludes(out_opt)
          ->group(essentials);

  simp_cmd->add_option("--P", args.P, "Write the projection P (Matrix Market .mtx)")
      ->default_str("")
      ->group(output);
  simp_cmd
      ->add_option("--P-step", args.P_step,
                   "With --levels: write each level's P from the level before (the input "
                   "for the first), with {n} in the name")
      ->default_str("")
      ->group(output);
  simp_cmd
      ->add_option("--prolongation", args.prolongation,
                   "With --levels: write each level's multigrid prolongation to the level "
                   "before (#before by #level: the barycentric coordinates of each vertex "
                   "before on the level's surface), with {n} in the name")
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
      ->add_option("--keep-out", args.keep_out,
                   "Write the output index of each --keep vertex, one a line, in their order")
      ->default_str("")
      ->needs(keep_opt)
      ->group(output);
  simp_cmd
      ->add_flag("--overwrite", args.overwrite,
                 "Allow an output to replace the input file (otherwise refused)")
      ->group(output);
  simp_cmd
      ->add_option("--attributes", args.attributes,
                   "Per-vertex attributes (PLY properties such as colours, OBJ vt and vn): "
                   "carry them to the output through P, or none")
      ->check(CLI::IsMember({"carry", "none"}))
      ->default_str("carry")
      ->group(output);
  simp_cmd->add_flag("-q,--quiet", args.quiet, "Print nothing but errors")->group(output);
  simp_cmd->add_flag("-v,--verbose", args.verbose, "Print per-level details")->group(output);

  simp_cmd
      ->add_option("--eval-k", args.job.eval_k, "Eigenvectors in the evaluation's functional map")
      ->check(integer_in(1, kMaxEvalK))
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

  for (const OptionSpec& spec : simplify_option_table())
    if (spec.group != OptionGroup::Essentials) add_table_option(simp_cmd, spec, options);
  return simp_cmd;
}

void write_outputs_atomic(const std::vector<FileContents>& files) {
  static std::mutex writing;
  std::lock_guard<std::mutex> lock(writing);
  TerminationDeferred deferred;  // Ctrl-C or kill now waits until the outputs are renamed
  write_files_atomic(files);
}

namespace {

/// `pattern` with every {n} replaced by `n`.
std::string level_file(std::string pattern, Index n) {
  const std::string count = std::to_string(n);
  for (size_t at = pattern.find("{n}"); at != std::string::npos; at = pattern.find("{n}", at))
    pattern.replace(at, 3, count), at += count.size();
  return pattern;
}

/// --levels into the job (counts or fractions) and the checks of the files it names.
void set_levels(SimplifyArgs& args) {
  if (args.levels.empty()) {
    if (!args.P_step.empty()) throw ParameterError("--P-step needs --levels");
    if (!args.prolongation.empty()) throw ParameterError("--prolongation needs --levels");
    return;
  }
  if (!args.out_dir.empty())
    throw ParameterError("--levels writes the hierarchy of one mesh: give -o OUT_{n}.EXT, not --out");
  SimplifyJobOptions& job = args.job;
  for (const std::string& text : args.levels) {
    const std::string value = text.substr(0, text.find_last_not_of(" \t") + 1);
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || errno != 0 || !(x > 0))
      throw ParameterError("--levels: '" + text + "' is not a vertex count or a fraction in (0, 1)");
    if (x < 1) {
      job.level_ratios.push_back(x);
    } else if (x == std::floor(x) && x < 2e9) {
      job.level_vertices.push_back(static_cast<Index>(x));
    } else {
      throw ParameterError("--levels: '" + text + "' is not a vertex count or a fraction in (0, 1)");
    }
  }
  if (!job.level_ratios.empty() && !job.level_vertices.empty())
    throw ParameterError("--levels: give vertex counts or fractions, not both");
  const std::pair<const char*, const std::string*> named[] = {
      {"-o", &args.output},
      {"--P", &args.P},
      {"--P-step", &args.P_step},
      {"--prolongation", &args.prolongation}};
  for (const auto& [option, path] : named)
    if (!path->empty() && path->find("{n}") == std::string::npos)
      throw ParameterError(std::string(option) + " " + *path +
                           ": with --levels the name needs {n} (the level's vertex count), "
                           "as in OUT_{n}.off");
}

/// `--keep FILE`: one vertex index a line, blank lines and '#' comments allowed;
/// ParameterError naming the file and the line for anything else.
std::vector<Index> read_keep_file(const std::string& path) {
  std::vector<Index> keep;
  for (const auto& [number, text] : list_file_lines(path, "the vertices to keep")) {
    Index v = -1;
    const char* end = text.data() + text.size();
    const auto [last, error] = std::from_chars(text.data(), end, v);
    if (error != std::errc() || last != end || v < 0)
      throw ParameterError("--keep " + path + ": line " + std::to_string(number) + ": '" + text +
                           "' is not a vertex index (an integer from 0)");
    keep.push_back(v);
  }
  return keep;
}

/// `--keep-out FILE`'s content: SimplifyResult::kept, one a line.
std::string kept_file_contents(const std::vector<Index>& kept) {
  std::string text;
  for (Index v : kept) text += std::to_string(v) + "\n";
  return text;
}

}  // namespace

int run_simplify(SimplifyArgs& args) {
  set_levels(args);
  if (!args.out_dir.empty()) return run_simplify_many(args);
  if (args.output.empty()) throw ParameterError("give -o OUT (one mesh) or --out DIR (many)");
  if (args.inputs.size() != 1)
    throw ParameterError("-o writes one mesh, but " + std::to_string(args.inputs.size()) +
                         " inputs were given; --out DIR simplifies many");
  args.input = args.inputs.front();
  const auto t0 = std::chrono::steady_clock::now();
  SimplifyJobOptions& job = args.job;
  SimplifyOptions& options = job.simplify;
  check_writable(args.output, {".obj", ".off", ".ply"}, "-o", "the output mesh");
  if (!args.P.empty()) check_writable(args.P, {".mtx"}, "--P", "the projection");
  if (!args.P_step.empty())
    check_writable(args.P_step, {".mtx"}, "--P-step", "the projection from the level before");
  if (!args.prolongation.empty())
    check_writable(args.prolongation, {".mtx"}, "--prolongation", "the prolongation");
  if (!args.report.empty()) check_writable(args.report, {".json"}, "--report", "the report");
  if (!args.report_html.empty())
    check_writable(args.report_html, {".html"}, "--report-html", "the HTML report");
  if (!args.keep_out.empty())
    check_writable(args.keep_out, {}, "--keep-out", "the kept vertices' indices");
  const std::pair<const char*, const std::string*> outputs_given[] = {
      {"-o", &args.output},
      {"--P", &args.P},
      {"--report", &args.report},
      {"--report-html", &args.report_html},
      {"--keep-out", &args.keep_out}};
  for (const auto& [option, path] : outputs_given)
    if (!path->empty()) check_not_input(args.input, *path, option, args.overwrite);
  if (!args.keep.empty()) options.keep = read_keep_file(args.keep);
  options.threads = specsimp::cli::capped_threads(options.threads, args.quiet);

  ProgressLine line(!args.quiet, t0);
  line.phase("reading and repairing " + printable(fs::path(args.input).filename().string()));
  const auto warn = [&](const std::string& w) { line.print(w); };
  MeshAttributes attributes;
  Mesh input = read_job_input(args.input, args, job, warn, attributes);
  job.evaluate = !args.no_eval;
  job.early_input_eigenpairs = !args.report_html.empty();
  job.phase = [&](const std::string& phase) {
    if (phase != "simplifying") line.phase(phase);
  };
  // One warning line suggests a faster setting when a run of the exact engine looks long.
  const bool exact = options.method == SimplifyMethod::Exact;
  bool warned_slow = false;
  options.progress = [&](const SimplifyProgress& p) {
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
  const SimplifyJobResult result =
      naming_file(args.input, [&] { return run_simplify_job(std::move(input), job, attributes); });
  const SimplifyResult& r = result.result;

  // Every output is made in memory first, then all are written together: all or none.
  line.phase("writing");
  std::vector<FileContents> outputs;
  std::vector<std::pair<std::string, std::string>> written;
  ReportContext context{args.input, args.output, 0.0, {}};
  if (result.levels.empty()) {
    outputs.push_back({args.output, mesh_file_contents(args.output, r.mesh, result.attributes)});
    written.push_back({args.output, "the mesh"});
    if (!args.P.empty()) {
      outputs.push_back({args.P, matrix_market_contents(args.P, r.P)});
      written.push_back({args.P, "the projection P"});
    }
  } else {  // a hierarchy: every level's files
    context.output = level_file(args.output, result.levels.back().target);
    for (size_t i = 0; i < result.levels.size(); ++i) {
      const HierarchyLevel& l = result.levels[i];
      const std::string mesh = level_file(args.output, l.target);
      outputs.push_back({mesh, mesh_file_contents(mesh, l.mesh, i < result.level_attributes.size()
                                                                    ? result.level_attributes[i]
                                                                    : MeshAttributes{})});
      context.level_outputs.push_back(mesh);
      if (!args.P.empty()) {
        const std::string P = level_file(args.P, l.target);
        outputs.push_back({P, matrix_market_contents(P, l.P)});
      }
      if (!args.P_step.empty()) {
        const std::string P = level_file(args.P_step, l.target);
        outputs.push_back({P, matrix_market_contents(P, l.P_step)});
      }
      if (!args.prolongation.empty()) {
        const std::string R = level_file(args.prolongation, l.target);
        const Mesh& before = i == 0 ? result.input : result.levels[i - 1].mesh;
        outputs.push_back({R, matrix_market_contents(R, prolongation(l.mesh, before))});
      }
    }
    for (const FileContents& f : outputs)
      check_not_input(args.input, f.path, "-o", args.overwrite);
    const auto levels = std::to_string(result.levels.size());
    written.push_back({args.output, "the " + levels + " levels"});
    if (!args.P.empty()) written.push_back({args.P, "their projections P"});
    if (!args.P_step.empty()) written.push_back({args.P_step, "the P from each level before"});
    if (!args.prolongation.empty())
      written.push_back({args.prolongation, "the prolongations to each level before"});
  }
  if (!args.keep_out.empty()) {
    outputs.push_back({args.keep_out, kept_file_contents(r.kept)});
    written.push_back({args.keep_out, "the kept vertices' indices"});
  }
  context.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double total = context.wall_seconds;

  if (!args.report.empty()) {
    const std::string report = simplify_report_json(result, job, context);
    outputs.push_back({args.report, report + "\n"});
    written.push_back({args.report, "the JSON report"});
  }
  if (!args.report_html.empty()) {
    line.phase("HTML report: eigenpairs and fields of both meshes (k " +
               std::to_string(job.eval_k) + ")");
    std::vector<HtmlOutput> shown;
    if (result.levels.empty()) shown.push_back({method_name(options.method), &r.mesh, &r.P});
    for (size_t i = 0; i < result.levels.size(); ++i)
      shown.push_back({"level " + std::to_string(i + 1) + ": " +
                           std::to_string(result.levels[i].target),
                       &result.levels[i].mesh, &result.levels[i].P});
    const std::string page = specsimp::cli::simplify_report_html(
        args.input, result.input, method_name(options.method), shown, job.eval_k, total,
        result.input_eigenpairs ? &*result.input_eigenpairs : nullptr);
    if (!page.empty()) {
      outputs.push_back({args.report_html, page});
      written.push_back({args.report_html, "the HTML report"});
    }
  }
  line.phase("writing");
  write_outputs_atomic(outputs);
  line.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!r.reached_target)
    std::fprintf(stderr, "specsimp: warning: %s\n", printable(r.message).c_str());
  if (!args.quiet) {
    std::printf(
        "%s: %d -> %d vertices in %.2f s wall (reading and repair %.2f s, simplify "
        "%.2f s, evaluation %.2f s, %ld eigensolves)\n",
        printable(context.output).c_str(), r.input_vertices, r.mesh.num_vertices(), wall,
        total - r.seconds_total - result.seconds_evaluation, r.seconds_total,
        result.seconds_evaluation, r.eigensolves);
    if (args.verbose)
      for (const LevelReport& l : r.levels)
        std::printf(
            "  level: %d partitions, %d batches, %d -> %d vertices, %ld eigensolves, %.2f s\n",
            l.partitions, l.batches, l.vertices_before, l.vertices_after, l.eigensolves, l.seconds);
    for (size_t i = 0; i + 1 < result.level_evaluations.size(); ++i) {
      const SpectralEvaluation& e = result.level_evaluations[i];
      std::printf("  level %zu, %s: %d vertices  ||C||_L %.6g  ||C||_D %.6g  eig. rel. err. 1-%d %.4g\n",
                  i + 1, printable(context.level_outputs[i]).c_str(),
                  result.levels[i].mesh.num_vertices(), e.CL, e.CD, e.compared,
                  e.eig_rel_err_all);
    }
    if (result.evaluation) {
      const SpectralEvaluation& e = *result.evaluation;
      std::printf(
          "||C||_L %.6g  ||C||_D %.6g  (k=%d)  L_evd(1-%d) %.6g  eig. rel. err. 1-%d %.4g  "
          "1-%d %.4g\n",
          e.CL, e.CD, e.k_used, e.k_levd_used, e.levd, e.k_levd_used, e.eig_rel_err_first,
          e.compared, e.eig_rel_err_all);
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
