// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: repair_mesh (every choice of its topology repairs: splits, cut or drop
// of non-orientable components) + simplify on tiny meshes built from the input bytes
// (fuzz/README.md). Coordinates lie on a coarse grid, so coincident vertices, zero-area
// faces, duplicates and non-manifold configurations are frequent.
#include <specsimp/edit_mesh.h>
#include <specsimp/mesh.h>
#include <specsimp/simplify.h>

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>

#include "fuzz_common.h"

using namespace specsimp;
using specsimp::fuzz::require;

namespace {

Mesh mesh_from(FuzzedDataProvider& in) {
  const int nv = in.ConsumeIntegralInRange<int>(3, 40);
  const int nf = in.ConsumeIntegralInRange<int>(1, 80);
  Mesh m;
  m.V.resize(nv, 3);
  m.F.resize(nf, 3);
  for (int v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) = 0.25 * in.ConsumeIntegralInRange<int>(-8, 8);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = in.ConsumeIntegralInRange<int>(0, nv - 1);
  return m;
}

void check_repaired(const Mesh& m, Index input_vertices, const RepairOptions& options,
                    const RepairReport& report) {
  require(static_cast<Index>(report.old_to_new.size()) == input_vertices, "old_to_new size");
  for (Index v : report.old_to_new) require(v >= -1 && v < m.num_vertices(), "old_to_new range");
  require(static_cast<Index>(report.face_origin.size()) == m.num_faces(), "face_origin size");
  for (size_t f = 1; f < report.face_origin.size(); ++f)
    require(report.face_origin[f - 1] < report.face_origin[f], "face_origin increasing");
  if (m.num_faces() == 0) return;
  require(m.F.minCoeff() >= 0 && m.F.maxCoeff() < m.num_vertices(), "indices in range");
  const MeshStats s = mesh_stats(m);
  require(s.unreferenced_vertices == 0, "repair leaves no unreferenced vertex");
  if (options.split_non_manifold) require(s.manifold, "split_non_manifold gives a manifold mesh");
  if (options.split_non_manifold_vertices && s.non_manifold_edges == 0)
    require(s.manifold, "split_non_manifold_vertices leaves no non-manifold vertex");
  if (options.non_orientable != NonOrientable::Refuse && s.non_manifold_edges == 0) {
    require(report.orientable, "cut or drop leaves an orientable mesh");
    require(s.oriented, "cut or drop leaves an oriented mesh");
    if (s.manifold) require(s.orientable, "a cut or dropped manifold mesh is orientable");
  }
  if (options.non_orientable == NonOrientable::Refuse && s.manifold)
    require(report.orientable == s.orientable, "report.orientable is the mesh's");
  if (s.manifold && report.orientable) require(s.oriented, "a manifold orientable mesh is oriented");
}

void check_simplified(const Mesh& input, const SimplifyResult& r) {
  EditMesh kernel(r.mesh);
  std::string why;
  require(kernel.validate(&why), "simplify output passes validate()");
  require(r.mesh.num_vertices() >= r.target_vertices, "never below the target");
  if (r.reached_target) require(r.mesh.num_vertices() == r.target_vertices, "exact target");
  require(r.mesh.V.allFinite(), "finite output coordinates");
  require(r.P.rows() == r.mesh.num_vertices() && r.P.cols() == input.num_vertices(), "P shape");
  const Eigen::VectorXd sums = r.P * Eigen::VectorXd::Ones(r.P.cols());
  for (Eigen::Index i = 0; i < sums.size(); ++i)
    require(std::abs(sums[i] - 1.0) < 1e-9, "rows of P sum to 1");
  require(count_components(r.mesh) == count_components(input), "components kept");
  require(count_boundary_loops(r.mesh) == count_boundary_loops(input), "boundary loops kept");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  RepairOptions repair;
  repair.split_non_manifold = in.ConsumeBool();
  repair.split_non_manifold_vertices = in.ConsumeBool();
  repair.non_orientable =
      in.PickValueInArray({NonOrientable::Refuse, NonOrientable::Cut, NonOrientable::Drop});
  SimplifyOptions options;
  options.method = in.ConsumeBool() ? SimplifyMethod::Exact : SimplifyMethod::Fast;
  options.k = in.ConsumeIntegralInRange<int>(1, 8);
  options.partitions = in.ConsumeIntegralInRange<int>(0, 4);
  options.threads = 1;
  const int target = in.ConsumeIntegralInRange<int>(1, 40);
  Mesh mesh = mesh_from(in);
  const Index input_vertices = mesh.num_vertices();

  const RepairReport report = repair_mesh(mesh, repair);  // in range and finite: no throw
  check_repaired(mesh, input_vertices, repair, report);
  options.target_vertices = target;
  try {
    check_simplified(mesh, simplify(mesh, options));
  } catch (const InputError&) {
  } catch (const ParameterError&) {
  } catch (const NumericalError&) {
  }
  return 0;
}
