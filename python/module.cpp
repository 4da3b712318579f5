// SPDX-License-Identifier: GPL-3.0-or-later
// specsimp._specsimp: the compiled part of the Python module. The functions here take
// arrays already checked by specsimp/_arrays.py and options already checked by
// specsimp/__init__.py; the long ones release the GIL. Library exceptions become the
// classes of specsimp/_errors.py with the library's message.
#include "convert.h"

#include "early_eigenpairs.h"
#include "report_json.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>
#include <specsimp/version.h>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>

namespace specsimp::python {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

py::tuple read_mesh_py(const std::string& path) {
  Mesh mesh;
  {
    py::gil_scoped_release release;
    mesh = read_mesh(path);
  }
  return py::make_tuple(vertices_array(mesh.V), faces_array(mesh.F));
}

void write_mesh_py(const std::string& path, const py::array& V, const py::array& F) {
  const Mesh mesh = to_mesh(V, F);
  py::gil_scoped_release release;
  write_mesh(path, mesh);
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

/// SimplifyOptions' defaults, under the keyword names of specsimp.simplify().
py::dict default_options() {
  const SimplifyOptions o;
  py::dict d;
  d["method"] = method_name(o.method);
  d["target"] = o.target_vertices;
  d["ratio"] = o.ratio;
  d["k"] = o.k;
  d["partitions"] = o.partitions;
  d["vertices_per_partition"] = o.vertices_per_partition;
  d["similar"] = o.exact.similar;
  d["candidates"] = o.exact.candidates;
  d["cost"] = o.cost == SpectralCost::L2 ? "l2" : "levd";
  d["placements"] = o.fast.placements;
  d["refresh_fraction"] = o.fast.refresh_fraction;
  d["local_correction"] = o.fast.local_correction;
  d["screening"] = o.fast.screening;
  d["placement_margin"] = o.fast.placement_margin;
  d["global_stage"] = o.fast.global_stage;
  d["global_k"] = o.fast.global_k;
  d["final_stage"] = o.fast.final_stage;
  d["cost_head"] = o.fast.cost_head;
  d["geometric_weight"] = o.fast.geometric_weight;
  d["step_weight"] = o.fast.step_weight;
  d["scale_invariant"] = o.fast.scale_invariant;
  d["rescore_every"] = o.fast.rescore_every;
  d["threads"] = o.threads;
  d["max_dihedral_degrees"] = o.legality.max_dihedral_degrees;
  d["surface_check"] = o.legality.check_input_surface;
  return d;
}

SimplifyOptions options_from(const py::dict& d) {
  SimplifyOptions o;
  o.method = method_from_name(d["method"].cast<std::string>());
  o.target_vertices = d["target"].cast<Index>();
  o.ratio = d["ratio"].cast<double>();
  o.k = d["k"].cast<int>();
  o.partitions = d["partitions"].cast<int>();
  o.vertices_per_partition = d["vertices_per_partition"].cast<int>();
  o.exact.similar = d["similar"].cast<int>();
  o.exact.candidates = d["candidates"].cast<int>();
  o.cost = d["cost"].cast<std::string>() == "l2" ? SpectralCost::L2 : SpectralCost::Levd;
  o.fast.placements = d["placements"].cast<std::vector<double>>();
  o.fast.refresh_fraction = d["refresh_fraction"].cast<double>();
  o.fast.local_correction = d["local_correction"].cast<bool>();
  o.fast.screening = d["screening"].cast<bool>();
  o.fast.placement_margin = d["placement_margin"].cast<double>();
  o.fast.global_stage = d["global_stage"].cast<double>();
  o.fast.global_k = d["global_k"].cast<int>();
  o.fast.final_stage = d["final_stage"].cast<double>();
  o.fast.cost_head = d["cost_head"].cast<int>();
  o.fast.geometric_weight = d["geometric_weight"].cast<double>();
  o.fast.step_weight = d["step_weight"].cast<double>();
  o.fast.scale_invariant = d["scale_invariant"].cast<bool>();
  o.fast.rescore_every = d["rescore_every"].cast<int>();
  o.threads = d["threads"].cast<int>();
  o.legality.max_dihedral_degrees = d["max_dihedral_degrees"].cast<double>();
  o.legality.check_input_surface = d["surface_check"].cast<bool>();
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

/// simplify() as `specsimp simplify` runs it: the input prepared (automatic repairs,
/// refusals), the library call, the evaluation unless eval_k is 0, the --report document.
/// Returns (V, F, P parts, report JSON text, warning text, old_to_new, input V, input F).
py::tuple simplify_py(const py::array& V, const py::array& F, const py::dict& opts,
                      const py::object& progress, bool split_non_manifold,
                      const std::string& nonorientable, int eval_k) {
  const auto t0 = Clock::now();
  Mesh input = to_mesh(V, F);
  SimplifyOptions options = options_from(opts);
  set_progress(options, progress);
  cli::ReportInputs in;
  in.method = opts["method"].cast<std::string>();
  in.cost = opts["cost"].cast<std::string>();
  in.options = &options;
  in.repair = split_non_manifold;
  in.nonorientable = nonorientable;
  in.eval_k = eval_k;
  PrepareOptions prepare;
  prepare.repair = repair_options(split_non_manifold, nonorientable);
  prepare.index_note = "0-based vertex indices of V";
  prepare.face_source = "F";
  prepare.split_hint = "split_nonmanifold=True splits it into a manifold mesh";
  prepare.non_orientable_hint =
      "nonorientable='cut' cuts it open along a seam, nonorientable='drop' removes it";
  prepare.all_dropped_hint = "nonorientable='cut' cuts them open instead";
  Preparation prep;
  SimplifyResult r;
  SpectralEvaluation e;
  std::string report;
  {
    py::gil_scoped_release release;
    check_far_outlier(input);
    prep = prepare_mesh(input, prepare);
    const Index target = resolve_target(input.num_vertices(), options);  // validates
    cli::EarlyEigenpairs early(
        input, eval_k,
        eval_k > 0 && cli::EarlyEigenpairs::worth(input, target, eval_k, options.threads));
    r = simplify(input, options);
    if (eval_k > 0) {
      const auto te = Clock::now();
      EvaluationOptions eo;
      eo.k_eval = eval_k;
      e = early.evaluate(r.mesh, r.P, eo);
      in.eval_seconds = seconds_since(te);
      in.evaluation = &e;
    }
    in.wall_seconds = seconds_since(t0);
    report = cli::json_text(cli::simplify_report_json(r, in), 2);
  }
  return py::make_tuple(vertices_array(r.mesh.V), faces_array(r.mesh.F), csr_parts(r.P), report,
                        prep.changes, index_array(prep.repair.old_to_new), vertices_array(input.V),
                        faces_array(input.F));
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
        nlohmann::json j = cli::eval_json("", "", given ? "given" : "closest-point",
                                          fine.num_vertices(), coarse.num_vertices(), e);
        j["seconds"] = seconds_since(t0);
        text = cli::json_text(j);
      },
      stop);
  return py::make_tuple(text, dense_array(e.C));
}

py::array_t<double> hks_reference_py(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
                                     Index reference, double t) {
  return vector_array(heat_kernel_signature(values, vectors, reference, t));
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
  m.def("default_options", &default_options);
  m.def("methods", &methods_py);
  m.def("simplify", &simplify_py);
  m.def("laplacian", &laplacian_py);
  m.def("eigs", &eigs_py);
  m.def("evaluate", &evaluate_py);
  m.def("hks_reference", &hks_reference_py);
  m.def("write_matrix_market", &write_matrix_market_py);
  m.def("read_matrix_market", &read_matrix_market_py);
  m.def("version", [] { return std::string(sp::version()); });
}
