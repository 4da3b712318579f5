// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: the spectral polish (SimplifyOptions::polish), a last step that
// moves the output's vertices, a small fraction of an edge each, to make the functional
// map C = Phi~^T M~ P Phi (unit area, closest-point P: the map `specsimp eval` measures)
// orthonormal over the first k eigenvectors and to keep the first k eigenvalues.
#include <specsimp/eigen.h>
#include <specsimp/mesh.h>
#include <specsimp/simplify.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace specsimp::detail {

class ProgressReporter;

/// The polish's objective for one input and one output connectivity:
///   J(X) = sum over the cuts c of ||C_c^T C_c - I||_F^2 + sum_i w_i r_i^2,
/// C_c the first c x c block of C for coarse positions X, r_i the relative error of the
/// output's i-th unit-area eigenvalue (the input's zero ones left out), w_i fixed at the
/// start so that each of the two blocks (the first 15 eigenvalues, the rest) weighs its
/// mean squared error relative to the start's, the rest kTailWeight times (polish.cpp).
/// Several cuts around k, so that no single cut is what the moves fit.
class PolishObjective {
 public:
  /// `input`: the mesh simplified (eigenpairs up to the largest cut are computed here);
  /// `output`: its simplification, whose faces stay; `k`: the eigenvectors matched;
  /// `threads`: for the closest points and the resolvents (0: all cores; the value does
  /// not depend on it); `input_pairs`: the input's unit-area eigenpairs when known (at
  /// least polish_input_pairs() of them; otherwise they are solved here).
  PolishObjective(const Mesh& input, const Mesh& output, int k, int threads = 0,
                  const EigenPairs* input_pairs = nullptr);
  ~PolishObjective();
  PolishObjective(const PolishObjective&) = delete;
  PolishObjective& operator=(const PolishObjective&) = delete;

  /// The cuts (ascending; the largest at most the output's vertices - 1).
  const std::vector<int>& cuts() const;
  /// J at output positions X (#output by 3); with `gradient`, dJ/dX too (analytic: the
  /// eigenvalues' and eigenvectors' first-order perturbation, the closest points moving
  /// on their input triangles).
  double value(const MatrixX3d& X, MatrixX3d* gradient = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `steps` (SimplifyPlan::polish_steps) of SimplifyOptions::polish on `output` (a
/// simplification of `input`, at the same scale): gradient steps on PolishObjective, each
/// taken only when J falls, no vertex leaves a ball of max_move times its mean edge length
/// around its start, and every face holds (move_limits.h: no face turns by 60 degrees or
/// more or keeps less than a quarter of its area). `fixed`: output
/// vertices that stay (the kept ones). Returns the steps taken.
int polish(const Mesh& input, Mesh& output, int steps, const PolishOptions& options,
           const std::vector<Index>& fixed, int threads, const EigenPairs* input_pairs,
           ProgressReporter& reporter);

/// PolishOptions::steps, or its automatic value (kAutoPolishSteps on a strong reduction
/// by the fast method, simplify.h) for a target of `target` of `input_vertices`.
int resolve_polish_steps(const SimplifyOptions& options, Index input_vertices, Index target);

/// The cuts of PolishObjective for `k` on an output and input of these sizes (empty:
/// the output is too small), and the input eigenpairs they take (the largest cut; 0 when
/// empty).
std::vector<int> polish_cuts(int k, Index output_vertices, Index input_vertices);
int polish_input_pairs(int k, Index output_vertices, Index input_vertices);

}  // namespace specsimp::detail
