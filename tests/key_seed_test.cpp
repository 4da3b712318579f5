// SPDX-License-Identifier: GPL-3.0-or-later
// FastOptions::key_seed: keys moved by at most kKeyJitter (relative), fixed per edge,
// placement and seed. A seed is a reproducible run: the same output for every thread
// count; another seed takes other near-ties and gives another output of about the same
// quality (bench/results/rule-noise.md measures how far single runs spread).
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace specsimp {
namespace {

SimplifyResult run(const Mesh& mesh, int seed, int threads) {
  SimplifyOptions o;
  o.target_vertices = 600;
  o.fast.key_seed = seed;
  o.threads = threads;
  return simplify(mesh, o);
}

bool same(const Mesh& a, const Mesh& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.V == b.V && a.F == b.F;
}

TEST(KeySeed, ASeedIsOneOutputAndAnotherSeedAnother) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  const SimplifyResult plain = run(bunny, 0, 2);
  const SimplifyResult one = run(bunny, 1, 2);
  const SimplifyResult one_alone = run(bunny, 1, 1);
  const SimplifyResult two = run(bunny, 2, 2);
  for (const SimplifyResult* r : {&plain, &one, &one_alone, &two}) {
    ASSERT_TRUE(r->reached_target);
    EXPECT_EQ(r->mesh.num_vertices(), 600);
  }
  EXPECT_TRUE(same(one.mesh, one_alone.mesh)) << "a seed's output depends on the threads";
  EXPECT_FALSE(same(one.mesh, plain.mesh)) << "seed 1 changed no choice";
  EXPECT_FALSE(same(one.mesh, two.mesh)) << "seeds 1 and 2 made the same choices";
  // About the same quality: bounds wide enough for one run's spread between seeds
  // (bench/results/rule-noise.md), far tighter than a broken key would keep.
  EvaluationOptions eo;
  eo.k_eval = 30;
  const SpectralEvaluation base = evaluate_spectral(bunny, plain.mesh, plain.P, eo);
  for (const SimplifyResult* r : {&one, &two}) {
    const SpectralEvaluation e = evaluate_spectral(bunny, r->mesh, r->P, eo);
    EXPECT_LT(e.levd, 3.0 * base.levd);
    EXPECT_GT(e.levd, base.levd / 3.0);
    EXPECT_LT(e.eig_rel_err_first, 1.5 * base.eig_rel_err_first);
    EXPECT_GT(e.eig_rel_err_first, base.eig_rel_err_first / 1.5);
  }
}

TEST(KeySeed, RefusesNegativeSeeds) {
  const Mesh m = test::icosphere(2);
  SimplifyOptions o;
  o.target_vertices = 100;
  o.fast.key_seed = -1;
  EXPECT_THROW(plan_simplify(m, o), ParameterError);
  o.fast.key_seed = 7;
  EXPECT_NO_THROW(plan_simplify(m, o));
}

}  // namespace
}  // namespace specsimp
