#include "bench_common.hpp"

#include "planner/figure_eight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace kite::bench {

Interference probe_interference(double seconds) {
  using Clock = std::chrono::steady_clock;
  Interference r;
  const auto t0 = Clock::now();
  const auto end = t0 + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, seconds)));
  std::vector<double> gaps;
  gaps.reserve(1 << 16);
  double lost = 0.0;
  auto prev = t0;
  for (;;) {
    const auto t = Clock::now();
    const double d = std::chrono::duration<double, std::micro>(t - prev).count();
    prev = t;
    if (d > 2.0) {
      lost += d;
      if (gaps.size() < gaps.capacity()) gaps.push_back(d);
    }
    if (t >= end) break;
  }
  r.seconds = std::chrono::duration<double>(prev - t0).count();
  if (r.seconds <= 0.0) return r;
  r.gaps_per_s = static_cast<double>(gaps.size()) / r.seconds;
  r.lost_fraction = lost / (1e6 * r.seconds);
  std::sort(gaps.begin(), gaps.end());
  r.gap_p50_us = stats::percentile_of_sorted(gaps, 0.5);
  r.gap_p90_us = stats::percentile_of_sorted(gaps, 0.9);
  r.gap_max_us = stats::percentile_of_sorted(gaps, 1.0);
  return r;
}

CostModel fit_cost_model(const std::vector<double>& iterations, const std::vector<double>& us,
                         std::size_t min_count) {
  std::map<int, std::vector<double>> by;
  const std::size_t n = std::min(iterations.size(), us.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(iterations[k]) && std::isfinite(us[k])) {
      by[static_cast<int>(iterations[k])].push_back(us[k]);
    }
  }
  std::vector<double> xs, ys;
  for (auto& [it, v] : by) {
    if (v.size() < std::max<std::size_t>(min_count, 1)) continue;
    xs.push_back(it);
    ys.push_back(stats::percentile_in_place(v.begin(), v.end(), 0.5));
  }
  CostModel m;
  if (xs.size() < 2) return m;
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    mx += xs[k];
    my += ys[k];
  }
  mx /= static_cast<double>(xs.size());
  my /= static_cast<double>(xs.size());
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    sxy += (xs[k] - mx) * (ys[k] - my);
    sxx += (xs[k] - mx) * (xs[k] - mx);
  }
  m.us_per_iteration = sxy / sxx;
  m.us_fixed = my - m.us_per_iteration * mx;
  m.points = static_cast<int>(xs.size());
  return m;
}

BenchSetup make_setup() {
  BenchSetup s;
  s.params = model::ModelParams{-2.0, 0.6, 25.0, 150.0};
  s.settings = mpc::MpcSettings();
  s.settings.l_r = 0.99;
  // The workload of the figures in docs/qp-solver.md: the soft bounds and the crossing
  // elevation the struct defaults had before they became the shipped config's
  // (mpc 0.2/+-1.4, planner theta_c 0.5, theta_min 0.2).
  s.settings.theta_min = 0.1;
  s.settings.phi_min = -1.2;
  s.settings.phi_max = 1.2;
  planner::PlannerSettings ps;
  ps.theta_c = 0.45;
  ps.theta_min = 0.1;
  ps.ts = s.settings.ts;
  ps.l_m = s.settings.l_m;
  const planner::PlanResult r = planner::plan(ps, s.params, s.settings.l_r);
  if (!r.ok) {
    s.error = "planner: " + r.error;
    return s;
  }
  s.path = r.path;
  return s;
}

std::string configure_mpc(mpc::PathFollowingMpc* mpc, const BenchSetup& setup) {
  std::string e = mpc->configure(setup.settings, mpc::kMaxDelaySteps);
  if (e.empty()) e = mpc->set_params(setup.params);
  if (e.empty()) e = mpc->set_reference(setup.path, 1);
  return e;
}

model::Vec2 Sampler::start_segment(mpc::PathFollowingMpc* mpc) {
  const planner::ReferencePath& path = setup_.path;
  const int n = path.size();
  const int d = mpc->delay_steps();
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int j = pick(rng_);
  const model::Vec2& a = path.xi[static_cast<std::size_t>(j)];
  const model::Vec2& b = path.xi[static_cast<std::size_t>(path.wrap(j + 1))];
  const double c = std::cos(a(0));
  const model::Vec2 t(b(0) - a(0), c * (b(1) - a(1)));
  const model::Vec2 nrm = model::Vec2(-t(1), t(0)).normalized();
  const double off = 0.08 * uni(rng_);
  model::Vec2 xi = a + off * model::Vec2(nrm(0), nrm(1) / c);
  plant_delay_.assign(static_cast<std::size_t>(std::max(d, 1)), 0.0);
  std::vector<double> hist(static_cast<std::size_t>(std::max(d, 1)));
  const double dg = 0.3 * uni(rng_);
  for (int m = 0; m < static_cast<int>(hist.size()); ++m) {
    const double g = path.gamma[static_cast<std::size_t>(path.wrap(j + m))] + dg;
    hist[static_cast<std::size_t>(m)] = std::clamp(g, -setup_.settings.l_m, setup_.settings.l_m);
    plant_delay_[static_cast<std::size_t>(m)] = hist[static_cast<std::size_t>(m)];
  }
  head_ = 0;
  mpc->set_history(hist.data(), static_cast<int>(hist.size()));
  return xi;
}

model::Vec2 Sampler::advance(const model::Vec2& xi, double gamma_cmd) {
  std::normal_distribution<double> noise(0.0, 0.02);
  const double applied = plant_delay_[static_cast<std::size_t>(head_)] + noise(rng_);
  plant_delay_[static_cast<std::size_t>(head_)] = gamma_cmd;
  head_ = (head_ + 1) % static_cast<int>(plant_delay_.size());
  return model::f_d(xi, applied, setup_.params, setup_.settings.ts);
}

}  // namespace kite::bench
