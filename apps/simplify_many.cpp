// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify IN... --out DIR`: many meshes, each as `simplify` does one (its mesh,
// P and report written all or none), in parallel over the cores, one progress line, one
// summary; a mesh that fails is reported with its reason and never stops the others.
#include "commands.h"
#include "progress_line.h"
#include "validators.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/mesh.h>

#include <glob.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace specsimp::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kMeshExtensions = {".obj", ".off", ".ply", ".stl"};

/// Input files above this size are simplified one at a time with every thread; smaller
/// ones one per thread, several at once (a small mesh leaves most of a second thread idle).
constexpr std::uintmax_t kSmallMeshBytes = 4u << 20;

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower_extension(p.string());
  return std::find(kMeshExtensions.begin(), kMeshExtensions.end(), ext) != kMeshExtensions.end();
}

/// The mesh files an argument names: a directory's mesh files (sorted, not recursive), a
/// list file's lines (`@list.txt`: one path a line, relative to the list's directory; '#'
/// starts a comment), the files a quoted glob pattern matches, or the file itself.
void expand_input(const std::string& arg, std::vector<std::string>& out) {
  if (!arg.empty() && arg[0] == '@') {
    const fs::path list = arg.substr(1);
    for (const auto& [number, line] : list_file_lines(list.string(), "the list of meshes")) {
      const fs::path p = fs::path(line).is_absolute() ? fs::path(line) : list.parent_path() / line;
      out.push_back(p.lexically_normal().string());
    }
    return;
  }
  std::error_code ec;
  if (fs::is_directory(arg, ec)) {
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::directory_iterator(arg, ec))
      if (e.is_regular_file(ec) && is_mesh_file(e.path())) found.push_back(e.path().string());
    if (ec) throw InputError(printable(arg) + ": cannot list the directory: " + ec.message());
    if (found.empty()) throw InputError(printable(arg) + ": no .obj .off .ply or .stl file in it");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
    return;
  }
  if (!fs::exists(arg, ec) && arg.find_first_of("*?[") != std::string::npos) {
    glob_t g{};
    const int status = glob(arg.c_str(), 0, nullptr, &g);
    std::vector<std::string> found;
    if (status == 0)
      for (size_t i = 0; i < g.gl_pathc; ++i) found.push_back(g.gl_pathv[i]);
    globfree(&g);
    if (found.empty()) throw InputError(printable(arg) + ": no file matches the pattern");
    out.insert(out.end(), found.begin(), found.end());
    return;
  }
  out.push_back(arg);
}

/// One mesh of the dataset and what became of it.
struct Item {
  std::string input;              ///< as named
  std::string mesh, P, report;    ///< its outputs in DIR
  std::uintmax_t bytes = 0;       ///< the input's size (the schedule's estimate of its work)
  std::string status = "failed";  ///< "ok", "target not reached", "failed"
  std::string message;            ///< why it failed or missed the target
  std::vector<std::string> warnings;
  Index input_vertices = 0, output_vertices = 0;
  double seconds = 0;
  std::optional<SpectralEvaluation> evaluation;
};

/// Simplifies one mesh into its outputs, all or none; every error ends as the item's
/// message (a failing mesh never stops the others).
void run_item(Item& item, const SimplifyArgs& args, int threads, ProgressLine& line) {
  const auto t0 = Clock::now();
  try {
    if (!args.overwrite)
      for (const std::string* out : {&item.mesh, &item.P, &item.report})
        if (fs::exists(*out))
          throw InputError(printable(*out) + " exists (--overwrite replaces it)");
    SimplifyJobOptions job = args.job;
    job.simplify.threads = threads;
    job.evaluate = !args.no_eval;
    Mesh input = read_job_input(item.input, args, job, [&](const std::string& w) {
      item.warnings.push_back(w);
      line.print(w);
    });
    const SimplifyJobResult r =
        naming_file(item.input, [&] { return run_simplify_job(std::move(input), job); });
    item.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::vector<FileContents> outputs = {
        {item.mesh, mesh_file_contents(item.mesh, r.result.mesh)},
        {item.P, matrix_market_contents(item.P, r.result.P)},
        {item.report,
         simplify_report_json(r, job, ReportContext{item.input, item.mesh, item.seconds}) + "\n"}};
    write_outputs_atomic(outputs);
    item.input_vertices = r.result.input_vertices;
    item.output_vertices = r.result.mesh.num_vertices();
    item.evaluation = r.evaluation;
    item.status = r.result.reached_target ? "ok" : "target not reached";
    item.message = r.result.message;
  } catch (const std::bad_alloc&) {
    item.message = "out of memory";
  } catch (const std::exception& e) {
    item.message = e.what();
  }
  item.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

/// summary.md: one row a mesh, in the order given.
std::string summary_markdown(const std::vector<Item>& items, double wall) {
  std::string md = "# specsimp simplify: " + std::to_string(items.size()) + " meshes\n\n";
  md += "Wall time " + fmt(wall, "%.1f") +
        " s. Metrics on unit-area meshes with the tracked P (`eval` of each report).\n\n"
        "| input | vertices | output | seconds | ‖C‖_L | ‖C‖_D | L_evd | err first | err all "
        "| status |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Item& it : items) {
    md += "| " + markdown_text(it.input) + " | ";
    if (it.status == "failed") {
      md += "| | " + fmt(it.seconds, "%.2f") + " | | | | | | failed: " + markdown_text(it.message) +
            " |\n";
      continue;
    }
    md += std::to_string(it.input_vertices) + " | " + std::to_string(it.output_vertices) + " | " +
          fmt(it.seconds, "%.2f") + " | ";
    if (it.evaluation) {
      const SpectralEvaluation& e = *it.evaluation;
      md += fmt(e.CL) + " | " + fmt(e.CD) + " | " + fmt(e.levd) + " | " + fmt(e.eig_rel_err_first) +
            " | " + fmt(e.eig_rel_err_all) + " | ";
    } else {
      md += "| | | | | ";
    }
    md += it.status + (it.message.empty() ? "" : ": " + markdown_text(it.message)) + " |\n";
  }
  return md;
}

json summary_json(const std::vector<Item>& items, double wall) {
  json meshes = json::array();
  for (const Item& it : items) {
    json m = {{"input", it.input},
              {"status", it.status},
              {"message", it.message},
              {"seconds", it.seconds},
              {"warnings", it.warnings}};
    if (it.status != "failed") {
      m["mesh"] = it.mesh;
      m["P"] = it.P;
      m["report"] = it.report;
      m["input_vertices"] = it.input_vertices;
      m["output_vertices"] = it.output_vertices;
      if (it.evaluation) m["metrics"] = metrics_json(*it.evaluation);
    }
    meshes.push_back(m);
  }
  return {{"meshes", meshes}, {"wall_seconds", wall}};
}

}  // namespace

int run_simplify_many(SimplifyArgs& args) {
  const auto t0 = Clock::now();
  for (const auto& [given, option] : {std::pair{&args.P, "--P"},
                                      {&args.report, "--report"},
                                      {&args.report_html, "--report-html"}})
    if (!given->empty())
      throw ParameterError(std::string(option) +
                           " names one file; with --out every mesh gets DIR/NAME.mtx and "
                           "DIR/NAME.json, and DIR/summary.md sums them up");
  if (!args.output_format.empty() && args.output_format != "obj" && args.output_format != "off" &&
      args.output_format != "ply")
    throw ParameterError("--format: expected obj, off or ply, got '" + args.output_format + "'");
  std::vector<std::string> inputs;
  for (const std::string& arg : args.inputs) expand_input(arg, inputs);
  const fs::path dir = args.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(printable(dir.string()) + ": cannot create the output directory" +
                     (ec ? ": " + ec.message() : ""));

  std::vector<Item> items(inputs.size());
  std::map<std::string, std::string> taken;  // output stem -> the input that writes it
  for (size_t i = 0; i < inputs.size(); ++i) {
    Item& it = items[i];
    it.input = inputs[i];
    const fs::path in = inputs[i];
    // The input's format unless --format says (.stl, and no extension, as .ply).
    std::string ext =
        args.output_format.empty() ? lower_extension(inputs[i]) : "." + args.output_format;
    if (ext != ".obj" && ext != ".off" && ext != ".ply") ext = ".ply";
    const std::string stem = in.stem().string();
    if (auto [at, fresh] = taken.emplace(stem, it.input); !fresh)
      throw ParameterError("two inputs would write " + printable((dir / stem).string()) +
                           ".*: " + printable(at->second) + " and " + printable(it.input) +
                           " (rename one, or run them into two --out directories)");
    it.mesh = (dir / (stem + ext)).string();
    it.P = (dir / (stem + ".mtx")).string();
    it.report = (dir / (stem + ".json")).string();
    it.bytes = fs::file_size(in, ec);
    if (ec) it.bytes = 0;
  }
  for (const Item& it : items) check_not_input(it.input, it.mesh, "--out", args.overwrite);

  // Large inputs one at a time with every thread, then the small ones one per thread.
  const int threads = capped_threads(args.job.simplify.threads, args.quiet);
  const int cores =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<size_t> large, small;
  for (size_t i = 0; i < items.size(); ++i)
    (items[i].bytes > kSmallMeshBytes ? large : small).push_back(i);
  std::stable_sort(large.begin(), large.end(),
                   [&](size_t a, size_t b) { return items[a].bytes > items[b].bytes; });

  ProgressLine line(!args.quiet, t0);
  std::atomic<int> done{0};
  std::mutex print_mutex;
  auto finished = [&](const Item& it) {
    const int n = ++done;
    line.phase(std::to_string(n) + " of " + std::to_string(items.size()) + " meshes done");
    if (args.quiet && it.status != "failed") return;
    std::lock_guard<std::mutex> lock(print_mutex);
    std::string text;
    if (it.status == "failed") {
      text = "specsimp: error: " + printable(it.message);
      line.print(text);
      return;
    }
    text = printable(it.mesh) + ": " + std::to_string(it.input_vertices) + " -> " +
           std::to_string(it.output_vertices) + " vertices in " + fmt(it.seconds, "%.2f") + " s";
    if (it.evaluation)
      text += ", ||C||_L " + fmt(it.evaluation->CL) + ", err 1-" +
              std::to_string(it.evaluation->k_levd_used) + " " +
              fmt(it.evaluation->eig_rel_err_first);
    if (it.status != "ok") text += " (" + it.status + ": " + printable(it.message) + ")";
    if (line.enabled())
      line.print(text);  // above the progress line, on stderr
    else
      std::printf("%s\n", text.c_str());
  };
  line.phase("0 of " + std::to_string(items.size()) + " meshes done");
  for (size_t i : large) {
    run_item(items[i], args, cores, line);
    finished(items[i]);
  }
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t at; (at = next++) < small.size();) {
      run_item(items[small[at]], args, 1, line);
      finished(items[small[at]]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(cores, static_cast<int>(small.size())); ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string md = (dir / "summary.md").string(), js = (dir / "summary.json").string();
  write_outputs_atomic(
      {{md, summary_markdown(items, wall)}, {js, json_text(summary_json(items, wall), 2) + "\n"}});
  line.finish();
  int ok = 0, missed = 0, failed = 0;
  for (const Item& it : items) (it.status == "ok" ? ok : it.status == "failed" ? failed : missed)++;
  if (!args.quiet)
    std::printf("%zu meshes in %.1f s: %d ok, %d short of the target, %d failed; wrote %s\n",
                items.size(), wall, ok, missed, failed, printable(md).c_str());
  return failed > 0 ? 1 : missed > 0 ? 3 : 0;
}

}  // namespace specsimp::cli
