// SPDX-License-Identifier: GPL-3.0-or-later
// specsimp._specsimp: the compiled part of the Python module. The functions here take
// arrays already checked by specsimp/_arrays.py and options already checked by
// specsimp/__init__.py; the long ones release the GIL. Library exceptions become the
// classes of specsimp/_errors.py with the library's message.
#include "convert.h"

#include <specsimp/dataset.h>
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/options.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>
#include <specsimp/version.h>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <variant>

namespace specsimp::python {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// (V, F), or with `attributes` (V, F, attributes_list(), the dropped notes).
py::tuple read_mesh_py(const std::string& path, bool attributes) {
  Mesh mesh;
  MeshAttributes read;
  {
    py::gil_scoped_release release;
    mesh = attributes ? read_mesh_with_attributes(path, &read) : read_mesh(path);
  }
  if (!attributes) return py::make_tuple(vertices_array(mesh.V), faces_array(mesh.F));
  return py::make_tuple(vertices_array(mesh.V), faces_array(mesh.F), attributes_list(read),
                        read.dropped);
}

void write_mesh_py(const std::string& path, const py::array& V, const py::array& F,
                   const py::list& attributes) {
  const Mesh mesh = to_mesh(V, F);
  const MeshAttributes a = to_attributes(attributes);
  py::gil_scoped_release release;
  write_mesh(path, mesh, a);
}

/// The hints of prepare_mesh()'s refusals, naming Python's keywords.
void set_python_hints(PrepareOptions& prepare) {
  prepare.split_hint = "split_nonmanifold=True splits it into a manifold mesh";
  prepare.non_orientable_hint =
      "nonorientable='cut' cuts it open along a seam, nonorientable='drop' removes it";
  prepare.all_dropped_hint = "nonorientable='cut' cuts them open instead";
}

/// RepairOptions of the keywords split_nonmanifold and nonorientable ("refuse", "cut",
/// "drop"; checked by specsimp/__init__.py).
RepairOptions repair_options(bool split_non_manifold, const std::string& nonorientable) {
  RepairOptions options;
  options.split_non_manifold = split_non_manifold;
  options.non_orientable = non_orientable_from_name(nonorientable);
  return options;
}

py::tuple repair_py(const py::array& V, const py::array& F, bool split_non_manifold,
                    const std::string& nonorientable) {
  Mesh mesh = to_mesh(V, F);
  const RepairOptions options = repair_options(split_non_manifold, nonorientable);
  RepairReport r;
  {
    py::gil_scoped_release release;
    r = repair_mesh(mesh, options);
  }
  py::dict info;
  info["degenerate_faces"] = r.degenerate_faces;
  info["merged_vertices"] = r.merged_vertices;
  info["unmerged_coincident"] = r.unmerged_coincident;
  info["duplicate_faces"] = r.duplicate_faces;
  info["split_fan_vertices"] = r.split_fan_vertices;
  info["detached_faces"] = r.detached_faces;
  info["split_vertices"] = r.split_vertices;
  info["non_orientable_components"] = r.non_orientable_components;
  info["first_non_orientable_component"] = r.first_non_orientable_component;
  info["first_non_orientable_faces"] = r.first_non_orientable_faces;
  info["first_non_orientable_face"] = r.first_non_orientable_face;
  info["cut_edges"] = r.cut_edges;
  info["cut_vertices"] = r.cut_vertices;
  info["dropped_components"] = r.dropped_components;
  info["dropped_faces"] = r.dropped_faces;
  info["flipped_faces"] = r.flipped_faces;
  info["unreferenced_vertices"] = r.unreferenced_vertices;
  info["orientable"] = r.orientable;
  info["zero_area_faces"] = r.zero_area_faces;
  info["first_zero_area_face"] = r.first_zero_area_face;
  info["changed"] = r.changed();
  info["summary"] = r.summary();
  info["old_to_new"] = index_array(r.old_to_new);
  info["new_to_old"] = index_array(r.new_to_old);
  info["face_origin"] = index_array(r.face_origin);
  return py::make_tuple(vertices_array(mesh.V), faces_array(mesh.F), info);
}

/// The table of methods (simplify_methods()): name, summary, default_k,
/// vertices_per_partition per method, the default first.
py::list methods_py() {
  py::list out;
  for (const MethodInfo& m : simplify_methods()) {
    py::dict d;
    d["name"] = m.name;
    d["summary"] = m.summary;
    d["default_k"] = m.default_k;
    d["vertices_per_partition"] = m.vertices_per_partition;
    out.append(d);
  }
  return out;
}

/// An OptionValue as a Python object (None: automatic).
py::object to_python(const std::optional<OptionValue>& value) {
  if (!value) return py::none();
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, *value);
}

/// The option table (options.h) for specsimp/__init__.py, which builds simplify()'s
/// keywords, their checks of type and their documentation from it: one dict per row
/// (key, flag, type, default, automatic, range, choices, help, methods).
py::list option_table_py() {
  const SimplifyOptions defaults;
  py::list out;
  for (const OptionSpec& s : simplify_option_table()) {
    py::dict d;
    d["key"] = s.key;
    d["flag"] = s.flag;
    d["type"] = option_type_name(s.type);
    d["default"] = to_python(s.get(defaults));
    d["automatic"] = !s.automatic_help.empty();
    d["optional"] = s.automatic;
    d["range"] = s.type == OptionType::Integer || s.type == OptionType::Real ||
                         s.type == OptionType::RealList
                     ? py::object(py::str(s.range_text()))
                     : py::object(py::none());
    d["choices"] = s.choices;
    d["help"] = s.help;
    d["automatic_help"] = s.automatic_help;
    py::list methods;
    for (SimplifyMethod m : s.methods) methods.append(method_name(m));
    d["methods"] = methods;
    out.append(d);
  }
  return out;
}

/// SimplifyOptions from the keywords (key -> value; absent or None: the default or
/// automatic), each checked by the library (check_option(): ParameterError naming the
/// keyword). Python has converted the values to bool, int, float, list of float or str.
SimplifyOptions options_from(const py::dict& given) {
  SimplifyOptions o;
  for (const OptionSpec& s : simplify_option_table()) {
    if (!given.contains(s.key)) continue;
    const py::object v = given[py::str(s.key)];
    std::optional<OptionValue> value;
    if (!v.is_none()) switch (s.type) {
        case OptionType::Flag:
          value = v.cast<bool>();
          break;
        case OptionType::Integer:
          value = v.cast<long long>();
          break;
        case OptionType::Real:
          value = v.cast<double>();
          break;
        case OptionType::RealList:
          value = v.cast<std::vector<double>>();
          break;
        case OptionType::Choice:
          value = v.cast<std::string>();
          break;
      }
    else if (!s.automatic)
      continue;  // None for an option without an automatic value: its default
    check_option(s, value, s.key);
    s.set(o, value);
  }
  return o;
}

/// Seconds between progress calls while the engines collapse: often enough that Ctrl-C
/// stops a run within a second.
constexpr double kProgressSeconds = 0.2;

/// Sets options.progress: with the GIL, Python's pending signals are handled (a Ctrl-C
/// raises KeyboardInterrupt, which cancels the run and is rethrown by simplify()), then
/// `callable` (None: none) receives (phase, fraction); returning False cancels.
/// `callable` must outlive the run.
void set_progress(SimplifyOptions& options, const py::object& callable) {
  options.progress_seconds = kProgressSeconds;
  options.progress = [&callable](const SimplifyProgress& p) -> bool {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callable.is_none()) return true;
    const py::object r = callable(phase_name(p.phase), p.fraction);
    return r.ptr() != Py_False;
  };
}

/// run_simplify_job() as `specsimp simplify` runs it (the input prepared with the
/// automatic repairs and refusals, the evaluation unless `evaluate` is false, the report),
/// keeping the vertices `keep` of V. Returns (V, F, P parts, report JSON text, warning
/// text, old_to_new, input V, input F, the output's attributes_list(), kept, a
/// hierarchy's levels).
py::tuple simplify_py(const py::array& V, const py::array& F, const py::dict& opts,
                      const std::vector<Index>& keep, const py::object& progress,
                      bool split_non_manifold, const std::string& nonorientable, bool evaluate,
                      int eval_k, const py::list& attributes,
                      const std::vector<Index>& level_vertices,
                      const std::vector<double>& level_ratios) {
  const auto t0 = Clock::now();
  Mesh input = to_mesh(V, F);
  const MeshAttributes given = to_attributes(attributes);
  SimplifyJobOptions job;
  job.simplify = options_from(opts);
  job.simplify.keep = keep;
  set_progress(job.simplify, progress);
  job.evaluate = evaluate;
  job.eval_k = eval_k;
  job.level_vertices = level_vertices;
  job.level_ratios = level_ratios;
  PrepareOptions& prepare = job.prepare;
  prepare.repair = repair_options(split_non_manifold, nonorientable);
  prepare.index_note = "0-based vertex indices of V";
  prepare.face_source = "F";
  set_python_hints(prepare);
  SimplifyJobResult r;
  std::string report;
  {
    py::gil_scoped_release release;
    r = run_simplify_job(std::move(input), job, given);
    report = simplify_report_json(r, job, ReportContext{"", "", seconds_since(t0), {}});
  }
  // A hierarchy's levels: (V, F, P, P_step, target, reached_target, attributes, kept).
  py::list levels;
  for (size_t i = 0; i < r.levels.size(); ++i) {
    const HierarchyLevel& l = r.levels[i];
    levels.append(py::make_tuple(
        vertices_array(l.mesh.V), faces_array(l.mesh.F), csr_parts(l.P), csr_parts(l.P_step),
        l.target, l.reached_target,
        attributes_list(i < r.level_attributes.size() ? r.level_attributes[i] : MeshAttributes{}),
        index_array(l.kept)));
  }
  return py::make_tuple(vertices_array(r.result.mesh.V), faces_array(r.result.mesh.F),
                        csr_parts(r.result.P), report, r.preparation.changes,
                        index_array(r.preparation.repair.old_to_new), vertices_array(r.input.V),
                        faces_array(r.input.F), attributes_list(r.attributes),
                        index_array(r.result.kept), levels);
}

py::tuple laplacian_py(const py::array& V, const py::array& F, bool unit_area) {
  Mesh mesh = to_mesh(V, F);
  Eigen::SparseMatrix<double> L;
  Eigen::VectorXd mass;
  {
    py::gil_scoped_release release;
    if (unit_area) mesh = unit_area_copy(mesh);  // as eigs_py, so that both agree
    L = cotan_laplacian(mesh);
    mass = barycentric_mass(mesh);
  }
  return py::make_tuple(csr_parts(L), vector_array(mass));
}

py::tuple eigs_py(const py::array& V, const py::array& F, int k, bool unit_area) {
  Mesh mesh = to_mesh(V, F);
  EigenPairs pairs;
  {
    py::gil_scoped_release release;
    if (unit_area) mesh = unit_area_copy(mesh);
    pairs = generalized_eigs(cotan_laplacian(mesh), barycentric_mass(mesh), k);
  }
  return py::make_tuple(vector_array(pairs.values), dense_array(pairs.vectors));
}

/// Runs `work` on a worker thread while this thread, the GIL released between looks,
/// handles Python's pending signals every 0.1 s. A Ctrl-C sets `stop`, which the work's
/// eigensolves look at every step (they end with Cancelled); once the worker has ended,
/// the KeyboardInterrupt is raised. Otherwise returns as `work` does or rethrows its error.
template <class F>
void interruptible(F&& work, std::atomic<bool>& stop) {
  std::future<void> done = std::async(std::launch::async, std::forward<F>(work));
  constexpr auto kLook = std::chrono::milliseconds(100);
  for (;;) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = done.wait_for(kLook);
    }
    if (status == std::future_status::ready) break;
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      {
        py::gil_scoped_release release;
        done.wait();
      }
      try {
        done.get();
      } catch (const Cancelled&) {
      } catch (...) {  // the Python error (KeyboardInterrupt) is the one reported
      }
      throw py::error_already_set();
    }
  }
  done.get();
}

/// specsimp.simplify_dataset(): simplify_dataset() with Python's reading (the hints name
/// its keywords) and Ctrl-C. Returns (summary.md, summary.json, ok, missed, failed).
py::tuple simplify_dataset_py(const std::vector<std::string>& inputs, const std::string& out_dir,
                              const py::dict& opts, bool split_non_manifold,
                              const std::string& nonorientable, bool evaluate, int eval_k,
                              const std::string& format, bool overwrite, bool attributes) {
  DatasetOptions o;
  o.out_dir = out_dir;
  o.format = format;
  o.overwrite = overwrite;
  o.overwrite_name = "overwrite=True";
  o.job.simplify = options_from(opts);
  o.job.evaluate = evaluate;
  o.job.eval_k = eval_k;
  const RepairOptions repair = repair_options(split_non_manifold, nonorientable);
  o.read = [repair, attributes](const std::string& path, SimplifyJobOptions& job,
                                MeshAttributes& carried,
                                const std::function<void(const std::string&)>& warn) {
    ReadInfo info;
    Mesh mesh = attributes ? read_mesh_with_attributes(path, &carried, &info)
                           : read_mesh(path, &info);
    const std::string name = "specsimp: warning: " + printable(path) + ": ";
    for (const std::string& note : carried.dropped) warn(name + printable(note));
    job.prepare.repair = repair;
    set_file_source(job.prepare, path, info);
    set_python_hints(job.prepare);
    job.warn = [name, warn](const std::string& changes) { warn(name + printable(changes)); };
    return mesh;
  };
  std::atomic<bool> stop{false};
  o.stop = &stop;
  DatasetResult r;
  interruptible([&] { r = simplify_dataset(inputs, o); }, stop);
  return py::make_tuple(r.summary_md, r.summary_json, r.ok, r.missed, r.failed);
}

/// `specsimp eval --json` of two meshes (P: CSR parts, or None for the closest-point
/// projection). Returns (JSON text, C).
py::tuple evaluate_py(const py::array& V, const py::array& F, const py::array& Vc,
                      const py::array& Fc, const py::object& P_parts, int k, int k_levd) {
  const auto t0 = Clock::now();
  const Mesh fine = to_mesh(V, F);
  const Mesh coarse = to_mesh(Vc, Fc);
  Eigen::SparseMatrix<double> P;
  const bool given = !P_parts.is_none();
  if (given) {
    const py::tuple t = P_parts.cast<py::tuple>();
    P = from_csr_parts(t[0].cast<py::array>(), t[1].cast<py::array>(), t[2].cast<py::array>(),
                       coarse.num_vertices(), fine.num_vertices());
  }
  SpectralEvaluation e;
  std::string text;
  std::atomic<bool> stop{false};
  interruptible(
      [&] {
        check_far_outlier(fine);
        check_far_outlier(coarse);
        if (given) {
          check_projection(P, coarse.num_vertices(), fine.num_vertices());
          check_projection_fits(P, fine, coarse);
        } else {
          P = closest_point_projection(fine, coarse.V);
        }
        EvaluationOptions eo;
        eo.k_eval = k;
        eo.k_levd = k_levd;
        eo.stop = &stop;
        e = evaluate_spectral(fine, coarse, P, eo);
        text = evaluation_json(e, "", "", given ? "given" : "closest-point", fine.num_vertices(),
                               coarse.num_vertices(), seconds_since(t0));
      },
      stop);
  return py::make_tuple(text, dense_array(e.C));
}

py::array_t<double> hks_reference_py(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
                                     Index reference, double t) {
  return vector_array(heat_kernel_signature(values, vectors, reference, t));
}

py::tuple prolongation_py(const py::array& Vc, const py::array& Fc, const py::array& V,
                          const py::array& F) {
  const Mesh coarse = to_mesh(Vc, Fc);
  const Mesh fine = to_mesh(V, F);
  Eigen::SparseMatrix<double> R;
  {
    py::gil_scoped_release release;
    R = prolongation(coarse, fine);
  }
  return csr_parts(R);
}

void write_matrix_market_py(const std::string& path, const py::array& data,
                            const py::array& indices, const py::array& indptr, Index rows,
                            Index cols) {
  const Eigen::SparseMatrix<double> P = from_csr_parts(data, indices, indptr, rows, cols);
  py::gil_scoped_release release;
  write_matrix_market(path, P);
}

py::tuple read_matrix_market_py(const std::string& path) {
  Eigen::SparseMatrix<double> A;
  {
    py::gil_scoped_release release;
    A = read_matrix_market(path);
  }
  return csr_parts(A);
}

}  // namespace
}  // namespace specsimp::python

PYBIND11_MODULE(_specsimp, m) {
  using namespace specsimp::python;
  namespace sp = specsimp;
  m.doc() = "The compiled part of specsimp; use the specsimp package, not this module.";
  // The exception classes live in Python (specsimp/_errors.py: several bases each); the
  // references are kept for the life of the process.
  const py::module_ errors = py::module_::import("specsimp._errors");
  static py::handle input_error = py::object(errors.attr("InputError")).release();
  static py::handle parameter_error = py::object(errors.attr("ParameterError")).release();
  static py::handle numerical_error = py::object(errors.attr("NumericalError")).release();
  static py::handle cancelled = py::object(errors.attr("Cancelled")).release();
  static py::handle error = py::object(errors.attr("Error")).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sp::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const sp::ParameterError& e) {
      PyErr_SetString(parameter_error.ptr(), e.what());
    } catch (const sp::NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    } catch (const sp::Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const sp::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  m.def("read_mesh", &read_mesh_py);
  m.def("write_mesh", &write_mesh_py);
  m.def("repair", &repair_py);
  m.def("option_table", &option_table_py);
  m.attr("max_eval_k") = sp::kMaxEvalK;
  m.def("methods", &methods_py);
  m.def("simplify", &simplify_py);
  m.def("laplacian", &laplacian_py);
  m.def("eigs", &eigs_py);
  m.def("evaluate", &evaluate_py);
  m.def("hks_reference", &hks_reference_py);
  m.def("prolongation", &prolongation_py);
  m.def("simplify_dataset", &simplify_dataset_py);
  m.def("write_matrix_market", &write_matrix_market_py);
  m.def("read_matrix_market", &read_matrix_market_py);
  m.def("version", [] { return std::string(sp::version()); });
}
