#include "mpc/reference_search.hpp"

#include "test_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kite::mpc {
namespace {

const model::ModelParams kParams{-2.0, 0.6, 25.0, 150.0};

TEST(ReferenceSearch, CrossingStaysOnCurrentBranch) {
  const auto path = testing::make_eight(kParams, 0.01, 1400);
  const int n = path.size();
  // The two branches cross near N/4 and 3N/4, with headings of opposite sign.
  const auto cr = testing::find_crossing(path);
  EXPECT_LT(cr.distance, 2e-3);
  EXPECT_LT(path.gamma[cr.i] * path.gamma[cr.j], 0.0);
  const SearchSettings s;
  for (const int branch : {cr.i, cr.j}) {
    ReferenceSearch rs;
    // Lock on the branch a little before the crossing, then query points around the
    // crossing: the index must stay on the branch.
    auto r = rs.find(path.xi[branch - 10], path.gamma[branch - 10], -1, path.xi.data(),
                     path.gamma.data(), n, s);
    EXPECT_TRUE(r.global);
    EXPECT_EQ(r.index, branch - 10);
    for (int j = -9; j <= 10; ++j) {
      // Near the crossing the query is as close to the other branch as to this one.
      const model::Vec2 q = path.xi[path.wrap(branch + j)] + model::Vec2(2e-4, 2e-4);
      r = rs.find(q, 0.0, 1, path.xi.data(), path.gamma.data(), n, s);
      EXPECT_FALSE(r.global);
      EXPECT_EQ(r.index, path.wrap(branch + j)) << "branch " << branch << " j " << j;
    }
    // At the crossing, a kite on this branch displaced towards the other branch's point:
    // a plain global nearest-point search jumps lobes, the continued search does not.
    const int other = branch == cr.i ? cr.j : cr.i;
    rs.find(path.xi[branch - 1], 0.0, -1, path.xi.data(), path.gamma.data(), n, s);
    const model::Vec2 q = 0.2 * path.xi[branch] + 0.8 * path.xi[other];
    r = rs.find(q, 0.0, 1, path.xi.data(), path.gamma.data(), n, s);
    EXPECT_LE(std::abs(r.index - branch), 3);
    SearchSettings plain = s;
    plain.heading_weight = 0.0;
    ReferenceSearch fresh;
    const auto g = fresh.find(q, 0.0, -1, path.xi.data(), path.gamma.data(), n, plain);
    EXPECT_LE(std::abs(g.index - other), 3) << "the negative control must jump";
  }
}

TEST(ReferenceSearch, GlobalSearchPrefersMatchingHeading) {
  const auto path = testing::make_eight(kParams, 0.01, 1400);
  const int n = path.size();
  const SearchSettings s;
  const auto cr = testing::find_crossing(path);
  for (const int branch : {cr.i, cr.j}) {
    ReferenceSearch rs;
    const auto r =
        rs.find(path.xi[branch], path.gamma[branch], -1, path.xi.data(), path.gamma.data(), n, s);
    EXPECT_TRUE(r.global);
    EXPECT_LE(std::abs(r.index - branch), 1) << branch;
  }
}

TEST(ReferenceSearch, RelocksWhenFarAndWrapsIndex) {
  const auto path = testing::make_eight(kParams, 0.01, 1400);
  const int n = path.size();
  const SearchSettings s;
  ReferenceSearch rs;
  auto r = rs.find(path.xi[n - 2], path.gamma[n - 2], -1, path.xi.data(), path.gamma.data(), n, s);
  EXPECT_EQ(r.index, n - 2);
  r = rs.find(path.xi[3], path.gamma[3], 5, path.xi.data(), path.gamma.data(), n, s);
  EXPECT_FALSE(r.global);
  EXPECT_EQ(r.index, 3);
  // A jump far away (e.g. after a re-initialisation of the estimator) re-localises.
  r = rs.find(path.xi[n / 2], path.gamma[n / 2], 1, path.xi.data(), path.gamma.data(), n, s);
  EXPECT_TRUE(r.global);
  EXPECT_EQ(r.index, n / 2);
}

}  // namespace
}  // namespace kite::mpc
