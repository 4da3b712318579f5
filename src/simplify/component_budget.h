// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: how a mesh of several components shares its vertex
// budget among them.
#include <specsimp/edit_mesh.h>
#include <specsimp/mesh.h>

#include <vector>

namespace specsimp::detail {

/// A component keeps at least this many vertices (or all it has): a tetrahedron, the
/// fewest a closed surface can have, where the link condition stops anyway.
constexpr Index kMinComponentVertices = 4;

/// Vertices per component for `total` in all: in proportion to `area` (by Weyl's law a
/// component's share of the eigenvalues below any bound, so of a spectrum kept up to a
/// frequency), at least min(kMinComponentVertices, alive) and at most `alive` each; the
/// largest fractional parts get the rounding remainder (ties: lower index). A component
/// of zero (or non-finite) area gets the minimum; when every component has zero area the
/// vertex counts are the weights; what the proportional share cannot place goes to the
/// components with room, in index order. Deterministic.
std::vector<Index> component_targets(const std::vector<double>& area,
                                     const std::vector<Index>& alive, Index total);

/// keep_area_shares() scales a component by at most this factor (either way): one that
/// lost more than 15/16 of its area is not blown up further into something unlike its
/// input, while a small part of a few vertices that lost most of its area still takes
/// its share back (with 2, parts of the many-component meshes that had lost over 3/4
/// stayed short, and the mesh's whole unit-area spectrum moved with them:
/// bench/results/heldout-components.md).
constexpr double kMaxAreaScale = 4.0;

/// The components of a simplified mesh keep their shares of the area (the fast engine
/// with FastOptions::scale_invariant): the eigenvalues of a mesh of several components
/// are those of its components, each in proportion to the inverse of its area, so on
/// the unit-area mesh (the thesis's evaluation) a component that shrank more than the
/// others shifts every other's eigenvalues. Each component (labels: per kernel vertex,
/// as in the input; area_in: per component, the input's) is scaled about its area
/// centroid so that its area over its input area equals that ratio of the component
/// with the largest input area, which stays where it is; the scale is clamped to
/// [1 / kMaxAreaScale, kMaxAreaScale], and a component of zero area or with a locked
/// vertex (EditMesh::locked: it never moves) is left alone. Returns the number of
/// components moved.
int keep_area_shares(EditMesh& mesh, const std::vector<Index>& labels,
                     const std::vector<double>& area_in);

}  // namespace specsimp::detail
