#include "output.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace kite::fly {

nlohmann::json summary_json(const Summary& s) {
  nlohmann::json j;
  j["duration_s"] = s.duration_s;
  j["wall_s"] = s.wall_s;
  j["realtime_factor"] = s.realtime_factor;
  j["cpu_s"] = s.cpu_s;
  j["realtime_factor_cpu"] = s.realtime_factor_cpu;
  j["path_error_rms_rad"] = s.path_error_rms_rad;
  j["path_error_max_rad"] = s.path_error_max_rad;
  j["path_error_rms_m"] = s.path_error_rms_m;
  j["min_elevation_rad"] = s.min_elevation_rad;
  j["min_elevation_t_s"] = s.min_elevation_t_s;
  j["state_bound_violation_fraction"] = s.state_bound_violation_fraction;
  j["max_cmd_rate_over_lr"] = s.max_cmd_rate_over_lr;
  j["max_abs_gamma_cmd"] = s.max_abs_gamma_cmd;
  j["K_error_rel_rms"] = s.K_error_rel_rms;
  j["td_error_rel_rms"] = s.td_error_rel_rms;
  j["td_error_rel_rms_vs_fit"] = s.td_error_rel_rms_vs_fit;
  j["qp_iterations_max"] = s.qp_iterations_max;
  j["qp_time_us_p99"] = s.qp_time_us_p99;
  j["qp_time_us_max"] = s.qp_time_us_max;
  j["crashed"] = s.crashed;
  j["identifications_accepted"] = s.identifications_accepted;
  j["identifications_rejected"] = s.identifications_rejected;
  j["first_identification_s"] = s.first_identification_s;
  j["path_updates"] = s.path_updates;
  j["azimuth_crossings_pos"] = s.azimuth_crossings_pos;
  j["azimuth_crossings_neg"] = s.azimuth_crossings_neg;
  j["fallback_cycles"] = s.fallback_cycles;
  j["fault_cycles"] = s.fault_cycles;
  j["ground_protect_cycles"] = s.ground_protect_cycles;
  j["solver_failures"] = s.solver_failures;
  j["r_start_m"] = s.r_start_m;
  j["r_end_m"] = s.r_end_m;
  j["l_r_min"] = s.l_r_min;
  j["l_r_max"] = s.l_r_max;
  j["mean_K_eff"] = s.mean_K_eff;
  j["mean_t_d_eff"] = s.mean_t_d_eff;
  j["cycles"] = s.cycles;
  return j;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) return "cannot write " + path;
  f << text;
  return f ? "" : "cannot write " + path;
}

namespace {

// timeseries.csv is ~30 000 rows of 29 numbers: formatted with std::to_chars into one buffer
// written in large blocks (printf's locale-aware formatting per field was ~8 % of a run).
class CsvWriter {
 public:
  explicit CsvWriter(std::FILE* fp) : fp_(fp) { buf_.resize(kBlock + kRowMax); }
  CsvWriter& fixed(double v, int precision) {
    sep();
    const auto r = std::to_chars(buf_.data() + n_, buf_.data() + buf_.size(), v,
                                 std::chars_format::fixed, precision);
    n_ = static_cast<std::size_t>(r.ptr - buf_.data());
    return *this;
  }
  template <typename Int>
  CsvWriter& integer(Int v) {
    sep();
    const auto r = std::to_chars(buf_.data() + n_, buf_.data() + buf_.size(), v);
    n_ = static_cast<std::size_t>(r.ptr - buf_.data());
    return *this;
  }
  void text(const char* s) {
    flush();
    ok_ = ok_ && std::fputs(s, fp_) >= 0;
  }
  void end_row() {
    buf_[n_++] = '\n';
    first_ = true;
    if (n_ >= kBlock) flush();
  }
  // Writes the rest and closes the file; false on any write error.
  bool close() {
    flush();
    ok_ = std::fclose(fp_) == 0 && ok_;
    return ok_;
  }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  // One row never exceeds this: 29 fields of at most ~330 characters (%.6f of 1e308).
  static constexpr std::size_t kRowMax = 16384;
  void sep() {
    if (!first_) buf_[n_++] = ',';
    first_ = false;
  }
  void flush() {
    if (n_ > 0) ok_ = ok_ && std::fwrite(buf_.data(), 1, n_, fp_) == n_;
    n_ = 0;
  }
  std::FILE* fp_;
  std::vector<char> buf_;
  std::size_t n_ = 0;
  bool first_ = true;
  bool ok_ = true;
};

nlohmann::json points(const std::vector<model::Vec2>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& x : v) a.push_back({x(0), x(1)});
  return a;
}

}  // namespace

std::string write_outputs(const Flight& f, const config::SystemConfig& c, Ablation a,
                          const std::string& dir) {
  Flight& mf = const_cast<Flight&>(f);
  nlohmann::json j = summary_json(mf.summary());
  j["ablation"] = to_string(a);
  j["seed"] = c.sim.seed;
  j["wall_clock_keys"] = nlohmann::json::array();
  for (const char* k : kWallClockKeys) j["wall_clock_keys"].push_back(k);
  std::string e = write_text(dir + "/summary.json", j.dump(2) + "\n");
  if (!e.empty()) return e;

  if (!f.records().empty()) {
    std::FILE* fp = std::fopen((dir + "/timeseries.csv").c_str(), "w");
    if (fp == nullptr) return "cannot write " + dir + "/timeseries.csv";
    CsvWriter w(fp);
    w.text(
        "t,meas_theta,meas_phi,meas_r,est_theta,est_phi,est_gamma,true_theta,true_phi,"
        "true_r,true_gamma,gamma_cmd,gamma_hat,delta,mode,ref_theta,ref_phi,"
        "path_error_rad,l_r,C0,K,t_d,v,r,K_eff_true,t_d_eff_true,qp_iterations,"
        "qp_time_us,path_id\n");
    // The same digits as printf "%.Nf" (both round the exact binary value correctly).
    for (const CycleRecord& r : f.records()) {
      w.fixed(r.t, 2).fixed(r.meas_theta, 6).fixed(r.meas_phi, 6).fixed(r.meas_r, 4);
      w.fixed(r.est_theta, 6).fixed(r.est_phi, 6).fixed(r.est_gamma, 6);
      w.fixed(r.true_theta, 6).fixed(r.true_phi, 6).fixed(r.true_r, 4).fixed(r.true_gamma, 6);
      w.fixed(r.gamma_cmd, 6).fixed(r.gamma_hat, 6).fixed(r.delta, 5).integer(r.mode);
      w.fixed(r.ref_theta, 6).fixed(r.ref_phi, 6).fixed(r.path_error_rad, 6);
      w.fixed(r.l_r, 5).fixed(r.c0, 5).fixed(r.K, 5).fixed(r.t_d, 4).fixed(r.v, 3).fixed(r.r, 3);
      w.fixed(r.K_eff, 5).fixed(r.t_d_eff, 4).integer(r.qp_iterations).fixed(r.qp_time_us, 1);
      w.integer(r.path_id).end_row();
    }
    const bool ok = w.close();
    if (!ok) return "cannot write " + dir + "/timeseries.csv";
    // The guidance's delay prediction per cycle (the path-error budget of issue 15, item 3:
    // bench/envelope/path_error_budget.py); beside timeseries.csv, whose columns the monitor
    // shares.
    std::FILE* fq = std::fopen((dir + "/prediction.csv").c_str(), "w");
    if (fq == nullptr) return "cannot write " + dir + "/prediction.csv";
    bool qok = std::fputs("t,pred_theta,pred_phi,delay_steps,ref_distance\n", fq) >= 0;
    for (const CycleRecord& r : f.records()) {
      qok = qok && std::fprintf(fq, "%.2f,%.6f,%.6f,%d,%.6f\n", r.t, r.pred_theta, r.pred_phi,
                                r.delay_steps, r.ref_distance) > 0;
    }
    qok = std::fclose(fq) == 0 && qok;
    if (!qok) return "cannot write " + dir + "/prediction.csv";
  }

  nlohmann::json snaps = nlohmann::json::array();
  for (const Snapshot& s : f.snapshots()) {
    nlohmann::json o;
    o["t"] = s.t;
    o["xi_true"] = {s.xi_true(0), s.xi_true(1)};
    o["xi_est"] = {s.xi_est(0), s.xi_est(1)};
    o["delay_prediction"] = points(s.delay_prediction);
    o["mpc_prediction"] = points(s.mpc_prediction);
    o["reference"] = points(s.reference);
    o["plan"] = s.plan;
    o["plan_rate"] = s.plan_rate;
    o["l_r"] = s.l_r;
    o["t_d"] = s.t_d;
    o["delay_steps"] = s.delay_steps;
    o["ts"] = c.timing.ts_s;
    snaps.push_back(o);
  }
  if (!(e = write_text(dir + "/snapshots.json", snaps.dump(1) + "\n")).empty()) return e;

  std::ostringstream p;
  p << "path_id,t_start,omega,l_r,C0,K,t_d,v,r,i,theta,phi\n";
  for (const PathRecord& r : f.paths()) {
    const std::size_t step = r.xi.size() > 400 ? r.xi.size() / 400 : 1;
    for (std::size_t i = 0; i <= r.xi.size(); i += step) {
      const auto& x = r.xi[i % r.xi.size()];  // closes the loop for plotting
      p << r.path_id << ',' << r.t << ',' << r.omega << ',' << r.l_r << ',' << r.c0 << ','
        << r.params.K << ',' << r.params.t_d << ',' << r.params.v << ',' << r.params.r << ',' << i
        << ',' << x(0) << ',' << x(1) << '\n';
    }
  }
  if (!(e = write_text(dir + "/paths.csv", p.str())).empty()) return e;

  std::ostringstream id;
  id << "t,accepted,K,t_d,v,r,K_true,t_d_true,r2,sharpness,fit_K,fit_t_d,reason\n";
  for (const IdentRecord& r : f.identifications()) {
    id << r.t << ',' << (r.accepted ? 1 : 0) << ',' << r.K << ',' << r.t_d << ',' << r.v << ','
       << r.r << ',' << r.K_true << ',' << r.t_d_true << ',' << r.r2 << ',' << r.sharpness << ','
       << r.fit_K << ',' << r.fit_t_d << ',' << r.reason << '\n';
  }
  return write_text(dir + "/identifications.csv", id.str());
}

std::string ablation_table(const std::vector<std::pair<Ablation, Summary>>& rows,
                           const std::string& scenario) {
  std::ostringstream o;
  o << "Ablations of `" << (scenario.empty() ? "config/default.yaml" : scenario) << "`\n\n";
  o << "| metric |";
  for (const auto& r : rows) o << ' ' << describe(r.first) << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) o << "---|";
  o << '\n';
  auto line = [&](const char* name, auto get) {
    o << "| " << name << " |";
    for (const auto& r : rows) o << ' ' << get(r.second) << " |";
    o << '\n';
  };
  auto num = [](double v, int digits) {
    std::ostringstream t;
    t.setf(std::ios::fixed);
    t.precision(digits);
    t << v;
    return t.str();
  };
  line("crashed", [](const Summary& s) { return std::string(s.crashed ? "**yes**" : "no"); });
  line("flown [s]", [&](const Summary& s) { return num(s.duration_s, 1); });
  line("path error rms [rad]", [&](const Summary& s) { return num(s.path_error_rms_rad, 4); });
  line("path error rms [m]", [&](const Summary& s) { return num(s.path_error_rms_m, 2); });
  line("path error max [rad]", [&](const Summary& s) { return num(s.path_error_max_rad, 3); });
  line("min elevation [rad]", [&](const Summary& s) { return num(s.min_elevation_rad, 3); });
  line("state bound violation",
       [&](const Summary& s) { return num(s.state_bound_violation_fraction, 4); });
  line("max cmd rate / l_r", [&](const Summary& s) { return num(s.max_cmd_rate_over_lr, 2); });
  line("max abs gamma_cmd [rad]", [&](const Summary& s) { return num(s.max_abs_gamma_cmd, 2); });
  line("K error rel rms", [&](const Summary& s) { return num(s.K_error_rel_rms, 3); });
  line("t_d error rel rms", [&](const Summary& s) { return num(s.td_error_rel_rms, 3); });
  line("t_d error vs t_d_eff+0.1 s",
       [&](const Summary& s) { return num(s.td_error_rel_rms_vs_fit, 3); });
  line("identifications ok/rejected", [](const Summary& s) {
    return std::to_string(s.identifications_accepted) + "/" +
           std::to_string(s.identifications_rejected);
  });
  line("l_r min..max [rad/s]",
       [&](const Summary& s) { return num(s.l_r_min, 2) + ".." + num(s.l_r_max, 2); });
  line("fallback cycles", [](const Summary& s) { return std::to_string(s.fallback_cycles); });
  line("QP iterations max", [](const Summary& s) { return std::to_string(s.qp_iterations_max); });
  line("realtime factor (wall / CPU)", [&](const Summary& s) {
    return num(s.realtime_factor, 0) + " / " + num(s.realtime_factor_cpu, 0);
  });
  return o.str();
}

}  // namespace kite::fly
