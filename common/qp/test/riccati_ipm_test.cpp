// Tests of the Riccati interior-point solver (qp/riccati_ipm.hpp) against an independent
// dense reference (test/dense_qp_reference.hpp), KKT conditions computed here from the
// problem data, input validation, allocation-free solve, and iteration counts.
#include "qp/riccati_ipm.hpp"
#include "qp/test/dense_qp_reference.hpp"
#include "qp/test/qp_instances.hpp"
#include "stats/percentile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

// ---- Heap allocation counter for the whole binary (glibc malloc interposition). ------
// Every allocation path (operator new, Eigen's aligned_malloc, std containers) ends in
// one of these, so counting here proves that solve() never touches the heap.
// Under AddressSanitizer, ASan owns malloc: memory from __libc_malloc freed by ASan's
// free() crashed the binary (found by the sanitizer build, issue 17), so there the count
// comes from ASan's allocator hook, which sees every allocation as well.
#if defined(__SANITIZE_ADDRESS__)
#define KITE_QP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KITE_QP_TEST_ASAN 1
#endif
#endif
#ifdef KITE_QP_TEST_ASAN
// sanitizer/allocator_interface.h (clang ships it, GCC 12 does not; libasan has the symbol).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif
namespace {
std::atomic<bool> g_count_allocs{false};
std::atomic<long> g_allocs{0};
}  // namespace
#ifdef KITE_QP_TEST_ASAN
namespace {
void count_malloc(const volatile void* /*p*/, std::size_t /*n*/) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
}
void ignore_free(const volatile void* /*p*/) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(count_malloc, ignore_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_memalign(al, n);
}
int posix_memalign(void** p, std::size_t al, std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  *p = __libc_memalign(al, n);
  return *p ? 0 : 12;
}
}
#endif

namespace kite::qp {
namespace {

using testing::InstanceKind;
using Qp = LtvQp<2, 1>;
using Sol = LtvQpSolution<2, 1>;
using Solver = RiccatiIpm<2, 1>;
constexpr int kH = 30;

// KKT conditions of the contract's problem, evaluated from the data and the returned
// primal and dual values with the Lagrangian documented in ltv_qp.hpp. Returns the
// largest violation, each term scaled by the size of what it compares.
template <int NX, int NU>
double kkt_violation(const LtvQp<NX, NU>& qp, const LtvQpSolution<NX, NU>& s) {
  const int H = qp.H;
  double worst = 0.0;
  auto upd = [&](double v, double scale) { worst = std::max(worst, std::abs(v) / scale); };
  auto neg = [&](double v) { worst = std::max(worst, -v); };  // v must be >= 0
  for (int i = 0; i < H; ++i) {
    const auto r = qp.A[i] * s.x[i] + qp.B[i] * s.u[i] + qp.c[i] - s.x[i + 1];
    upd(r.cwiseAbs().maxCoeff(), 1.0);
  }
  upd((s.x[0] - qp.x0).cwiseAbs().maxCoeff(), 1.0);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < NU; ++j) {
      const double u = s.u[i][j];
      const double du = u - (i == 0 ? qp.u_prev[j] : s.u[i - 1][j]);
      struct Side {
        double g;  // >= 0 when feasible
        double lam;
        bool on;
      };
      const Side sides[4] = {
          {u - qp.umin[i][j], s.lam_umin[i][j], Qp::is_bound(qp.umin[i][j])},
          {qp.umax[i][j] - u, s.lam_umax[i][j], Qp::is_bound(qp.umax[i][j])},
          {du - qp.dumin[i][j], s.lam_dumin[i][j], Qp::is_bound(qp.dumin[i][j])},
          {qp.dumax[i][j] - du, s.lam_dumax[i][j], Qp::is_bound(qp.dumax[i][j])}};
      for (const Side& sd : sides) {
        if (!sd.on) {
          upd(sd.lam, 1.0);
          continue;
        }
        neg(sd.g);
        neg(sd.lam);
        upd(sd.g * sd.lam, 1.0);
      }
      // Stationarity in u_i.
      double st = 2.0 * qp.R[i][j] * u + qp.r[i][j] + qp.B[i].col(j).dot(s.pi[i + 1]) -
                  s.lam_umin[i][j] + s.lam_umax[i][j] - s.lam_dumin[i][j] + s.lam_dumax[i][j];
      if (i + 1 < H) st += s.lam_dumin[i + 1][j] - s.lam_dumax[i + 1][j];
      upd(st, 1.0 + std::max({std::abs(s.lam_umin[i][j]), std::abs(s.lam_umax[i][j]),
                              std::abs(s.lam_dumin[i][j]), std::abs(s.lam_dumax[i][j]),
                              s.pi[i + 1].cwiseAbs().maxCoeff()}));
    }
  for (int i = 1; i <= H; ++i)
    for (int j = 0; j < NX; ++j) {
      const double x = s.x[i][j], e = s.e[i][j];
      const bool lo = Qp::is_bound(qp.xmin[i][j]), hi = Qp::is_bound(qp.xmax[i][j]);
      if (!lo) upd(s.lam_xmin[i][j], 1.0);
      if (!hi) upd(s.lam_xmax[i][j], 1.0);
      if (!lo && !hi) {
        upd(e, 1.0);
        upd(s.lam_e[i][j], 1.0);
      }
      if (lo) {
        neg(x - qp.xmin[i][j] + e);
        neg(s.lam_xmin[i][j]);
        upd((x - qp.xmin[i][j] + e) * s.lam_xmin[i][j], 1.0);
      }
      if (hi) {
        neg(qp.xmax[i][j] - x + e);
        neg(s.lam_xmax[i][j]);
        upd((qp.xmax[i][j] - x + e) * s.lam_xmax[i][j], 1.0);
      }
      if (lo || hi) {
        neg(e);
        neg(s.lam_e[i][j]);
        upd(e * s.lam_e[i][j], 1.0);
        const double ste =
            2.0 * qp.S[i][j] * e + qp.s[i][j] - s.lam_xmin[i][j] - s.lam_xmax[i][j] - s.lam_e[i][j];
        upd(ste, 1.0 + std::max({2.0 * qp.S[i][j] * std::abs(e), s.lam_xmin[i][j], s.lam_xmax[i][j],
                                 s.lam_e[i][j]}));
      }
      double stx =
          2.0 * qp.Q[i][j] * x + qp.q[i][j] - s.pi[i][j] - s.lam_xmin[i][j] + s.lam_xmax[i][j];
      if (i < H) stx += qp.A[i].col(j).dot(s.pi[i + 1]);
      upd(stx, 1.0 + std::max({std::abs(s.pi[i][j]), s.lam_xmin[i][j], s.lam_xmax[i][j]}));
    }
  return worst;
}

struct Outcome {
  QpStats stats;
  double max_diff = 0.0;
  double kkt = 0.0;
};

double max_abs_diff(const Sol& s, const testing::DenseReferenceResult<2, 1>& ref, int H) {
  double d = 0.0;
  for (int i = 0; i <= H; ++i) {
    d = std::max(d, (s.x[i] - ref.x[i]).cwiseAbs().maxCoeff());
    if (i < H) d = std::max(d, (s.u[i] - ref.u[i]).cwiseAbs().maxCoeff());
    if (i >= 1) d = std::max(d, (s.e[i] - ref.e[i]).cwiseAbs().maxCoeff());
  }
  return d;
}

// Agreement to 1e-6 needs a small barrier parameter: at a weakly inactive bound the
// interior point's error in u is about mu / (t * curvature), and the kite's input
// curvature is only 2 R = 1e-2. The defaults (1e-8) are for the control loop.
IpmSettings tight_settings() {
  IpmSettings st;
  st.tol_primal = 1e-11;
  st.tol_dual = 1e-11;
  st.tol_gap = 1e-14;
  st.max_iterations = 80;
  return st;
}

TEST(RiccatiIpm, StatusNames) {
  EXPECT_STREQ(to_string(QpStatus::kSolved), "solved");
  EXPECT_STREQ(to_string(QpStatus::kMaxIterations), "max_iterations");
  EXPECT_STREQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(to_string(QpStatus::kNumericalError), "numerical_error");
  EXPECT_STREQ(to_string(QpStatus::kInvalidInput), "invalid_input");
}

TEST(RiccatiIpm, SettingsValidate) {
  EXPECT_EQ(IpmSettings().validate(), "");
  IpmSettings s;
  s.max_iterations = 0;
  EXPECT_NE(s.validate().find("max_iterations"), std::string::npos);
  for (const double v : {-0.1, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    s = IpmSettings();
    s.warm_min_step = v;
    EXPECT_NE(s.validate().find("warm_min_step"), std::string::npos) << v;
  }
  s = IpmSettings();
  s.tol_gap = -1.0;
  EXPECT_NE(s.validate().find("tol_gap"), std::string::npos);
  Solver bad(kH, s);
  std::mt19937_64 rng(1);
  const Qp qp = testing::make_kite_instance(rng, InstanceKind::kKite, kH);
  Sol sol(kH);
  const QpStats st = bad.solve(qp, &sol);
  EXPECT_EQ(st.status, QpStatus::kInvalidInput);
  EXPECT_NE(std::string(st.message).find("tol_gap"), std::string::npos);
}

// The main agreement test: 1020 instances over all kinds.
TEST(RiccatiIpm, AgreesWithDenseReferenceAndSatisfiesKkt) {
  std::mt19937_64 rng(20261214);
  Solver solver(kH, tight_settings());
  Sol sol(kH);
  const InstanceKind kinds[] = {InstanceKind::kKite,          InstanceKind::kTightInputs,
                                InstanceKind::kTightRates,    InstanceKind::kViolatedSoft,
                                InstanceKind::kPartialBounds, InstanceKind::kGeneric};
  int n = 0, n_near = 0, n_unpolished = 0, n_outliers = 0, n_pos_slack = 0, n_active_u = 0,
      n_active_du = 0, n_off = 0;
  double worst_diff = 0.0, worst_kkt = 0.0, strict_diff = 0.0, strict_kkt = 0.0;
  for (int rep = 0; rep < 170; ++rep)
    for (InstanceKind kind : kinds) {
      const Qp qp = testing::make_kite_instance(rng, kind, kH);
      const QpStats st = solver.solve(qp, &sol);
      // At these extreme tolerances a few stress instances stop early on the solver's
      // divergence safeguard; they must still be accurate to the defaults' level.
      const bool near = st.status != QpStatus::kSolved && st.status != QpStatus::kInvalidInput &&
                        st.status != QpStatus::kInfeasible && st.primal_residual <= 1e-10 &&
                        st.duality_gap <= 1e-11;
      n_near += near;
      ASSERT_TRUE(st.status == QpStatus::kSolved || near)
          << testing::to_string(kind) << " rep " << rep << " " << st.message << " it "
          << st.iterations << " rp " << st.primal_residual << " rd " << st.dual_residual << " gap "
          << st.duality_gap;
      const auto ref = testing::dense_reference_solve(qp);
      ASSERT_TRUE(ref.converged) << testing::to_string(kind) << " rep " << rep;
      const double d = max_abs_diff(sol, ref, kH);
      const double k = kkt_violation(qp, sol);
      // The reference is exact when its active-set polish succeeded; otherwise it is an
      // interior-point answer itself (mu ~ 1e-14) and only good to about 1e-5; the same
      // holds for our own answer when the safeguard stopped it early ("near").
      n_unpolished += !ref.polished;
      // A handful of badly scaled stress instances (S up to 1e6, unbounded inputs of
      // size 10) end at 1e-6..1e-5: counted and bounded below.
      const bool strict = ref.polished && !near;
      n_outliers += strict && d > 1e-6;
      EXPECT_LE(d, 1e-5) << testing::to_string(kind) << " rep " << rep;
      EXPECT_LE(k, 1e-6) << testing::to_string(kind) << " rep " << rep;
      EXPECT_NEAR(st.objective, ref.objective, 1e-7 * (1.0 + std::abs(ref.objective)));
      worst_diff = std::max(worst_diff, d);
      worst_kkt = std::max(worst_kkt, k);
      if (strict) {
        strict_diff = std::max(strict_diff, d);
        strict_kkt = std::max(strict_kkt, k);
      }
      // Coverage of the structure the brief asks for.
      bool pos = false, au = false, adu = false, off = false;
      for (int i = 0; i <= kH; ++i) {
        pos |= sol.e[i].maxCoeff() > 1e-4;
        au |= sol.lam_umin[i].maxCoeff() > 1e-6 || sol.lam_umax[i].maxCoeff() > 1e-6;
        adu |= sol.lam_dumin[i].maxCoeff() > 1e-6 || sol.lam_dumax[i].maxCoeff() > 1e-6;
        off |= !Qp::is_bound(qp.umin[i][0]) || !Qp::is_bound(qp.xmax[i][0]);
      }
      n_pos_slack += pos;
      n_active_u += au;
      n_active_du += adu;
      n_off += off;
      ++n;
    }
  EXPECT_EQ(n, 1020);
  EXPECT_LE(n_near, 12);
  EXPECT_LE(n_unpolished, 10);
  EXPECT_LE(n_outliers, 3);
  EXPECT_GT(n_pos_slack, 150);
  EXPECT_GT(n_active_u, 150);
  EXPECT_GT(n_active_du, 300);
  EXPECT_GT(n_off, 150);
  RecordProperty("worst_diff", std::to_string(worst_diff));
  RecordProperty("worst_kkt", std::to_string(worst_kkt));
  std::printf(
      "near-solved (safeguard stop) %d, reference not polished %d, strict cases "
      "above 1e-6: %d\n",
      n_near, n_unpolished, n_outliers);
  std::printf(
      "instances %d: positive slacks %d, active input bounds %d, active rate bounds %d, "
      "with bounds off %d; worst |diff| %.3g, worst KKT %.3g\n",
      n, n_pos_slack, n_active_u, n_active_du, n_off, worst_diff, worst_kkt);
  std::printf("strict cases (solved, reference polished): worst |diff| %.3g, worst KKT %.3g\n",
              strict_diff, strict_kkt);
}

TEST(RiccatiIpm, InvalidInputIsReportedNotCrashed) {
  std::mt19937_64 rng(3);
  const Qp good = testing::make_kite_instance(rng, InstanceKind::kKite, kH);
  Solver solver(kH);
  Sol sol(kH);
  ASSERT_EQ(solver.solve(good, &sol).status, QpStatus::kSolved);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    void (*mutate)(Qp*, double);
  };
  const Case cases[] = {
      {"x0", [](Qp* q, double n) { q->x0[0] = n; }},
      {"u_prev", [](Qp* q, double n) { q->u_prev[0] = n; }},
      {"A", [](Qp* q, double n) { q->A[5](0, 1) = n; }},
      {"B", [](Qp* q, double n) { q->B[7](1) = std::numeric_limits<double>::infinity() + n; }},
      {"c", [](Qp* q, double n) { q->c[2][0] = n; }},
      {"umin", [](Qp* q, double n) { q->umin[3][0] = n; }},
      {"dumax", [](Qp* q, double n) { q->dumax[3][0] = n; }},
      {"xmin", [](Qp* q, double n) { q->xmin[9][1] = n; }},
      {"umin > umax", [](Qp* q, double) { q->umin[4][0] = q->umax[4][0] + 0.1; }},
      {"dumin > dumax", [](Qp* q, double) { q->dumin[4][0] = q->dumax[4][0] + 0.1; }},
      {"xmin > xmax", [](Qp* q, double) { q->xmin[4][0] = q->xmax[4][0] + 0.1; }},
      {"Q", [](Qp* q, double) { q->Q[6][1] = -1.0; }},
      {"R", [](Qp* q, double) { q->R[6][0] = 0.0; }},
      {"S", [](Qp* q, double) { q->S[6][0] = -1e5; }},
      {"q", [](Qp* q, double n) { q->q[6][0] = n; }},
      {"H", [](Qp* q, double) { q->H = kH - 1; }},
      {"arrays", [](Qp* q, double) { q->A.resize(10); }},
  };
  for (const Case& c : cases) {
    Qp bad = good;
    c.mutate(&bad, nan);
    const QpStats st = solver.solve(bad, &sol);
    EXPECT_EQ(st.status, QpStatus::kInvalidInput) << c.what;
    EXPECT_STRNE(st.message, "") << c.what;
  }
  EXPECT_EQ(solver.solve(good, nullptr).status, QpStatus::kInvalidInput);
  Sol short_sol(kH - 3);
  EXPECT_EQ(solver.solve(good, &short_sol).status, QpStatus::kInvalidInput);
  Solver wrong_h(kH + 1);
  EXPECT_EQ(wrong_h.solve(good, &sol).status, QpStatus::kInvalidInput);
  Solver no_h(0);
  EXPECT_EQ(no_h.solve(good, &sol).status, QpStatus::kInvalidInput);
  // Hard bounds that no input sequence can meet: u_prev far outside the box.
  Qp infeasible = good;
  infeasible.u_prev[0] = infeasible.umax[0][0] + 0.5;
  const QpStats st = solver.solve(infeasible, &sol);
  EXPECT_EQ(st.status, QpStatus::kInfeasible);
  EXPECT_EQ(st.stage, 0);
  // The solver still works afterwards.
  EXPECT_EQ(solver.solve(good, &sol).status, QpStatus::kSolved);
}

TEST(RiccatiIpm, SolveDoesNotAllocate) {
  std::mt19937_64 rng(11);
  std::vector<Qp> qps;
  for (int i = 0; i < 60; ++i)
    qps.push_back(testing::make_kite_instance(rng, static_cast<InstanceKind>(i % 6), kH));
  Qp bad = qps[0];
  bad.x0[1] = std::numeric_limits<double>::quiet_NaN();
  IpmSettings ws;
  ws.warm_start = true;
  Solver cold(kH), warm(kH, ws);
  Sol sol(kH);
  cold.solve(qps[0], &sol);  // "after the first call"
  warm.solve(qps[0], &sol);
  g_allocs = 0;
  g_count_allocs = true;
  int solved = 0;
  for (const Qp& qp : qps) {
    solved += cold.solve(qp, &sol).status == QpStatus::kSolved;
    solved += warm.solve(qp, &sol).status == QpStatus::kSolved;
  }
  const QpStats st = cold.solve(bad, &sol);
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_EQ(solved, 120);
  EXPECT_EQ(st.status, QpStatus::kInvalidInput);
  // The counter itself works.
  g_allocs = 0;
  g_count_allocs = true;
  auto* p = new std::vector<double>(100);
  g_count_allocs = false;
  delete p;
  EXPECT_GE(g_allocs.load(), 1);
}

// Iteration counts at the default settings on the kite's own instance families.
TEST(RiccatiIpm, IterationCountsAtDefaults) {
  std::mt19937_64 rng(99);
  Solver solver(kH);
  Sol sol(kH);
  std::vector<int> its;
  std::vector<int> its_stress;
  for (int rep = 0; rep < 150; ++rep)
    for (int k = 0; k < 6; ++k) {
      const Qp qp = testing::make_kite_instance(rng, static_cast<InstanceKind>(k), kH);
      const QpStats st = solver.solve(qp, &sol);
      ASSERT_EQ(st.status, QpStatus::kSolved) << k << " " << rep;
      (k < 4 ? its : its_stress).push_back(st.iterations);
    }
  std::sort(its.begin(), its.end());
  std::sort(its_stress.begin(), its_stress.end());
  const int p50 = stats::percentile_of_sorted(its, 0.5);
  const int p99 = stats::percentile_of_sorted(its, 0.99);
  std::printf("kite families: iterations p50 %d p99 %d max %d; generic/partial: p50 %d max %d\n",
              p50, p99, its.back(), stats::percentile_of_sorted(its_stress, 0.5),
              its_stress.back());
  EXPECT_LE(p50, 15);
  EXPECT_LE(its.back(), 30);
  EXPECT_LE(its_stress.back(), 30);
}

// The safeguard: a run capped at k iterations returns the best of its iterates by the merit
// max(rp / tol_primal, rd / (tol_dual scale), mu / tol_gap), and a cold start makes the same
// iterates in every run. So the merit of the returned point never rises with the cap, and
// where it stays, the returned point is the earlier one, bit for bit (the restore from the
// buffers of the point before the step, or from the saved copy). tol_dual 0.5 keeps the dual
// term (at most 2 rd) below the others, so the merit is known from the stats.
TEST(RiccatiIpm, IterationLimitReturnsTheBestIterate) {
  std::mt19937_64 rng(7);
  IpmSettings s = tight_settings();
  s.tol_dual = 0.5;
  int kept = 0, compared = 0;
  for (int rep = 0; rep < 80; ++rep)
    for (int kind = 0; kind < 6; ++kind) {
      const Qp qp = testing::make_kite_instance(rng, static_cast<InstanceKind>(kind), kH);
      double prev_merit = std::numeric_limits<double>::infinity();
      std::vector<double> prev_u;
      for (int cap = 1; cap <= 40; ++cap) {
        s.max_iterations = cap;
        Solver solver(kH, s);
        Sol sol(kH);
        const QpStats st = solver.solve(qp, &sol);
        if (st.status == QpStatus::kSolved) break;
        ASSERT_EQ(st.status, QpStatus::kMaxIterations) << kind << " " << rep << " " << cap;
        const double merit =
            std::max(st.primal_residual / s.tol_primal, st.duality_gap / s.tol_gap);
        std::vector<double> u;
        for (int i = 0; i < kH; ++i) u.push_back(sol.u[static_cast<std::size_t>(i)][0]);
        if (2.0 * st.dual_residual < merit && prev_u.size() == u.size()) {
          ++compared;
          EXPECT_LE(merit, prev_merit) << kind << " " << rep << " cap " << cap;
          if (merit == prev_merit) {
            EXPECT_EQ(u, prev_u) << kind << " " << rep << " cap " << cap;
            ++kept;
          }
        }
        prev_merit = merit;
        prev_u = u;
      }
    }
  std::printf("capped runs compared %d, of which kept an earlier iterate %d\n", compared, kept);
  EXPECT_GT(compared, 100);
  EXPECT_GT(kept, 0) << "no capped run kept an earlier iterate: the restore was not reached";
}

// Only some bounds finite, and none at all (then it is one Newton step).
TEST(RiccatiIpm, NoBoundsIsOneNewtonStep) {
  std::mt19937_64 rng(5);
  Qp qp = testing::make_kite_instance(rng, InstanceKind::kGeneric, kH);
  for (int i = 0; i <= kH; ++i) {
    qp.umin[i].setConstant(-Qp::kInf);
    qp.umax[i].setConstant(Qp::kInf);
    qp.dumin[i].setConstant(-std::numeric_limits<double>::infinity());
    qp.dumax[i].setConstant(std::numeric_limits<double>::infinity());
    qp.xmin[i].setConstant(-Qp::kInf);
    qp.xmax[i].setConstant(Qp::kInf);
  }
  Solver solver(kH, tight_settings());
  Sol sol(kH);
  const QpStats st = solver.solve(qp, &sol);
  ASSERT_EQ(st.status, QpStatus::kSolved);
  EXPECT_LE(st.iterations, 1);
  const auto ref = testing::dense_reference_solve(qp);
  EXPECT_LE(max_abs_diff(sol, ref, kH), 1e-9);
  EXPECT_LE(kkt_violation(qp, sol), 1e-9);
}

// The template also works for other sizes (3 states, 2 inputs).
TEST(RiccatiIpm, ThreeStatesTwoInputs) {
  using Qp3 = LtvQp<3, 2>;
  std::mt19937_64 rng(8);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  RiccatiIpm<3, 2> solver(20, tight_settings());
  LtvQpSolution<3, 2> sol(20);
  for (int rep = 0; rep < 50; ++rep) {
    Qp3 qp(20);
    for (int i = 0; i <= 20; ++i) {
      qp.A[i] = Qp3::MatA::Identity() + 0.02 * Qp3::MatA::NullaryExpr([&] { return N(rng); });
      qp.B[i] = 0.02 * Qp3::MatB::NullaryExpr([&] { return N(rng); });
      qp.Q[i] = Qp3::VecX::NullaryExpr([&] { return 0.1 + U(rng); });
      qp.R[i] = Qp3::VecU::NullaryExpr([&] { return 0.01 + 0.1 * U(rng); });
      qp.S[i].setConstant(1e4);
      qp.umin[i].setConstant(-0.5);
      qp.umax[i].setConstant(0.5);
      qp.dumin[i].setConstant(-0.05);
      qp.dumax[i].setConstant(0.05);
      qp.xmin[i].setConstant(-0.2);
      qp.xmax[i].setConstant(0.2);
      if (rep % 2) qp.xmax[i][2] = std::numeric_limits<double>::infinity();
    }
    qp.x0 = 0.3 * Qp3::VecX::NullaryExpr([&] { return N(rng); });
    const QpStats st = solver.solve(qp, &sol);
    ASSERT_EQ(st.status, QpStatus::kSolved) << rep;
    const auto ref = testing::dense_reference_solve(qp);
    ASSERT_TRUE(ref.converged);
    double d = 0.0;
    for (int i = 0; i <= 20; ++i) {
      d = std::max(d, (sol.x[i] - ref.x[i]).cwiseAbs().maxCoeff());
      d = std::max(d, (sol.e[i] - ref.e[i]).cwiseAbs().maxCoeff());
      if (i < 20) d = std::max(d, (sol.u[i] - ref.u[i]).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(d, 1e-6) << rep;
    EXPECT_LE(kkt_violation(qp, sol), 1e-6) << rep;
  }
}

// The MPC's cold start on one complementarity level (init_centred): the same answers as
// the solver's default start on the kite families.
TEST(RiccatiIpm, CentredColdStartGivesTheSameSolution) {
  std::mt19937_64 rng(33);
  IpmSettings sc;
  sc.init_centred = true;
  sc.init_dual = 0.01;
  sc.init_slack = 0.03;
  Solver plain(kH), centred(kH, sc);
  Sol sp(kH), sq(kH);
  long it_plain = 0, it_centred = 0;
  const int n = 200;
  for (int rep = 0; rep < n; ++rep) {
    const Qp qp = testing::make_kite_instance(rng, static_cast<InstanceKind>(rep % 4), kH);
    const QpStats a = plain.solve(qp, &sp);
    const QpStats b = centred.solve(qp, &sq);
    ASSERT_EQ(a.status, QpStatus::kSolved) << rep;
    ASSERT_EQ(b.status, QpStatus::kSolved) << rep;
    EXPECT_NEAR(a.objective, b.objective, 1e-6 * (1.0 + std::abs(a.objective))) << rep;
    EXPECT_NEAR(sp.u[0][0], sq.u[0][0], 1e-3) << rep;
    EXPECT_LE(kkt_violation(qp, sq), 1e-6) << rep;
    it_plain += a.iterations;
    it_centred += b.iterations;
  }
  std::printf("cold start: mean iterations default %.2f, centred (MPC) %.2f over %d instances\n",
              static_cast<double>(it_plain) / n, static_cast<double>(it_centred) / n, n);
}

// The next MPC cycle along the same data: u_0 of the solution s applied, one stage on.
void next_cycle(Qp* qp, const Sol& s) {
  const Qp::VecX x1 = s.x[1];
  testing::shift_instance(qp);
  qp->x0 = x1;
  qp->u_prev = s.u[0];
}

// A warm-started solve `st`, `sol` of the cycle's qp gives the cold start's answer.
void expect_cold_answer(const Qp& qp, const QpStats& cold, const Sol& cold_sol, const QpStats& st,
                        const Sol& sol) {
  ASSERT_EQ(st.status, QpStatus::kSolved);
  EXPECT_NEAR(cold.objective, st.objective, 1e-6 * (1.0 + std::abs(cold.objective)));
  EXPECT_NEAR(cold_sol.u[0][0], sol.u[0][0], 1e-3);
  EXPECT_LE(kkt_violation(qp, sol), 1e-6);
}

// Warm start from the shifted previous iterate: same answers as a cold start; the
// iteration counts of both are printed (docs/qp-solver.md quotes them).
TEST(RiccatiIpm, WarmStartGivesTheSameSolution) {
  std::mt19937_64 rng(21);
  IpmSettings ws;
  ws.warm_start = true;
  // The MPC's warm start: one complementarity level instead of floors only.
  IpmSettings wc = ws;
  wc.warm_mu = 1e-5;
  wc.warm_floor = 3e-3;
  Solver cold(kH), warm(kH, ws), warm_c(kH, wc);
  Sol sc(kH), sw(kH), swc(kH);
  long it_cold = 0, it_warm = 0, it_warm_c = 0, n = 0;
  for (int seq = 0; seq < 20; ++seq) {
    Qp qp = testing::make_kite_instance(rng, static_cast<InstanceKind>(seq % 4), kH);
    warm.reset_warm_start();
    warm_c.reset_warm_start();
    for (int step = 0; step < 10; ++step) {
      const QpStats a = cold.solve(qp, &sc);
      const QpStats b = warm.solve(qp, &sw);
      const QpStats c = warm_c.solve(qp, &swc);
      ASSERT_EQ(a.status, QpStatus::kSolved);
      ASSERT_NO_FATAL_FAILURE(expect_cold_answer(qp, a, sc, b, sw));
      ASSERT_NO_FATAL_FAILURE(expect_cold_answer(qp, a, sc, c, swc));
      if (step > 0) {
        it_cold += a.iterations;
        it_warm += b.iterations;
        it_warm_c += c.iterations;
        ++n;
      }
      next_cycle(&qp, sc);
    }
  }
  std::printf(
      "warm start: mean iterations cold %.2f, warm %.2f, warm with warm_mu 1e-5 %.2f over %ld "
      "shifted solves\n",
      static_cast<double>(it_cold) / n, static_cast<double>(it_warm) / n,
      static_cast<double>(it_warm_c) / n, n);
}

// A warm start on a small complementarity level (warm_mu 1e-5, the MPC's) after a jump of
// the state (a gust: the shifted plan now violates bounds whose multipliers are tiny)
// creeps at short steps; warm_min_step ends such an attempt after a few iterations and
// the same call restarts cold. Same answers as a cold start either way, and fewer
// iterations with the stall test, on the jump cycles and over all cycles (a smooth cycle
// of these tight test families can also stall and then costs a cold start).
TEST(RiccatiIpm, StalledWarmStartFallsBackEarly) {
  std::mt19937_64 rng(33);
  IpmSettings creep;
  creep.warm_start = true;
  creep.warm_mu = 1e-5;
  creep.warm_floor = 3e-3;
  IpmSettings stall = creep;
  stall.warm_min_step = 0.05;
  Solver cold(kH), warm_creep(kH, creep), warm_stall(kH, stall);
  Sol sc(kH), s1(kH), s2(kH);
  long jump_creep = 0, jump_stall = 0, smooth_creep = 0, smooth_stall = 0, jumps = 0;
  for (int seq = 0; seq < 24; ++seq) {
    Qp qp = testing::make_kite_instance(rng, static_cast<InstanceKind>(seq % 4), kH);
    warm_creep.reset_warm_start();
    warm_stall.reset_warm_start();
    for (int step = 0; step < 8; ++step) {
      const bool jump = step == 4;
      const QpStats a = cold.solve(qp, &sc);
      const QpStats b = warm_creep.solve(qp, &s1);
      const QpStats c = warm_stall.solve(qp, &s2);
      ASSERT_EQ(a.status, QpStatus::kSolved);
      ASSERT_EQ(b.status, QpStatus::kSolved);
      ASSERT_NO_FATAL_FAILURE(expect_cold_answer(qp, a, sc, c, s2));
      if (jump) {
        jump_creep += b.iterations;
        jump_stall += c.iterations;
        ++jumps;
      } else if (step > 0) {
        smooth_creep += b.iterations;
        smooth_stall += c.iterations;
      }
      next_cycle(&qp, sc);
      // The cycle after next starts from a state pushed off the plan.
      if (step == 3) qp.x0 += Qp::VecX(0.12, -0.2);
    }
  }
  std::printf(
      "jump cycles (%ld): mean iterations warm_mu 1e-5 %.2f, with warm_min_step 0.05 %.2f; "
      "smooth cycles %.2f / %.2f\n",
      jumps, static_cast<double>(jump_creep) / jumps, static_cast<double>(jump_stall) / jumps,
      static_cast<double>(smooth_creep) / (jumps * 6),
      static_cast<double>(smooth_stall) / (jumps * 6));
  EXPECT_LT(jump_stall, jump_creep);
  EXPECT_LT(jump_stall + smooth_stall, jump_creep + smooth_creep);
}

}  // namespace
}  // namespace kite::qp
