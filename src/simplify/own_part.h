// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: on an input of several components, output vertices that lie
// nearer another component of the input than their own are moved onto their own.
#include <specsimp/mesh.h>

#include <Eigen/SparseCore>
#include <vector>

namespace specsimp::detail {

/// A vertex of a simplified part may end nearer another part of the input than its own
/// (parts that touch or interpenetrate: a button on a coat, an eye in a head). Then the
/// closest point of the input, the map an evaluator or a user's transfer takes between the
/// meshes (`specsimp eval`, pyFM, libigl's point_mesh_squared_distance), sends it to the
/// other part, and every function moved that way is wrong there. This moves each such
/// vertex of `output` (a simplification of `input` at the same scale, `P` its #output by
/// #input map, whose rows say each vertex's part) toward its closest point on its own
/// part, by the shortest move after which its own part is the nearest, unless a face
/// around it would then turn by 60 degrees or more or keep less than a quarter of its
/// area; `fixed` vertices stay. A part whose area the moves changed is then scaled back
/// to it about its area centroid (a part's area share sets its eigenvalues and heat
/// kernel), and the vertices that scaling took nearer another part move once more.
/// Returns the moves made (0 on an input of one component).
Index move_to_own_parts(const Mesh& input, Mesh& output, const Eigen::SparseMatrix<double>& P,
                        const std::vector<Index>& fixed);

}  // namespace specsimp::detail
