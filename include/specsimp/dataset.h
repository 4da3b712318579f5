// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file dataset.h
/// Many meshes at once, as `specsimp simplify IN... --out DIR` and Python's
/// specsimp.simplify_dataset() run them: every mesh of a list of files, directories,
/// glob patterns and list files simplified as run_simplify_job() simplifies one, its
/// mesh, P and report written into one directory all or none, in parallel over the
/// cores, and one summary; a mesh that fails never stops the others.

#include <specsimp/attributes.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace specsimp {

/// The lines of a list file (dataset_inputs()'s `@list.txt`, the CLI's `--keep FILE`)
/// with '#' comments and the white space around them removed, blank ones left out, each
/// with its 1-based line number. Throws InputError "PATH: cannot read `what`" when the
/// file cannot be read.
std::vector<std::pair<int, std::string>> list_file_lines(const std::string& path,
                                                         const std::string& what);

/// The mesh files that `arguments` name, in order: a directory's .obj .off .ply .stl
/// files (sorted, not recursive), a list file's lines (`@list.txt`: one path a line,
/// relative to the list's directory; `#` starts a comment), the files a glob pattern
/// matches (`scans/*.ply`, sorted), or the file itself. Throws InputError for a list
/// that cannot be read, a directory without mesh files, a pattern that matches nothing.
std::vector<std::string> dataset_inputs(const std::vector<std::string>& arguments);

/// One mesh of a dataset and what became of it.
struct DatasetMesh {
  std::string input;                ///< as named
  std::string mesh, P, report;      ///< its outputs (DIR/NAME.EXT, DIR/NAME.mtx, DIR/NAME.json)
  std::string status = "failed";    ///< "ok", "target not reached" or "failed"
  std::string message;              ///< why it failed or missed the target
  std::vector<std::string> warnings;  ///< its warning lines (repairs, attributes not carried)
  Index input_vertices = 0, output_vertices = 0;
  double seconds = 0;               ///< reading, simplifying, evaluating and writing it
  std::optional<SpectralEvaluation> evaluation;
};

struct DatasetOptions {
  std::string out_dir;  ///< created if missing
  /// The meshes' format: "obj", "off", "ply", or "" for each input's own (.stl as .ply).
  std::string format;
  /// Each mesh's job (its simplify options, evaluation, repairs). simplify.threads: the
  /// threads of the whole run (0: all cores); inputs above kDatasetSmallMeshBytes run
  /// one at a time with all of them, the smaller ones one per thread.
  SimplifyJobOptions job;
  /// Reads one input for its job: the mesh, its attributes (left empty to drop them),
  /// and the job's prepare options and warn (how messages name the file). Its exceptions
  /// fail that mesh alone. Empty: read_mesh_with_attributes() with messages naming the
  /// file's 0-based vertex indices.
  std::function<Mesh(const std::string& path, SimplifyJobOptions& job, MeshAttributes& attributes,
                     const std::function<void(const std::string&)>& warn)>
      read;
  /// Writes one mesh's outputs, all or none (empty: write_files_atomic()).
  std::function<void(const std::vector<FileContents>&)> write;
  /// Told each warning line as it comes (from any thread, one call at a time).
  std::function<void(const std::string&)> warn;
  /// Told each mesh once it is done, with the count done so far (one call at a time).
  std::function<void(const DatasetMesh&, size_t done, size_t total)> finished;
  /// Replace existing outputs (otherwise that mesh fails: its outputs exist).
  bool overwrite = false;
  /// How the messages name `overwrite` ("--overwrite" in the CLI).
  std::string overwrite_name = "overwrite";
  /// Set to true to stop: no mesh starts after it, the running ones are cancelled
  /// (nothing of theirs is written) and simplify_dataset() throws Cancelled without a
  /// summary. The meshes done before stay written.
  const std::atomic<bool>* stop = nullptr;
};

/// Inputs above this many bytes run one at a time with every thread.
inline constexpr std::uintmax_t kDatasetSmallMeshBytes = 4u << 20;

struct DatasetResult {
  std::vector<DatasetMesh> meshes;  ///< in the order of dataset_inputs()
  std::string summary_md, summary_json;  ///< the summary's files in out_dir
  double wall_seconds = 0;
  int ok = 0, missed = 0, failed = 0;  ///< meshes by status
};

/// Simplifies every mesh `arguments` name (dataset_inputs()) into options.out_dir: each
/// mesh NAME into NAME.EXT, NAME.mtx (P) and NAME.json (simplify_report_json()), written
/// together or not at all, then summary.md and summary.json (every mesh with its
/// vertices, time and metrics, or the reason it failed). Throws ParameterError or
/// InputError before anything runs for an unknown format, two inputs of one name, an
/// input that is one of its outputs, a directory that cannot be made; after that, a
/// failing mesh is a DatasetMesh with status "failed". Cancelled when options.stop is
/// set.
DatasetResult simplify_dataset(const std::vector<std::string>& arguments,
                               const DatasetOptions& options);

/// `text` shown as itself in Markdown and in the HTML a Markdown renderer makes of it (the
/// summaries' cells): control bytes as printable() (errors.h) has them, `< > &` as
/// entities and the characters of Markdown's markup (`| * _ [ ] ...`) escaped.
std::string markdown_cell(const std::string& text);

}  // namespace specsimp
