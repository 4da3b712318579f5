#pragma once
// Private to the simplify module: how a mesh of several components shares its vertex
// budget among them (issue 12 item 8, issue 15 item 3).
#include <specsimp/mesh.h>

#include <vector>

namespace specsimp::detail {

/// A component keeps at least this many vertices (or all it has): a tetrahedron, the
/// fewest a closed surface can have, where the link condition stops anyway.
constexpr Index kMinComponentVertices = 4;

/// Vertices per component for `total` in all (issue 12 item 8, issue 15 item 3): in
/// proportion to `area` (by Weyl's law a component's share of the eigenvalues below any
/// bound, so of a spectrum kept up to a frequency), at least min(kMinComponentVertices,
/// alive) and at most `alive` each; the largest fractional parts get the rounding
/// remainder (ties: lower index). A component of zero (or non-finite) area gets the
/// minimum; when every component has zero area the vertex counts are the weights; what
/// the proportional share cannot place goes to the components with room, in index order.
/// Deterministic.
std::vector<Index> component_targets(const std::vector<double>& area,
                                     const std::vector<Index>& alive, Index total);

}  // namespace specsimp::detail
