// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs whose parts interpenetrate: every output vertex of the thesis's method lies
// nearest its own part of the input (SimplifyResult::moved_to_own_part), so that the
// closest-point map keeps each vertex on its part.
#include <specsimp/input_surface.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace specsimp {
namespace {

/// A sphere of radius 1 and a smaller one centred on its surface (half inside it).
Mesh sphere_with_a_part_stuck_in() {
  return test::side_by_side(test::icosphere(3), test::icosphere(2, 0.35),
                            Eigen::RowVector3d(0.0, 0.0, 1.0));
}

/// The output vertices whose closest point of the input lies on another part than the
/// input vertices they stand for (P's row).
Index vertices_nearer_another_part(const Mesh& input, const SimplifyResult& r) {
  const std::vector<Index> label = component_labels(input);
  const InputSurface surface(input);
  const Eigen::SparseMatrix<double, Eigen::RowMajor> P = r.P;
  Index wrong = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    const Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P, v);
    const SurfacePoint p = surface.closest(r.mesh.V.row(v).transpose());
    if (label[input.F(p.face, 0)] != label[it.col()]) ++wrong;
  }
  return wrong;
}

TEST(OwnPart, EveryVertexEndsNearestItsOwnPart) {
  const Mesh input = sphere_with_a_part_stuck_in();
  ASSERT_EQ(count_components(input), 2);
  SimplifyOptions o;
  o.target_vertices = 120;
  const SimplifyResult r = simplify(input, o);
  EXPECT_EQ(vertices_nearer_another_part(input, r), 0);
  // The parts' vertices near the other one were moved (an edge collapse's placement does
  // not look at the other part), and only a few.
  EXPECT_GT(r.moved_to_own_part, 0);
  EXPECT_LT(r.moved_to_own_part, r.mesh.num_vertices() / 10);
  // Kept vertices stay where they are, even nearer the other part.
  o.keep = {0, 1};
  const SimplifyResult k = simplify(input, o);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(k.mesh.V.row(k.kept[i]), input.V.row(o.keep[i]));
}

TEST(OwnPart, OnePartOrABaselineMovesNothing) {
  SimplifyOptions o;
  o.target_vertices = 200;
  EXPECT_EQ(simplify(test::icosphere(3), o).moved_to_own_part, 0);
  o.method = SimplifyMethod::Qem;
  EXPECT_EQ(simplify(sphere_with_a_part_stuck_in(), o).moved_to_own_part, 0);
}

}  // namespace
}  // namespace specsimp
