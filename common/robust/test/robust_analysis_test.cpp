#include "robust/robust_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace kite::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

RobustSettings paper_example() { return RobustSettings{}; }  // K=-2, t_d=0.6, C0=-0.83, 20 %

// sup over sampled Delta in the closed unit disc (circle and interior rings).
double sampled_sup(Complex a, Complex b, Complex c, Complex d, int n) {
  double best = 0.0;
  for (int ring = 1; ring <= 4; ++ring) {
    const double rho = ring / 4.0;
    for (int k = 0; k < n; ++k) {
      const Complex delta = std::polar(rho, 2.0 * kPi * k / n);
      best = std::max(best, std::abs((a + b * delta) / (c + d * delta)));
    }
  }
  return best;
}

TEST(Mobius, ClosedFormEqualsSampledMaxRandom) {
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  int tested = 0;
  while (tested < 200) {
    const Complex a(n(rng), n(rng)), b(n(rng), n(rng)), c(n(rng), n(rng)), d(n(rng), n(rng));
    if (std::abs(d) > 0.9 * std::abs(c)) continue;  // keep the pole well outside the disc
    const MobiusDisc m = mobius_unit_disc(a, b, c, d);
    ASSERT_TRUE(m.bounded);
    const double s = sampled_sup(a, b, c, d, 20000);
    EXPECT_LE(s, m.sup_abs() * (1.0 + 1e-12));
    EXPECT_NEAR(s, m.sup_abs(), 1e-3 * m.sup_abs());
    ++tested;
  }
}

TEST(Mobius, UnboundedWhenPoleInDisc) {
  EXPECT_FALSE(mobius_unit_disc(1.0, 0.0, 1.0, 1.5).bounded);
  EXPECT_TRUE(std::isinf(mobius_unit_disc(1.0, 0.0, 1.0, 1.5).sup_abs()));
}

// The exact value from the normalised coefficients equals the sampled sup of S^p written with
// the Smith loop L = C G exactly as in the paper (an independent path through (5)).
TEST(Exact, EqualsSampledSupOfPaperFormula) {
  const RobustSettings s = paper_example();
  const double l_r = 0.9;
  for (int i = 0; i <= 60; ++i) {
    const double w = std::pow(10.0, -2.0 + 4.0 * i / 60.0);
    const Complex l = smith_loop(w, s);
    const Complex e = std::exp(Complex(0.0, w * s.t_d));
    const double wm = weight_m(w, s);
    const Complex a = 1.0 + l * (1.0 - e), b = l * (1.0 - e) * wm, c = 1.0 + l, d = l * wm;
    const double sampled = weight_p(w, l_r, s) * sampled_sup(a, b, c, d, 4000);
    const double exact = robust_performance_exact(w, l_r, s);
    EXPECT_NEAR(sampled, exact, 1e-3 * exact) << "w = " << w;
    EXPECT_LE(sampled, exact * (1.0 + 1e-9)) << "w = " << w;
  }
}

TEST(Nominal, SmithLoopGivesDelayedT0) {
  const RobustSettings s = paper_example();
  for (double w : {0.01, 0.3, 1.0, 5.0, 40.0}) {
    const Complex l = smith_loop(w, s);
    const Complex t = l / (1.0 + l);
    const Complex t_expected = nominal_t0(w, s) * std::exp(Complex(0.0, -w * s.t_d));  // (6)
    EXPECT_NEAR(std::abs(t - t_expected), 0.0, 1e-12) << w;
  }
}

TEST(Exact, NeverExceedsSufficientBound) {
  GridSettings g;
  for (double c0 : {-0.3, -0.83, -2.0, -4.0}) {
    for (double l_r : {0.2, 0.89, 2.0}) {
      RobustSettings s = paper_example();
      s.C0 = c0;
      int compared = 0;
      for (const FrequencyPoint& p : curves(s, l_r, g)) {
        // Appendix A bound everywhere; the RHS of (9) wherever it is <= 1 (the region the
        // condition is about: there RHS(9) >= bound >= exact, see appendix_a_bound).
        EXPECT_LE(p.exact8, p.bound_a * (1.0 + 1e-12) + 1e-15) << "C0 " << c0 << " w " << p.w;
        if (p.rhs9 <= 1.0) {
          EXPECT_LE(p.exact8, p.rhs9 * (1.0 + 1e-12) + 1e-15) << "C0 " << c0 << " w " << p.w;
          EXPECT_LE(p.bound_a, p.rhs9 * (1.0 + 1e-12) + 1e-15) << "C0 " << c0 << " w " << p.w;
          ++compared;
        }
      }
      EXPECT_GT(compared, 100);
    }
  }
}

// Where the condition (9) holds (RHS < 1), the exact value is below it, at every frequency
// of the paper example at its own l_r bound.
TEST(Exact, BelowSufficientBoundAtTheRateLimit) {
  const RobustSettings s = paper_example();
  const SearchResult r = lr_max_sufficient(s, GridSettings{});
  ASSERT_TRUE(r.ok);
  for (const FrequencyPoint& p : curves(s, r.value, GridSettings{})) {
    ASSERT_LT(p.rhs9, 1.0) << p.w;
    EXPECT_LE(p.exact8, p.rhs9) << p.w;
  }
}

TEST(Weights, PaperShapes) {
  const RobustSettings s = paper_example();
  EXPECT_NEAR(weight_m(1e-6, s), 0.2, 1e-6);                      // |K + dK|/|K| - 1 at w -> 0
  EXPECT_NEAR(weight_m(kPi / 0.12 * (1 - 1e-12), s), 2.2, 1e-9);  // continuous at pi/dtd
  EXPECT_DOUBLE_EQ(weight_m(1e3, s), 2.2);
  EXPECT_DOUBLE_EQ(weight_p(0.1, 1.0, s), 2.5 / 0.8);
  EXPECT_DOUBLE_EQ(weight_p(4.0, 1.0, s), 1.0 / (0.8 * 4.0));
}

TEST(Search, PaperExampleRateBound) {
  const SearchResult r = lr_max_sufficient(paper_example(), GridSettings{});
  ASSERT_TRUE(r.ok) << r.error;
  // The paper reports l_r = 0.89 1/s for C0 = -0.83; its K and t_d are not given exactly.
  EXPECT_NEAR(r.value, 0.89, 0.03 * 0.89);
  const SearchResult e = lr_max_exact(paper_example(), GridSettings{});
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_GE(e.value, r.value);  // (9) is sufficient for (8)
}

TEST(Search, RateBoundIsTight) {
  const GridSettings g;
  const RobustSettings s = paper_example();
  for (bool exact : {false, true}) {
    const SearchResult r = exact ? lr_max_exact(s, g) : lr_max_sufficient(s, g);
    ASSERT_TRUE(r.ok);
    const auto peak = [&](double l_r) {
      return exact ? peak_exact(s, l_r, g).value : peak_sufficient(s, l_r, g).value;
    };
    EXPECT_LT(peak(r.value), 1.0);
    EXPECT_GE(peak(r.value * (1.0 + 1e-5)), 1.0);
  }
}

TEST(Search, RobustStabilityBoundIsTight) {
  const GridSettings g;
  const SearchResult r = c0_max_robust_stability(paper_example(), g);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.value, 0.0);  // same sign as K
  RobustSettings s = paper_example();
  s.C0 = r.value;
  EXPECT_LT(peak_robust_stability(s, g).value, 1.0);
  s.C0 = r.value * (1.0 + 1e-5);
  EXPECT_GE(peak_robust_stability(s, g).value, 1.0);
  // Independent check on a 10x denser plain grid, no refinement: just below stays below 1.
  s.C0 = r.value * (1.0 - 1e-5);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    worst = std::max(worst, robust_stability_value(std::pow(10.0, -3.0 + 6.0 * i / 199999.0), s));
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(worst, 0.999);
}

TEST(Search, RateBoundFallsWithDelayAndUncertainty) {
  const GridSettings g;
  double prev = 1e9;
  for (double td : {0.2, 0.4, 0.6, 0.8, 1.0}) {
    RobustSettings s = paper_example();
    s.t_d = td;
    const SearchResult r = lr_max_sufficient(s, g);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_LT(r.value, prev) << "t_d " << td;
    prev = r.value;
  }
  prev = 1e9;
  for (double u : {0.05, 0.1, 0.2, 0.3, 0.4}) {
    RobustSettings s = paper_example();
    s.dK_rel = u;
    s.dtd_rel = u;
    const SearchResult r = lr_max_sufficient(s, g);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_LT(r.value, prev) << "uncertainty " << u;
    prev = r.value;
  }
}

TEST(Search, BestGainIsAMaximum) {
  const GridSettings g;
  const GainChoice c = c0_maximising_lr(paper_example(), g);
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_LT(c.C0, 0.0);
  EXPECT_GT(c.C0, c.C0_max_rs);
  for (double f : {0.9, 1.1}) {
    RobustSettings s = paper_example();
    s.C0 = c.C0 * f;
    const SearchResult r = lr_max_sufficient(s, g);
    ASSERT_TRUE(r.ok);
    EXPECT_LE(r.value, c.l_r * (1.0 + 1e-5));
  }
}

TEST(Validate, NamesTheCulprit) {
  RobustSettings s = paper_example();
  s.C0 = 0.83;  // wrong sign for K < 0
  EXPECT_NE(s.validate().find("C0"), std::string::npos);
  const SearchResult r = lr_max_sufficient(s, GridSettings{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("C0"), std::string::npos);
  s = paper_example();
  s.t_d = std::nan("");
  EXPECT_NE(s.validate().find("t_d"), std::string::npos);
  s = paper_example();
  s.C0 = -50.0;  // far beyond robust stability
  const SearchResult u = lr_max_sufficient(s, GridSettings{});
  EXPECT_FALSE(u.ok);
  EXPECT_NE(u.error.find("robustly stable"), std::string::npos);
}

}  // namespace
}  // namespace kite::robust
