// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: simplify() for run_simplify_job(), which computes the input's
// eigenpairs on a spare core for its evaluation and shares them with the polish.
#include <specsimp/simplify.h>

namespace specsimp::detail {

class EarlyEigenpairs;

/// simplify(), the spectral polish taking the input's unit-area eigenpairs from
/// `input_pairs` (the job's: of the same input, at least polish_input_pairs() of them)
/// instead of solving them itself.
SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options,
                        EarlyEigenpairs& input_pairs);

}  // namespace specsimp::detail
