// SPDX-License-Identifier: GPL-3.0-or-later
// simplify_dataset(): many meshes, each as run_simplify_job() simplifies one, its outputs
// all or none, large inputs one at a time with every thread and small ones one per
// thread, one summary; a mesh that fails never stops the others.
#include <specsimp/dataset.h>
#include <specsimp/errors.h>
#include <specsimp/options.h>

#include <glob.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <thread>

namespace specsimp {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const char* const kMeshExtensions[] = {".obj", ".off", ".ply", ".stl"};

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower_extension(p);
  return std::any_of(std::begin(kMeshExtensions), std::end(kMeshExtensions),
                     [&](const char* e) { return ext == e; });
}

std::string number(double v, const char* format = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// `message` prefixed with "<path>: " unless it already names the path.
std::string naming(const std::string& path, const std::string& message) {
  if (message.find(path) != std::string::npos) return message;
  return path + ": " + message;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Reads with messages naming the file's 0-based vertex indices (no front end's flags).
Mesh default_read(const std::string& path, SimplifyJobOptions& job, MeshAttributes& attributes,
                  const std::function<void(const std::string&)>& warn) {
  ReadInfo info;
  Mesh mesh = read_mesh_with_attributes(path, &attributes, &info);
  set_file_source(job.prepare, path, info);
  job.warn = [path, warn](const std::string& changes) {
    warn("specsimp: warning: " + printable(path) + ": " + printable(changes));
  };
  return mesh;
}

/// One mesh into its outputs, all or none; every error ends as its message.
void run_mesh(DatasetMesh& m, const DatasetOptions& options, int threads,
              const std::function<void(DatasetMesh&, const std::string&)>& warn) {
  const auto t0 = Clock::now();
  try {
    if (!options.overwrite)
      for (const std::string* out : {&m.mesh, &m.P, &m.report})
        if (fs::exists(*out))
          throw InputError(printable(*out) + " exists (" + options.overwrite_name +
                           " replaces it)");
    SimplifyJobOptions job = options.job;
    job.simplify.threads = threads;
    if (options.stop) {  // cancels the simplification and the evaluation alike
      const std::atomic<bool>* stop = options.stop;
      job.stop = stop;
      job.simplify.progress = [stop, given = job.simplify.progress](const SimplifyProgress& p) {
        return !stop->load() && (!given || given(p));
      };
    }
    const auto tell = [&](const std::string& line) { warn(m, line); };
    MeshAttributes attributes;
    SimplifyJobResult r;
    try {
      Mesh input = options.read ? options.read(m.input, job, attributes, tell)
                                : default_read(m.input, job, attributes, tell);
      r = run_simplify_job(std::move(input), job, attributes);
    } catch (const InputError& e) {
      throw InputError(naming(m.input, e.what()));
    } catch (const NumericalError& e) {
      throw NumericalError(naming(m.input, e.what()));
    }
    m.seconds = seconds_since(t0);
    const std::vector<FileContents> outputs = {
        {m.mesh, mesh_file_contents(m.mesh, r.result.mesh, r.attributes)},
        {m.P, matrix_market_contents(m.P, r.result.P)},
        {m.report,
         simplify_report_json(r, job, ReportContext{m.input, m.mesh, m.seconds, {}}) + "\n"}};
    if (options.write)
      options.write(outputs);
    else
      write_files_atomic(outputs);
    m.input_vertices = r.result.input_vertices;
    m.output_vertices = r.result.mesh.num_vertices();
    m.evaluation = r.evaluation;
    m.status = r.result.reached_target ? "ok" : "target not reached";
    m.message = r.result.message;
  } catch (const std::bad_alloc&) {
    m.message = "out of memory";
  } catch (const std::exception& e) {
    m.message = e.what();
  }
  m.seconds = seconds_since(t0);
}

/// summary.md: one row a mesh, in the order given.
std::string summary_markdown(const std::vector<DatasetMesh>& meshes, double wall) {
  std::string md = "# specsimp simplify: " + std::to_string(meshes.size()) + " meshes\n\n";
  md += "Wall time " + number(wall, "%.1f") +
        " s. Metrics on unit-area meshes with the tracked P (`eval` of each report).\n\n"
        "| input | vertices | output | seconds | ‖C‖_L | ‖C‖_D | L_evd | err first | err all "
        "| status |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const DatasetMesh& m : meshes) {
    md += "| " + markdown_cell(m.input) + " | ";
    if (m.status == "failed") {
      md += "| | " + number(m.seconds, "%.2f") + " | | | | | | failed: " + markdown_cell(m.message) +
            " |\n";
      continue;
    }
    md += std::to_string(m.input_vertices) + " | " + std::to_string(m.output_vertices) + " | " +
          number(m.seconds, "%.2f") + " | ";
    if (m.evaluation) {
      const SpectralEvaluation& e = *m.evaluation;
      md += number(e.CL) + " | " + number(e.CD) + " | " + number(e.levd) + " | " +
            number(e.eig_rel_err_first) + " | " + number(e.eig_rel_err_all) + " | ";
    } else {
      md += "| | | | | ";
    }
    md += m.status + (m.message.empty() ? "" : ": " + markdown_cell(m.message)) + " |\n";
  }
  return md;
}

std::string summary_json(const std::vector<DatasetMesh>& meshes, double wall) {
  json list = json::array();
  for (const DatasetMesh& m : meshes) {
    json j = {{"input", m.input},
              {"status", m.status},
              {"message", m.message},
              {"seconds", m.seconds},
              {"warnings", m.warnings}};
    if (m.status != "failed") {
      j["mesh"] = m.mesh;
      j["P"] = m.P;
      j["report"] = m.report;
      j["input_vertices"] = m.input_vertices;
      j["output_vertices"] = m.output_vertices;
      if (m.evaluation) j["metrics"] = json::parse(evaluation_metrics_json(*m.evaluation));
    }
    list.push_back(j);
  }
  return json({{"meshes", list}, {"wall_seconds", wall}})
             .dump(2, ' ', false, json::error_handler_t::replace) +
         "\n";
}

}  // namespace

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (const char c : printable(text)) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (std::strchr("\\`*_[]()#!|~", c))
      out += std::string("\\") + c;
    else
      out += c;
  }
  return out;
}

std::vector<std::pair<int, std::string>> list_file_lines(const std::string& path,
                                                         const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(printable(path) + ": cannot read " + what);
  std::vector<std::pair<int, std::string>> lines;
  int number = 0;
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  for (std::string line; std::getline(in, line);) {
    ++number;
    line = line.substr(0, line.find('#'));
    while (!line.empty() && space(line.back())) line.pop_back();
    while (!line.empty() && space(line.front())) line.erase(0, 1);
    if (!line.empty()) lines.emplace_back(number, std::move(line));
  }
  return lines;
}

std::vector<std::string> dataset_inputs(const std::vector<std::string>& arguments) {
  std::vector<std::string> out;
  for (const std::string& arg : arguments) {
    if (!arg.empty() && arg[0] == '@') {
      const fs::path list = arg.substr(1);  // its paths are relative to its directory
      for (const auto& [number, line] : list_file_lines(list.string(), "the list of meshes")) {
        const fs::path p = fs::path(line).is_absolute() ? fs::path(line) : list.parent_path() / line;
        out.push_back(p.lexically_normal().string());
      }
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& e : fs::directory_iterator(arg, ec))
        if (e.is_regular_file(ec) && is_mesh_file(e.path())) found.push_back(e.path().string());
      if (ec) throw InputError(printable(arg) + ": cannot list the directory: " + ec.message());
      if (found.empty())
        throw InputError(printable(arg) + ": no .obj .off .ply or .stl file in it");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
      continue;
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
      continue;
    }
    out.push_back(arg);
  }
  return out;
}

DatasetResult simplify_dataset(const std::vector<std::string>& arguments,
                               const DatasetOptions& options) {
  const auto t0 = Clock::now();
  if (!options.format.empty() && options.format != "obj" && options.format != "off" &&
      options.format != "ply")
    throw ParameterError("format: expected obj, off or ply, got '" + options.format + "'");
  check_simplify_options(options.job.simplify);
  const std::vector<std::string> inputs = dataset_inputs(arguments);
  const fs::path dir = options.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(printable(dir.string()) + ": cannot create the output directory" +
                     (ec ? ": " + ec.message() : ""));

  DatasetResult result;
  std::vector<DatasetMesh>& meshes = result.meshes;
  meshes.resize(inputs.size());
  std::vector<std::uintmax_t> bytes(inputs.size(), 0);
  std::map<std::string, std::string> taken;  // output stem -> the input that writes it
  for (size_t i = 0; i < inputs.size(); ++i) {
    DatasetMesh& m = meshes[i];
    m.input = inputs[i];
    const fs::path in = inputs[i];
    // The input's format unless `format` says (.stl, and no extension, as .ply).
    std::string ext = options.format.empty() ? lower_extension(in) : "." + options.format;
    if (ext != ".obj" && ext != ".off" && ext != ".ply") ext = ".ply";
    const std::string stem = in.stem().string();
    if (auto [at, fresh] = taken.emplace(stem, m.input); !fresh)
      throw ParameterError("two inputs would write " + printable((dir / stem).string()) +
                           ".*: " + printable(at->second) + " and " + printable(m.input) +
                           " (rename one, or run them into two output directories)");
    m.mesh = (dir / (stem + ext)).string();
    m.P = (dir / (stem + ".mtx")).string();
    m.report = (dir / (stem + ".json")).string();
    bytes[i] = fs::file_size(in, ec);
    if (ec) bytes[i] = 0;
    if (!options.overwrite && fs::equivalent(m.input, m.mesh, ec))
      throw ParameterError(printable(m.mesh) + " is the input file " + printable(m.input) +
                           "; give another output directory, or " + options.overwrite_name +
                           " to replace the input");
  }

  // Large inputs one at a time with every thread, then the small ones one per thread.
  const int threads = options.job.simplify.threads;
  const int cores =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<size_t> large, small;
  for (size_t i = 0; i < meshes.size(); ++i)
    (bytes[i] > kDatasetSmallMeshBytes ? large : small).push_back(i);
  std::stable_sort(large.begin(), large.end(),
                   [&](size_t a, size_t b) { return bytes[a] > bytes[b]; });
  std::mutex telling;  // the callbacks, one call at a time
  size_t done = 0;
  const auto warn = [&](DatasetMesh& m, const std::string& line) {
    const std::lock_guard<std::mutex> lock(telling);
    m.warnings.push_back(line);
    if (options.warn) options.warn(line);
  };
  const auto finish = [&](const DatasetMesh& m) {
    const std::lock_guard<std::mutex> lock(telling);
    ++done;
    if (options.finished) options.finished(m, done, meshes.size());
  };
  const auto stopped = [&] { return options.stop && options.stop->load(); };
  for (size_t i : large) {
    if (stopped()) break;
    run_mesh(meshes[i], options, cores, warn);
    if (!stopped()) finish(meshes[i]);
  }
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t at; !stopped() && (at = next++) < small.size();) {
      run_mesh(meshes[small[at]], options, 1, warn);
      if (!stopped()) finish(meshes[small[at]]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(cores, static_cast<int>(small.size())); ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (stopped()) throw Cancelled("the dataset run was cancelled");

  result.wall_seconds = seconds_since(t0);
  result.summary_md = (dir / "summary.md").string();
  result.summary_json = (dir / "summary.json").string();
  const std::vector<FileContents> summary = {
      {result.summary_md, summary_markdown(meshes, result.wall_seconds)},
      {result.summary_json, summary_json(meshes, result.wall_seconds)}};
  if (options.write)
    options.write(summary);
  else
    write_files_atomic(summary);
  for (const DatasetMesh& m : meshes)
    (m.status == "ok" ? result.ok : m.status == "failed" ? result.failed : result.missed)++;
  return result;
}

}  // namespace specsimp
