// SPDX-License-Identifier: GPL-3.0-or-later
/// @file prepare.cpp
/// prepare_mesh(): repair_mesh(), then the refusals of what simplify() cannot take, each
/// naming the offending element by the index the user knows.

#include <specsimp/errors.h>
#include <specsimp/repair.h>

#include "counted.h"

#include <string>
#include <vector>

namespace specsimp {
namespace {

/// `what` continued by ", " (or `separator`) and `more`, either of them possibly empty.
std::string joined(std::string what, const std::string& more, const char* separator = ", ") {
  if (more.empty()) return what;
  return what.empty() ? more : what + separator + more;
}

/// Holds a mesh at the library's scale (working_scale_exponent()) while it lives, and puts
/// it back at its own scale (exactly) when it goes, on a refusal too.
class AtLibraryScale {
 public:
  explicit AtLibraryScale(Mesh& mesh) : mesh_(mesh), e_(working_scale_exponent(mesh)) {
    scale_by_power_of_two(mesh_, e_);
  }
  ~AtLibraryScale() { scale_by_power_of_two(mesh_, -e_); }
  AtLibraryScale(const AtLibraryScale&) = delete;
  AtLibraryScale& operator=(const AtLibraryScale&) = delete;

 private:
  Mesh& mesh_;
  int e_;
};

}  // namespace

Preparation prepare_mesh(Mesh& mesh, const PrepareOptions& options) {
  // Zero areas and coincident vertices are told at a scale where no area underflows.
  const AtLibraryScale scaled(mesh);
  const std::string prefix = options.name.empty() ? "" : options.name + ": ";
  const Index before = mesh.num_vertices();
  Preparation p;
  try {
    p.repair = repair_mesh(mesh, options.repair);
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  }
  const RepairReport& repair = p.repair;
  p.changes = options.earlier_changes;
  if (repair.changed() || repair.unmerged_coincident > 0)
    p.changes = joined(p.changes, repair.summary());

  MeshStats stats = mesh_stats(mesh);
  if (!stats.manifold) {
    // Name the elements by the indices the user knows.
    const std::vector<Index>& to_source = options.source_to_mesh;
    std::vector<Index> to_user(static_cast<size_t>(mesh.num_vertices()), -1);
    const size_t sources = to_source.empty() ? static_cast<size_t>(before) : to_source.size();
    for (size_t i = sources; i-- > 0;) {
      const Index m = to_source.empty() ? static_cast<Index>(i) : to_source[i];
      if (m >= 0 && m < before && repair.old_to_new[m] >= 0)
        to_user[repair.old_to_new[m]] = static_cast<Index>(i);
    }
    for (Index* v : {&stats.first_non_manifold_edge[0], &stats.first_non_manifold_edge[1],
                     &stats.first_non_manifold_vertex})
      if (*v >= 0) *v = to_user[*v];
    throw InputError(prefix + describe_non_manifold(stats) + " (" + options.index_note + "; " +
                     options.split_hint + ")");
  }
  if (!repair.orientable) {
    if (repair.first_non_orientable_component < 0)  // not reached: manifold meshes name one
      throw InputError(prefix +
                       "mesh is not orientable (a component is a Moebius strip or similar)");
    Index face = repair.first_non_orientable_face;
    if (!options.face_to_source.empty()) face = options.face_to_source[face];
    const Index others = repair.non_orientable_components - 1;
    throw InputError(
        prefix + "component " + std::to_string(repair.first_non_orientable_component) + " (" +
        detail::counted(repair.first_non_orientable_faces, "face", "faces") + ", face " +
        std::to_string(face) + " of " + options.face_source + " among them) is not orientable " +
        "(a Moebius strip or similar" +
        (others > 0 ? "; " + detail::counted(others, "other component is", "other components are") +
                          " not orientable either"
                    : "") +
        "); " + options.non_orientable_hint);
  }
  if (mesh.num_faces() == 0 && repair.dropped_components > 0)
    throw InputError(prefix + "no component is orientable (" +
                     detail::counted(repair.dropped_components, "component", "components") +
                     ", " + detail::counted(repair.dropped_faces, "face", "faces") +
                     ", all dropped); " + options.all_dropped_hint);
  if (mesh.num_faces() == 0)
    throw InputError(prefix +
                     "the mesh has no area: every face is degenerate (two of its corners "
                     "coincide once coincident vertices are merged; do all vertices lie at "
                     "one point?)");
  if (repair.zero_area_faces > 0) {
    // A vertex with no area around it has no mass: the eigenproblem would be singular.
    std::vector<double> area(static_cast<size_t>(mesh.num_vertices()), 0.0);
    for (Index f = 0; f < mesh.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) area[mesh.F(f, c)] += face_area(mesh, f);
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (area[v] == 0.0)
        throw InputError(
            prefix + "vertex " + std::to_string(v) +
            " of the repaired mesh has only zero-area faces (" +
            detail::counted(repair.zero_area_faces, "zero-area face", "zero-area faces") +
            " in all)");
    p.changes = joined(
        p.changes,
        (repair.zero_area_faces == 1
             ? std::string("1 face has zero area (face ")
             : std::to_string(repair.zero_area_faces) + " faces have zero area (first: face ") +
            std::to_string(repair.first_zero_area_face) + " of the repaired mesh), kept",
        "; ");
  }
  return p;
}

}  // namespace specsimp
