#include "mpc/path_following_mpc.hpp"

#include "planner/figure_eight.hpp"

#include "dense_qp.hpp"
#include "test_path.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <new>
#include <random>
#include <utility>
#include <vector>

// Counting global allocator: step() must not allocate.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace kite::mpc {
namespace {

using model::Vec2;
using model::wrap_pi;

constexpr double kTs = 0.01;
const model::ModelParams kParams{-2.0, 0.6, 25.0, 150.0};
constexpr int kN = 1400;  // 14 s period

planner::ReferencePath eight() { return testing::make_eight(kParams, kTs, kN); }

// Fixture running one MPC with either the dense reference solver or the default one.
struct Rig {
  PathFollowingMpc mpc;
  testing::DenseQpSolver dense;
  planner::ReferencePath path;
  explicit Rig(bool use_dense, const MpcSettings& s = MpcSettings(),
               planner::ReferencePath p = eight())
      : path(std::move(p)) {
    EXPECT_EQ(mpc.configure(s, 200), "");
    EXPECT_EQ(mpc.set_params(kParams), "");
    EXPECT_EQ(mpc.set_reference(path, 1), "");
    if (use_dense) mpc.set_solver(&dense);
  }
  int d() const { return mpc.delay_steps(); }
  // History of the kite flying exactly on the path so that it is at point j now.
  void on_path_history(int j) {
    std::vector<double> h;
    h.reserve(static_cast<std::size_t>(d()));
    for (int m = 0; m < d(); ++m) h.push_back(path.gamma[path.wrap(j + m)]);
    EXPECT_EQ(mpc.set_history(h.data(), static_cast<int>(h.size())), "");
  }
};

bool have_default_solver() { return make_default_solver(30) != nullptr; }

std::vector<bool> solvers() {
  std::vector<bool> v{true};
  if (have_default_solver()) v.push_back(false);
  return v;
}

TEST(MpcSettings, DefaultsValidAndErrorsNameField) {
  MpcSettings s;
  EXPECT_EQ(s.validate(), "");
  s.l_m = 3.5;  // key mpc.lm_rad (mpc::for_each_param)
  EXPECT_NE(s.validate().find("mpc.lm_rad = 3.5"), std::string::npos) << s.validate();
  s = MpcSettings();
  s.horizon = 0;
  EXPECT_NE(s.validate().find("horizon"), std::string::npos);
  s = MpcSettings();
  s.theta_max = 0.1;
  EXPECT_NE(s.validate().find("theta_max"), std::string::npos);
  PathFollowingMpc mpc;
  EXPECT_NE(mpc.configure(MpcSettings(), 300).find("max_delay_steps"), std::string::npos);
}

TEST(Mpc, RejectsBadInputs) {
  Rig rig(true);
  auto p = kParams;
  p.t_d = 5.0;
  EXPECT_NE(rig.mpc.set_params(p).find("t_d"), std::string::npos);
  p = kParams;
  p.v = -1;
  EXPECT_NE(rig.mpc.set_params(p).find("params.v"), std::string::npos);
  auto path = rig.path;
  path.ts = 0.02;
  EXPECT_NE(rig.mpc.set_reference(path, 2).find("ts"), std::string::npos);
  path = rig.path;
  path.xi[7](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(rig.mpc.set_reference(path, 2).find("point 7"), std::string::npos);
  EXPECT_NE(rig.mpc.set_limits(-1.0, 2.5).find("l_r"), std::string::npos);
  EXPECT_NE(rig.mpc.set_limits(1.0, 4.0).find("l_m"), std::string::npos);
  // NaN state: previous command held, flagged.
  rig.mpc.reset_history(0.3);
  const auto& out = rig.mpc.step(0.0, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_EQ(out.status, GuidanceStatus::kInvalidState);
  EXPECT_DOUBLE_EQ(out.gamma_cmd, 0.3);
}

TEST(Mpc, OnReferenceCommandEqualsReference) {
  for (const bool dense : solvers()) {
    Rig rig(dense);
    ASSERT_EQ(rig.mpc.set_limits(2.0, 2.5), "");  // the path's own rates stay inside
    const int d = rig.d();
    ASSERT_EQ(d, 60);
    double t = 0.0;
    for (const int j : {0, 100, kN / 4 - 60, kN / 2, 3 * kN / 4 - 60, kN - 30, kN - 60}) {
      rig.on_path_history(j);
      rig.mpc.set_reference(rig.path, static_cast<std::uint64_t>(j + 10));  // re-localise
      t += 1.0;
      const auto& out = rig.mpc.step(t, rig.path.xi[j]);
      const int l = rig.path.wrap(j + d);
      ASSERT_EQ(out.status, GuidanceStatus::kOk) << "dense " << dense << " j " << j;
      EXPECT_EQ(out.ref_index, l) << j;
      EXPECT_NEAR(out.ref_distance, 0.0, 1e-9);
      EXPECT_NEAR(out.gamma_cmd, rig.path.gamma[l], 1e-6) << "dense " << dense << " j " << j;
      for (int i = 0; i <= 30; ++i) {
        EXPECT_NEAR((out.mpc_prediction[i] - rig.path.xi[rig.path.wrap(l + i)]).norm(), 0.0, 1e-6);
      }
    }
  }
}

TEST(Mpc, PerturbedStateReturnsTowardsPath) {
  for (const bool dense : solvers()) {
    Rig rig(dense);
    // l_r above the path's own heading rate, so that the reference itself is flyable.
    ASSERT_EQ(rig.mpc.set_limits(2.0, 2.5), "");
    for (const int j : {200, 700, 1200}) {
      // Unit normal of the path at the predicted point, in (theta, cos(theta) phi).
      const int jd = rig.path.wrap(j + rig.d());
      const Vec2 t = rig.path.xi[rig.path.wrap(jd + 1)] - rig.path.xi[jd];
      const double c = std::cos(rig.path.xi[jd](0));
      const Vec2 nrm = Vec2(-t(1) * c, t(0)).normalized();
      for (const double off : {0.02, -0.02, 0.05, -0.05}) {
        rig.on_path_history(j);
        rig.mpc.set_reference(rig.path, rig.mpc.output().path_id + 1);
        const Vec2 xi = rig.path.xi[j] + off * Vec2(nrm(0), nrm(1) / c);
        const auto& out = rig.mpc.step(rig.mpc.output().stamp + 1.0, xi);
        ASSERT_EQ(out.status, GuidanceStatus::kOk);
        const int l = out.ref_index;
        auto dev = [&](int i) {
          const Vec2 e = out.mpc_prediction[i] - rig.path.xi[rig.path.wrap(l + i)];
          return std::hypot(e(0), std::cos(out.mpc_prediction[i](0)) * wrap_pi(e(1)));
        };
        EXPECT_GT(dev(0), 0.5 * std::abs(off));
        EXPECT_LT(dev(30), 0.95 * dev(0)) << j << " " << off;
        // Decreasing along the horizon once the heading has turned.
        for (int i = 15; i < 30; ++i) {
          EXPECT_LE(dev(i + 1), dev(i) + 1e-9) << j << " " << off << " " << i;
        }
      }
    }
  }
}

TEST(Mpc, PlansRespectRateAndMagnitudeLimits) {
  for (const bool dense : solvers()) {
    Rig rig(dense);
    const double lr = 0.99, lm = 2.5;
    ASSERT_EQ(rig.mpc.set_limits(lr, lm), "");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const int cases = dense ? 30 : 300;
    int rate_active = 0;
    for (int c = 0; c < cases; ++c) {
      const int j = static_cast<int>((uni(rng) + 1.0) * 0.5 * (kN - 1));
      rig.on_path_history(j);
      // Perturb the history and the state: the plan must still respect the limits.
      std::vector<double> h;
      h.reserve(static_cast<std::size_t>(rig.d()));
      for (int m = 0; m < rig.d(); ++m) {
        h.push_back(std::clamp(rig.path.gamma[rig.path.wrap(j + m)] + 0.5 * uni(rng), -2.5, 2.5));
      }
      rig.mpc.set_history(h.data(), static_cast<int>(h.size()));
      const Vec2 xi = rig.path.xi[j] + Vec2(0.08 * uni(rng), 0.1 * uni(rng));
      const auto& out = rig.mpc.step(static_cast<double>(c), xi);
      ASSERT_EQ(out.status, GuidanceStatus::kOk) << c;
      double prev = h.back();
      for (int i = 0; i < out.gamma_sequence.size(); ++i) {
        const double g = out.gamma_sequence[i];
        EXPECT_LE(std::abs(g), lm + 1e-9);
        EXPECT_LE(std::abs(wrap_pi(g - prev)), lr * kTs + 1e-9) << c << " " << i;
        EXPECT_NEAR(out.gamma_rate[i], wrap_pi(g - prev) / kTs, 1e-9);
        if (std::abs(out.gamma_rate[i]) > lr - 1e-6) ++rate_active;
        prev = g;
      }
    }
    EXPECT_GT(rate_active, 0);  // the cases do hit the rate bound (paper Fig. 6)
  }
}

TEST(Mpc, PreviousCommandOutsideMagnitudeBoundIsClamped) {
  Rig rig(true);
  rig.mpc.reset_history(3.0);  // e.g. the measured heading at start-up: flying down
  const auto& out = rig.mpc.step(0.0, rig.path.xi[100]);
  EXPECT_TRUE(out.prev_command_clamped);
  EXPECT_EQ(out.status, GuidanceStatus::kOk);
  EXPECT_LE(std::abs(out.gamma_cmd), 2.5 + 1e-9);
}

TEST(Mpc, UnconstrainedEqualsDenseSolutionWithoutBounds) {
  MpcSettings s;
  s.constrained = false;
  Rig rig(true, s);
  rig.on_path_history(300);
  const auto& out = rig.mpc.step(0.0, rig.path.xi[300] + Vec2(0.05, -0.04));
  ASSERT_EQ(out.status, GuidanceStatus::kOk);
  MpcQp q = rig.mpc.last_qp();  // A, B, c, x0 filled; bounds never set: infinite
  MpcQpSolution sol(q.H);
  testing::DenseQpSolver dense;
  ASSERT_EQ(dense.solve(q, &sol).status, qp::QpStatus::kSolved);
  const double g_l = rig.path.gamma[out.ref_index];
  EXPECT_NEAR(out.gamma_cmd, wrap_pi(sol.u[0](0) + g_l), 1e-7);
  for (int i = 0; i < q.H; ++i) {
    EXPECT_NEAR(out.gamma_sequence[i],
                wrap_pi(sol.u[i](0) + rig.path.gamma[rig.path.wrap(out.ref_index + i)]), 1e-7);
  }
}

TEST(Mpc, DefaultSolverAgreesWithDenseReference) {
  if (!have_default_solver()) GTEST_SKIP() << "common/qp solver not built yet";
  Rig a(true), b(false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int c = 0; c < 40; ++c) {
    const int j = static_cast<int>((uni(rng) + 1.0) * 0.5 * (kN - 1));
    a.on_path_history(j);
    b.on_path_history(j);
    const Vec2 xi = a.path.xi[j] + Vec2(0.1 * uni(rng), 0.15 * uni(rng));
    const auto& oa = a.mpc.step(c, xi);
    const auto& ob = b.mpc.step(c, xi);
    ASSERT_EQ(oa.status, GuidanceStatus::kOk);
    ASSERT_EQ(ob.status, GuidanceStatus::kOk);
    EXPECT_EQ(oa.ref_index, ob.ref_index);
    // The late inputs barely change the cost (R is small), so the solvers are compared on
    // the cost of their plans, on the command actually sent, and on hard feasibility.
    const MpcQp& q = b.mpc.last_qp();
    std::vector<double> ua, ub;
    for (int i = 0; i < 30; ++i) {
      const double g = b.path.gamma[b.path.wrap(ob.ref_index + i)];
      ua.push_back(wrap_pi(oa.gamma_sequence[i] - g));
      ub.push_back(wrap_pi(ob.gamma_sequence[i] - g));
    }
    double va = 0.0, vb = 0.0;
    const double ja = testing::ltv_cost(q, ua, &va), jb = testing::ltv_cost(q, ub, &vb);
    EXPECT_NEAR(ja, jb, 1e-7 * (1.0 + ja)) << c;
    EXPECT_LE(va, 1e-9);
    EXPECT_LE(vb, 1e-9);
    EXPECT_NEAR(oa.gamma_cmd, ob.gamma_cmd, 1e-5) << c;
    EXPECT_LE(ob.qp.iterations, 20);
  }
}

class FailingSolver final : public QpSolverInterface {
 public:
  qp::QpStats solve(const MpcQp&, MpcQpSolution*) override {
    qp::QpStats s;
    s.status = qp::QpStatus::kNumericalError;
    return s;
  }
};

TEST(Mpc, SolverFailureFallsBackRateLimitedTowardsReference) {
  Rig rig(true);
  FailingSolver bad;
  rig.mpc.set_solver(&bad);
  rig.mpc.reset_history(-1.0);
  const auto& out = rig.mpc.step(0.0, rig.path.xi[100]);
  EXPECT_EQ(out.status, GuidanceStatus::kSolverFallback);
  const double target = rig.path.gamma[out.ref_index];
  ASSERT_GT(target, -1.0 + 0.0099);
  EXPECT_NEAR(out.gamma_cmd, -1.0 + 0.99 * kTs, 1e-12);
  EXPECT_DOUBLE_EQ(rig.mpc.history(0), out.gamma_cmd);
}

// Closed loop on the control model (3) with the delay: gamma_k = gamma_cmd_{k-d}. Checks
// that the reference index advances without ever jumping to the other lobe, through both
// branches of the crossing.
void fly_closed_loop(Rig& rig, int start, int steps, int min_crossings) {
  const int n = rig.path.size();
  const int d = rig.d();
  Vec2 xi = rig.path.xi[start] + Vec2(0.03, -0.03);
  std::deque<double> plant_delay;
  for (int m = 0; m < d; ++m) plant_delay.push_back(rig.path.gamma[rig.path.wrap(start + m)]);
  std::vector<double> h(plant_delay.begin(), plant_delay.end());
  rig.mpc.set_history(h.data(), d);
  const auto cr = testing::find_crossing(rig.path);
  ASSERT_LT(cr.distance, 3e-3);
  int prev_l = -1, globals = 0, crossings = 0;
  double max_dev_late = 0.0;
  for (int k = 0; k < steps; ++k) {
    const auto& out = rig.mpc.step(k * kTs, xi);
    ASSERT_EQ(out.status, GuidanceStatus::kOk) << k;
    if (out.global_search) ++globals;
    if (prev_l >= 0) {
      // Signed advance of the reference index, modulo N.
      int adv = rig.path.wrap(out.ref_index - prev_l);
      if (adv > n / 2) adv -= n;
      // Off the path, the closest point may step back a little; once converged the index
      // advances monotonically. A lobe jump would be a jump of about N/2.
      EXPECT_GE(adv, k > 300 ? 0 : -3) << "k " << k << " l " << prev_l << " -> " << out.ref_index;
      EXPECT_LE(adv, 5) << "k " << k << " l " << prev_l << " -> " << out.ref_index;
      if (adv < -3 || adv > 5) break;
      for (const int c : {cr.i, cr.j}) {
        const int to_c = rig.path.wrap(c - prev_l);
        if (adv > 0 && to_c > 0 && to_c <= adv) ++crossings;
      }
    }
    prev_l = out.ref_index;
    if (k > 400) max_dev_late = std::max(max_dev_late, out.ref_distance);
    plant_delay.push_back(out.gamma_cmd);
    const double gamma_applied = plant_delay.front();
    plant_delay.pop_front();
    xi = model::f_d(xi, gamma_applied, kParams, kTs);
  }
  EXPECT_EQ(globals, 1);
  EXPECT_GE(crossings, min_crossings);
  EXPECT_LT(max_dev_late, 0.02);
}

TEST(Mpc, ClosedLoopIndexNeverJumpsLobes) {
  const bool dense = !have_default_solver();
  Rig rig(dense);
  // Two cycles through the crossing (with the slow dense solver: the first crossing only).
  fly_closed_loop(rig, kN / 4 - 150, dense ? 800 : 2 * kN + 200, dense ? 1 : 4);
}

TEST(Mpc, ClosedLoopOnPlannerPathCrossingAtIndexWrap) {
  if (!have_default_solver()) GTEST_SKIP() << "needs the fast solver";
  planner::PlannerSettings ps;
  const planner::PlanResult plan = planner::plan(ps, kParams, 0.99);
  ASSERT_TRUE(plan.ok) << plan.error;
  Rig rig(false, MpcSettings(), plan.path);
  const int n = plan.path.size();
  // The planner's crossing is near x = 0, i.e. near the index wrap N-1 -> 0, and N/2.
  const auto cr = testing::find_crossing(plan.path);
  EXPECT_TRUE(std::min(cr.i, n - cr.i) < 60 || std::min(cr.j, n - cr.j) < 60)
      << cr.i << " " << cr.j;
  fly_closed_loop(rig, n - 300, 2 * n + 100, 4);
}

TEST(Mpc, SameStampRecomputesAndMissedCyclesRepeatCommand) {
  Rig rig(true);
  rig.on_path_history(500);
  const double g1 = rig.mpc.step(1.0, rig.path.xi[500]).gamma_cmd;
  const double h1 = rig.mpc.history(1);
  const double g2 = rig.mpc.step(1.0, rig.path.xi[500]).gamma_cmd;
  EXPECT_DOUBLE_EQ(g1, g2);
  EXPECT_DOUBLE_EQ(rig.mpc.history(1), h1);
  // Three steps later (two missed): the held command appears twice before the new one.
  const auto& out = rig.mpc.step(1.03, rig.path.xi[503]);
  EXPECT_EQ(out.elapsed_steps, 3);
  EXPECT_DOUBLE_EQ(rig.mpc.history(1), g1);
  EXPECT_DOUBLE_EQ(rig.mpc.history(2), g1);
  EXPECT_DOUBLE_EQ(rig.mpc.history(3), g1);
}

TEST(Mpc, DelayPredictionMatchesExplicitSteps) {
  Rig rig(true);
  rig.on_path_history(50);
  const Vec2 xi0 = rig.path.xi[50] + Vec2(0.01, 0.02);
  const auto& out = rig.mpc.step(0.0, xi0);
  ASSERT_EQ(out.delay_prediction.size(), rig.d() + 1);
  Vec2 x = xi0;
  for (int m = 0; m < rig.d(); ++m) x = model::f_d(x, rig.path.gamma[50 + m], kParams, kTs);
  EXPECT_NEAR((out.xi_hat - x).norm(), 0.0, 1e-14);
  EXPECT_NEAR((out.delay_prediction[rig.d()] - x).norm(), 0.0, 1e-14);
  // Without delay compensation the MPC starts from xi_k.
  MpcSettings s;
  s.delay_compensation = false;
  Rig r0(true, s);
  const auto& o0 = r0.mpc.step(0.0, xi0);
  EXPECT_EQ(o0.delay_steps, 0);
  EXPECT_EQ(o0.xi_hat, xi0);
}

TEST(Mpc, StepDoesNotAllocate) {
  for (const bool constrained : {true, false}) {
    if (constrained && !have_default_solver()) continue;
    MpcSettings s;
    s.constrained = constrained;
    Rig rig(false, s);
    rig.on_path_history(10);
    FailingSolver bad;  // also exercise the fallback branch
    Vec2 xi = rig.path.xi[10] + Vec2(0.02, 0.0);
    const long before = g_allocations.load();
    for (int k = 0; k < 200; ++k) {
      if (k == 100) rig.mpc.set_solver(&bad);
      const auto& out = rig.mpc.step(k * kTs, xi);
      xi = model::f_d(xi, out.gamma_cmd, kParams, kTs);
    }
    rig.mpc.step(5.0, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0));
    EXPECT_EQ(g_allocations.load() - before, 0) << "constrained " << constrained;
  }
}

}  // namespace
}  // namespace kite::mpc
