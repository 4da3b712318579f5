// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The specsimp subcommands, one file each (info.cpp, eval.cpp, simplify_command.cpp,
// compare.cpp; main() in specsimp.cpp), and the helpers they share.
#include "report_json.h"

#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/metrics.h>
#include <specsimp/repair.h>
#include <specsimp/simplify.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace specsimp::cli {

/// The repairs of the command line: the default ones (repair_mesh's, non-manifold vertices
/// split); `repair` (--repair) also splits non-manifold edges and cuts non-orientable
/// components open; `drop_nonorientable` (--drop-nonorientable) removes those instead.
RepairOptions repair_options(bool repair, bool drop_nonorientable);

/// prepare_mesh()'s options for the mesh read from `path`: messages start with `name`
/// and name vertices and faces by their index in the file, the hints by CLI flags; the
/// reader's changes (triangulation, unreferenced vertices) begin the warning line.
PrepareOptions file_prepare_options(const std::string& name, const ReadInfo& read_info,
                                    const RepairOptions& repair);

/// Reads a mesh for simplification and prepares it (prepare_mesh(): the repairs, then
/// the refusal of what simplify cannot take, naming elements by their index in the file),
/// with one warning line saying what changed (given to `warn`; without it, printed on
/// stderr). Throws InputError naming the file.
Mesh prepare_input(const std::string& path, const RepairOptions& repair,
                   const std::function<void(const std::string&)>& warn = {});

/// The warning line of the repairs made to the mesh read from `path`:
/// "specsimp: warning: PATH: CHANGES" (both printable()).
std::string repair_warning(const std::string& path, const std::string& changes);

struct SimplifyArgs;
/// Reads `path` as run_simplify_job()'s input (naming the file in its errors) and sets
/// job.prepare (file_prepare_options() with the repairs of args.repair and
/// args.drop_nonorientable) and job.warn (the repairs' warning line, given to `warn`).
/// With `--attributes carry` (the default) its per-vertex attributes are read into
/// `attributes`, a warning line given to `warn` for each one the file has but that is
/// not carried (MeshAttributes::dropped); with `none`, `attributes` is left empty.
Mesh read_job_input(const std::string& path, const SimplifyArgs& args, SimplifyJobOptions& job,
                    const std::function<void(const std::string&)>& warn,
                    MeshAttributes& attributes);

/// Path of the running specsimp executable (/proc/self/exe); throws Error if unknown.
std::string self_executable();

/// A file the CLI ships: $env_var if set; else, for the executable in its build
/// directory, `in_build`; else (installed) `installed`, a path relative to the
/// executable's directory (<bindir>/../share/specsimp/...).
std::string data_file(const char* env_var, const std::string& in_build,
                      const std::string& installed);

/// The values of `--method`: the names of simplify_methods(), the default first.
std::vector<std::string> method_names();
/// `--method`'s help: every method's name and summary (simplify_methods()).
std::string methods_help();

// ---- info ---------------------------------------------------------------------------
struct InfoArgs {
  std::string input;
  int k = 10;
  bool json = false;
};

/// Registers `info` on the app.
CLI::App* add_info_command(CLI::App& app, InfoArgs& args);
/// Prints the mesh's topology, area, first eigenvalues (unit area) and simplify's verdict
/// (text or --json). Returns 0.
int run_info(const InfoArgs& args);

// ---- eval ---------------------------------------------------------------------------
struct EvalArgs {
  std::string fine, coarse, P;
  int k = 100;
  int k_levd = 15;
  bool json = false;
  bool repair = false;              ///< --repair, as given to simplify
  bool drop_nonorientable = false;  ///< --drop-nonorientable, as given to simplify
};

/// Registers `eval` on the app.
CLI::App* add_eval_command(CLI::App& app, EvalArgs& args);
/// Prints ||C||_L, ||C||_D, L_evd and the eigenvalue errors of COARSE against FINE, with
/// --P or the closest-point projection. FINE is prepared as simplify prepares its input
/// (prepare_input(): the same repairs, so the columns of simplify's P are its vertices);
/// a --P of other meshes is refused (shape, rows, and check_projection_fits()). Returns 0.
int run_eval(const EvalArgs& args);
/// After the metrics of `eval` and `simplify`: a note line when the functional map's cut
/// splits a near-repeated pair of the input's eigenvalues (narrow_cut()).
void print_cut_note(const SpectralEvaluation& e);

// ---- simplify -----------------------------------------------------------------------
struct SimplifyArgs {
  /// The inputs as given: one mesh with -o; with --out (many meshes) files,
  /// directories, quoted glob patterns and @list files.
  std::vector<std::string> inputs;
  std::string input;  ///< inputs[0] (one mesh)
  std::string output, P, report;
  std::string out_dir;        ///< --out DIR: many meshes, each into DIR
  std::string output_format;  ///< --format obj|off|ply with --out ("": the input's)
  std::string report_html;    ///< --report-html FILE (report_html.h)
  /// --levels N,N,... (vertex counts) or r,r,... (fractions): a hierarchy; -o, --P and
  /// --P-step then name one file per level with {n} (the level's count).
  std::vector<std::string> levels;
  std::string P_step;  ///< --P-step: each level's P from the level before
  std::string prolongation;  ///< --prolongation: each level's prolongation to the level before
  std::string keep;           ///< --keep FILE: vertices of the input to keep (one mesh)
  std::string keep_out;       ///< --keep-out FILE: their output indices
  /// The job: the simplification's options (set from the library's option table), the
  /// evaluation's k; the rest is set by run_simplify().
  SimplifyJobOptions job;
  bool no_eval = false;
  bool quiet = false;
  bool verbose = false;
  bool repair = false;
  bool drop_nonorientable = false;  ///< --drop-nonorientable
  bool overwrite = false;           ///< --overwrite: an output may replace the input
  std::string attributes = "carry";  ///< --attributes carry|none: per-vertex attributes
};

/// Registers `simplify` on the app (the check that --target or --ratio is given is
/// main()'s, after parsing).
CLI::App* add_simplify_command(CLI::App& app, SimplifyArgs& args);
/// Simplifies, evaluates and writes the mesh, --P, --report, --report-html and
/// --keep-out, all or none. Returns 0, or 3 when the target was not reached. With --out:
/// run_simplify_many().
int run_simplify(SimplifyArgs& args);
/// `simplify IN... --out DIR`: every mesh (directories, globs and @list files expanded)
/// into DIR/NAME.EXT with DIR/NAME.mtx and DIR/NAME.json, each all or none, large inputs
/// one at a time with every thread and small ones one per thread; DIR/summary.md and
/// summary.json list every mesh with its metrics or its failure. A failing mesh never
/// stops the others. Returns 0, 3 when a mesh missed its target, 1 when one failed.
int run_simplify_many(SimplifyArgs& args);
/// Writes files all or none (write_files_atomic()) with termination signals held until
/// they are renamed into place; one writer at a time (thread-safe).
void write_outputs_atomic(const std::vector<FileContents>& files);
/// Termination signals (Ctrl-C, kill, hang-up, quit) end the process, except while
/// run_simplify renames its outputs into place: then they wait until it is done. SIGXFSZ
/// is ignored: a write past `ulimit -f` fails with an error message instead.
void install_termination_handlers();

// ---- compare ------------------------------------------------------------------------
struct CompareArgs {
  std::string input;
  std::string out_dir;
  int target = 0;
  std::vector<std::string> methods = {"fast", "exact", "qem", "lowpass", "uniform"};
  bool methods_given = false;  ///< --methods was on the command line
  int k_eval = 100;
  int threads = 0;
  double hks_t = 0.01;
  int hks_vertex = -1;  ///< -1: the vertex farthest from the area centroid
  int key_seed = 0;     ///< --key-seed, for the fast method's run (FastOptions::key_seed)
  bool no_plots = false;
  bool quiet = false;
  bool repair = false;
  bool drop_nonorientable = false;  ///< --drop-nonorientable
  bool overwrite = false;           ///< --overwrite: write into a directory that is not compare's
};

/// Inputs above this size leave the thesis engine (`exact`, one eigensolve per trial
/// collapse) out of compare's default methods: it takes minutes on a few thousand
/// vertices and grows with the size; --methods can still ask for it.
inline constexpr Index kExactDefaultMaxVertices = 5000;

/// Registers `compare` on the app.
CLI::App* add_compare_command(CLI::App& app, CompareArgs& args);

/// Runs every method (each in a child `specsimp simplify` process, for its own wall
/// time and peak memory), evaluates each output with its own P and the closest-point P,
/// and writes DIR/report.md, DIR/report.json, DIR/compare.json (the plots' input), the
/// meshes, P matrices, functional maps, heat kernel signatures and the pictures.
/// Returns 0, or 3 when a method failed or missed the target (the report says which).
int run_compare(const CompareArgs& args);

}  // namespace specsimp::cli
