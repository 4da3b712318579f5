// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's step term (FastOptions::step_weight): a candidate's key is its
// marginal cost against the input's spectrum plus step_weight times the distance between
// the spectra before and after the collapse.
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "../src/simplify/fast/marginal_cost.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

Eigen::VectorXd increasing(int k, std::mt19937& rng) {
  std::uniform_real_distribution<double> step(0.5, 3.0);
  Eigen::VectorXd v(k);
  v[0] = 0.0;  // a zero eigenvalue, as every connected mesh has
  for (int i = 1; i < k; ++i) v[i] = v[i - 1] + step(rng);
  return v;
}

TEST(StepWeight, KeyIsTheMarginalCostPlusTheWeightedStep) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int k = 12;
  for (const SpectralCost cost : {SpectralCost::Levd, SpectralCost::L2}) {
    for (const double w : {0.0, 0.5, 2.0}) {
      const Eigen::VectorXd in = increasing(k, rng);
      Eigen::VectorXd now = in, d(k);
      for (int i = 1; i < k; ++i) now[i] *= 1.0 + noise(rng);
      for (int i = 0; i < k; ++i) d[i] = i == 0 ? 0.0 : now[i] * noise(rng);
      detail::MarginalCost key(cost, in, now, 0, w);
      key.update(true);
      const Eigen::VectorXd after = now + d;
      const auto dist = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
        return cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
      };
      const double expected = dist(in, after) - dist(in, now) + w * dist(now, after);
      EXPECT_NEAR(key.of_shifts(d.data()), expected, 1e-12 * (1.0 + std::abs(expected)))
          << "weight " << w;
      EXPECT_NEAR(key.of_estimate(after), expected, 1e-12 * (1.0 + std::abs(expected)));
    }
  }
}

TEST(StepWeight, ResolvedByThePlan) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.target_vertices = 600;
  EXPECT_EQ(plan_simplify(bunny, o).step_weight, 2.0);  // one partition
  o.partitions = 4;
  EXPECT_EQ(plan_simplify(bunny, o).step_weight, 0.0);  // partitioned
  o.fast.step_weight = 0.5;
  EXPECT_EQ(plan_simplify(bunny, o).step_weight, 0.5);
  o.partitions.reset();  // automatic
  EXPECT_EQ(plan_simplify(bunny, o).step_weight, 0.5);
  o.method = SimplifyMethod::Qem;
  EXPECT_EQ(plan_simplify(bunny, o).step_weight, 0.0);  // not the fast engine
}

TEST(StepWeight, RefusesBadWeights) {
  const Mesh m = test::icosphere(2);
  SimplifyOptions o;
  o.target_vertices = 100;
  for (double w : {-0.5, -2.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    o.fast.step_weight = w;
    EXPECT_THROW(plan_simplify(m, o), ParameterError) << w;
  }
  o.fast.step_weight.reset();  // automatic
  EXPECT_NO_THROW(plan_simplify(m, o));
}

/// A coarse sphere: every eigenvalue but the first is repeated (3, 5, 7, ... times), the
/// estimates err by about as much as the shifts, and the marginal cost alone follows
/// promised repairs. Measured (sphere 642 -> 400, spectral cost alone, a final stage of
/// 45 eigenvalues): L_evd 1-15 0.136 with the marginal cost alone, 0.0020 with the step
/// term (QEM 0.0016). With the default 60 and no geometric term this case is fragile:
/// in the ASan build's arithmetic the stepped run ended at 0.046 against 0.158.
TEST(StepWeight, KeepsACoarseSphereOnItsSpectrum) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 400;
  o.fast.geometric_weight = 0.0;
  o.fast.global_k = 45;
  o.fast.step_weight = 0.0;
  const SimplifyResult marginal = simplify(sphere, o);
  o.fast.step_weight.reset();
  const SimplifyResult stepped = simplify(sphere, o);
  ASSERT_TRUE(marginal.reached_target && stepped.reached_target);
  EXPECT_EQ(stepped.plan.step_weight, 2.0);
  EvaluationOptions eo;
  eo.k_eval = 30;
  const SpectralEvaluation a = evaluate_spectral(sphere, marginal.mesh, marginal.P, eo);
  const SpectralEvaluation b = evaluate_spectral(sphere, stepped.mesh, stepped.P, eo);
  EXPECT_LT(b.levd, 0.1 * a.levd);
  EXPECT_LT(b.CL, a.CL);
}

}  // namespace
}  // namespace specsimp
