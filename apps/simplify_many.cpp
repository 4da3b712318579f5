// SPDX-License-Identifier: GPL-3.0-or-later
// `specsimp simplify IN... --out DIR`: the library's simplify_dataset() (dataset.h) with
// the CLI's reading (its repair flags and messages), its signal-safe writes, one progress
// line and a line a mesh.
#include "commands.h"
#include "progress_line.h"
#include "validators.h"

#include <specsimp/dataset.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace specsimp::cli {

int run_simplify_many(SimplifyArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [given, option] : {std::pair{&args.P, "--P"},
                                      {&args.report, "--report"},
                                      {&args.report_html, "--report-html"}})
    if (!given->empty())
      throw ParameterError(std::string(option) +
                           " names one file; with --out every mesh gets DIR/NAME.mtx and "
                           "DIR/NAME.json, and DIR/summary.md sums them up");
  DatasetOptions options;
  options.out_dir = args.out_dir;
  options.format = args.output_format;
  options.overwrite = args.overwrite;
  options.overwrite_name = "--overwrite";
  options.job = args.job;
  options.job.evaluate = !args.no_eval;
  options.job.simplify.threads = capped_threads(args.job.simplify.threads, args.quiet);
  // The CLI's reading: its repairs, and messages naming its flags.
  options.read = [&args](const std::string& path, SimplifyJobOptions& job,
                         MeshAttributes& attributes,
                         const std::function<void(const std::string&)>& warn) {
    return read_job_input(path, args, job, warn, attributes);
  };
  options.write = [](const std::vector<FileContents>& files) { write_outputs_atomic(files); };
  ProgressLine line(!args.quiet, t0);
  options.warn = [&line](const std::string& w) { line.print(w); };
  options.finished = [&](const DatasetMesh& m, size_t done, size_t total) {
    line.phase(std::to_string(done) + " of " + std::to_string(total) + " meshes done");
    if (m.status == "failed") {
      line.print("specsimp: error: " + printable(m.message));
      return;
    }
    if (args.quiet) return;
    std::string text = printable(m.mesh) + ": " + std::to_string(m.input_vertices) + " -> " +
                       std::to_string(m.output_vertices) + " vertices in " +
                       fmt(m.seconds, "%.2f") + " s";
    if (m.evaluation)
      text += ", ||C||_L " + fmt(m.evaluation->CL) + ", err 1-" +
              std::to_string(m.evaluation->k_levd_used) + " " +
              fmt(m.evaluation->eig_rel_err_first);
    if (m.status != "ok") text += " (" + m.status + ": " + printable(m.message) + ")";
    if (line.enabled())
      line.print(text);  // above the progress line, on stderr
    else
      std::printf("%s\n", text.c_str());
  };
  line.phase("reading the list of meshes");
  const DatasetResult r = simplify_dataset(args.inputs, options);
  line.finish();
  if (!args.quiet)
    std::printf("%zu meshes in %.1f s: %d ok, %d short of the target, %d failed; wrote %s\n",
                r.meshes.size(), r.wall_seconds, r.ok, r.missed, r.failed,
                printable(r.summary_md).c_str());
  return r.failed > 0 ? 1 : r.missed > 0 ? 3 : 0;
}

}  // namespace specsimp::cli
