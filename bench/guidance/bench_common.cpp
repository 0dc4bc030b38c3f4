#include "bench_common.hpp"

#include "planner/figure_eight.hpp"

#include <algorithm>
#include <cmath>

namespace kite::bench {

BenchSetup make_setup() {
  BenchSetup s;
  s.params = model::ModelParams{-2.0, 0.6, 25.0, 150.0};
  s.settings = mpc::MpcSettings();
  s.settings.l_r = 0.99;
  planner::PlannerSettings ps;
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
