// System tests: the services, the simulator and the monitor as separate processes over
// DDS (deploy/kite-run), inside a network namespace (CTest runs each case through
// tests/netns/run_in_netns.sh). Checks use message stamps and counts, not wall-clock
// timings, except where the requirement itself is a time (recovery within one second).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

const std::string kSrc = KITE_SOURCE_DIR;
const std::string kBin = std::string(KITE_BINARY_DIR) + "/bin";
constexpr double kTs = 0.01;
constexpr uint64_t kMs = 1000000;

std::string out_dir(const std::string& tag) {
  const std::string d = "/tmp/kite_system_" + tag + "_" + std::to_string(getpid());
  std::system(("rm -rf " + d).c_str());
  return d;
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return {};
  return nlohmann::json::parse(f, nullptr, false);
}

// kite-run with the paper scenario; returns its exit code.
int kite_run(const std::string& out, double duration, const std::string& extra) {
  return run(kSrc + "/deploy/kite-run --quiet --bin " + kBin + " --duration " +
             std::to_string(duration) + " --out " + out + " " + extra + " > " + out +
             ".stdout 2>&1");
}

struct Event {
  uint64_t wall_ns = 0;
  std::string kind;
  std::vector<std::string> words;
  uint64_t field(const std::string& key) const {
    for (size_t i = 0; i + 1 < words.size(); ++i) {
      if (words[i] == key) return std::stoull(words[i + 1]);
    }
    return 0;
  }
  double dfield(const std::string& key) const {
    for (size_t i = 0; i + 1 < words.size(); ++i) {
      if (words[i] == key) return std::stod(words[i + 1]);
    }
    return 0.0;
  }
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> ev;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream is(line);
    Event e;
    is >> e.wall_ns >> e.kind;
    std::string w;
    while (is >> w) e.words.push_back(w);
    ev.push_back(e);
  }
  return ev;
}

// First "mode <name>" event after wall time t.
const Event* first_mode_after(const std::vector<Event>& ev, const std::string& mode, uint64_t t) {
  for (const auto& e : ev) {
    if (e.kind == "mode" && !e.words.empty() && e.words[0] == mode && e.wall_ns > t) return &e;
  }
  return nullptr;
}

uint64_t fault_time(const std::string& out, const std::string& action) {
  for (const auto& e : read_events(out + "/faults.log")) {
    if (e.kind == action) return e.wall_ns;
  }
  return 0;
}

void expect_airborne(const nlohmann::json& s) {
  EXPECT_FALSE(s.value("crashed", true));
  EXPECT_GT(s.value("min_elevation_rad", -1.0), 0.0);
}

TEST(System, FullFlight) {
  const std::string out = out_dir("full");
  // With the real-time levers (SCHED_FIFO, affinity; refused levers only warn): without
  // them a loaded 2-core machine delays the loop enough to double the path error.
  ASSERT_EQ(kite_run(out, 30, "--rt"), 0) << "see " << out;
  const auto s = read_json(out + "/summary.json");
  ASSERT_FALSE(s.is_discarded());
  expect_airborne(s);
  // Figure-eights: the azimuth crosses the centre in both directions.
  EXPECT_GE(s["azimuth_crossings"].value("to_negative", 0), 1);
  EXPECT_GE(s["azimuth_crossings"].value("to_positive", 0), 1);
  // Latency figures produced.
  EXPECT_GT(s["latency_us"].value("samples", 0), 2000);
  EXPECT_GT(s["latency_us"].value("p50", 0.0), 0.0);
  EXPECT_GE(s["latency_us"].value("max", 0.0), s["latency_us"].value("p99", 0.0));
  EXPECT_GT(s["cpu_s"].size(), 5U);
  // Path error within twice the in-process kite-fly figure for the same scenario.
  const std::string fly = out + "_fly";
  ASSERT_EQ(
      run(kBin + "/kite-fly --quiet --scenario " + kSrc +
          "/config/scenarios/paper_reelout.yaml --duration 30 --out " + fly + " > /dev/null 2>&1"),
      0);
  const auto f = read_json(fly + "/summary.json");
  const double fly_err = f.value("path_error_rms_rad", -1.0);
  const double dds_err = s.value("path_error_rms_rad", -1.0);
  ASSERT_GT(fly_err, 0.0);
  ASSERT_GT(dds_err, 0.0);
  EXPECT_LE(dds_err, 2.0 * fly_err) << "DDS " << dds_err << " rad vs kite-fly " << fly_err;
  std::printf(
      "path error rms: DDS %.4f rad, kite-fly %.4f rad; latency p50 %.0f p99 %.0f max %.0f us\n",
      dds_err, fly_err, s["latency_us"].value("p50", 0.0), s["latency_us"].value("p99", 0.0),
      s["latency_us"].value("max", 0.0));
}

TEST(System, GuidanceKilled) {
  const std::string out = out_dir("guidance");
  // With the real-time levers, as the deployment runs: without them a loaded 2-core machine
  // delivers the odd state more than one deadline late, which rightly gives a FAULT cycle
  // that is not caused by the guidance outage under test.
  ASSERT_EQ(kite_run(out, 24, "--rt --fault mpc_guidance:12:15"), 0) << "see " << out;
  const auto s = read_json(out + "/summary.json");
  expect_airborne(s);
  const uint64_t kill = fault_time(out, "kill");
  const uint64_t restart = fault_time(out, "restart");
  ASSERT_GT(kill, 0U);
  ASSERT_GT(restart, kill);
  const auto ev = read_events(out + "/events.log");
  const Event* fb = first_mode_after(ev, "FALLBACK", kill);
  ASSERT_NE(fb, nullptr) << "no FALLBACK after the kill";
  // Within one deadline period: the first cycle whose command is older than the deadline
  // (stamps: command age of two periods at most).
  EXPECT_LE(fb->field("stamp") - fb->field("cmd_stamp"),
            static_cast<uint64_t>(2 * kTs * 1e9) + kMs);
  EXPECT_LT(fb->wall_ns, restart);
  // Guidance loss alone never means FAULT (the state is still there). After the restart a
  // single late state on a loaded machine may give one FAULT cycle: not checked there.
  const Event* fault = first_mode_after(ev, "FAULT", kill);
  EXPECT_TRUE(fault == nullptr || fault->wall_ns > restart) << "guidance loss must not cause FAULT";
  // Normal operation within one second of the restart.
  const Event* normal = first_mode_after(ev, "NORMAL", restart);
  ASSERT_NE(normal, nullptr) << "no NORMAL after the restart";
  EXPECT_LT(normal->wall_ns - restart, 1000 * kMs);
  std::printf(
      "FALLBACK %.1f ms after the last command (stamps); NORMAL %.0f ms after the restart\n",
      static_cast<double>(fb->field("stamp") - fb->field("cmd_stamp")) * 1e-6,
      static_cast<double>(normal->wall_ns - restart) * 1e-6);
}

TEST(System, EstimatorKilled) {
  const std::string out = out_dir("estimator");
  // A 1 s outage plus the restart (process start and DDS discovery about 0.4 s, filter
  // convergence 0.5 s). The tracking loop's ladder (services/tracking_loop/README.md): the
  // missing state is bridged by prediction, then FALLBACK on the prediction towards the
  // zenith; FAULT only after cascade.state_fault_s (3 s), so not here. The kite is never
  // left unsteered (before the ladder: FAULT within one deadline, neutral steering).
  ASSERT_EQ(kite_run(out, 20, "--rt --fault estimator:12:13"), 0) << "see " << out;
  const uint64_t kill = fault_time(out, "kill");
  const uint64_t restart = fault_time(out, "restart");
  ASSERT_GT(kill, 0U);
  const auto ev = read_events(out + "/events.log");
  const Event* fb = first_mode_after(ev, "FALLBACK", kill);
  ASSERT_NE(fb, nullptr) << "no FALLBACK after the kill";
  // Guidance starves at once (FALLBACK after one deadline); the state's own rung follows
  // after cascade.state_bridge_s (0.1 s): either way within 0.1 s + a deadline + a period.
  EXPECT_LE(fb->field("stamp") - fb->field("state_stamp"), 126 * kMs);
  EXPECT_LT(fb->wall_ns, restart);
  const Event* fault = first_mode_after(ev, "FAULT", kill);
  EXPECT_EQ(fault, nullptr)
      << "an outage of about 2 s with the restart must not reach FAULT (state_fault_s 3 s)";
  const Event* normal = first_mode_after(ev, "NORMAL", restart);
  ASSERT_NE(normal, nullptr) << "no recovery after the restart";
  const auto s = read_json(out + "/summary.json");
  EXPECT_FALSE(s.value("crashed", true));
  std::printf("FALLBACK %.1f ms after the last state (stamps); NORMAL %.0f ms after the restart\n",
              static_cast<double>(fb->field("stamp") - fb->field("state_stamp")) * 1e-6,
              static_cast<double>(normal->wall_ns - restart) * 1e-6);
}

TEST(System, MachineStall) {
  const std::string out = out_dir("stall");
  // The whole machine stops (every service and the simulator SIGSTOPped, the tracking loop
  // resumed first, as the highest priority after a hypervisor stall): the deadlines are
  // missed and counted, but neither stall is an estimator outage, so no FAULT cycle.
  ASSERT_EQ(kite_run(out, 16, "--rt --stall 8:100 --stall 11:150"), 0) << "see " << out;
  uint64_t first_stall = 0;
  for (const auto& e : read_events(out + "/faults.log")) {
    if (e.kind == "stall" && first_stall == 0) first_stall = e.wall_ns;
  }
  ASSERT_GT(first_stall, 0U);
  const auto ev = read_events(out + "/events.log");
  const Event* fault = first_mode_after(ev, "FAULT", first_stall - 500 * kMs);
  EXPECT_EQ(fault, nullptr) << "a stall of the machine must not give FAULT; see " << out;
  const auto s = read_json(out + "/summary.json");
  expect_airborne(s);
  uint64_t missed = 0;
  for (const auto& [topic, n] : s["deadline_missed"].items()) missed += n.get<uint64_t>();
  EXPECT_GT(missed, 0U) << "the stalls are missed deadlines, counted";
}

TEST(System, CorruptFrames) {
  const std::string out = out_dir("frames");
  ASSERT_EQ(kite_run(out, 12, "--inject-faults-at 4"), 0)
      << "services must keep running; see " << out;
  const auto s = read_json(out + "/summary.json");
  EXPECT_EQ(s.value("frames_rejected", 0), 6);
  const std::string by = s.value("frames_rejected_by_reason", std::string());
  for (const char* k :
       {"crc=1", "length=1", "not_finite=1", "range=1", "duplicate=1", "reordered=1"}) {
    EXPECT_NE(by.find(k), std::string::npos) << k << " in '" << by << "'";
  }
  EXPECT_TRUE(s.value("completed", false));
  expect_airborne(s);
}

// "key=N" in sensor_acquisition's health text (summary.json frames_rejected_by_reason).
long count_in(const std::string& text, const std::string& key) {
  const auto p = text.find(key + "=");
  if (p == std::string::npos) return -1;
  return std::stol(text.substr(p + key.size() + 1));
}

// Lines of a log file that contain `what`.
int lines_with(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  std::string line;
  int n = 0;
  while (std::getline(f, line)) n += line.find(what) != std::string::npos;
  return n;
}

// A link fault of kite_sim (--link-fault, docs/hardware-link.md): the acquisition's
// accepted stream must resume within 1 s (the longest interval between two accepted frames
// on its clock, which also covers any stall of the receiver), the flight goes on.
nlohmann::json link_fault_flight(const std::string& tag, const std::string& fault,
                                 std::string* by_reason) {
  const std::string out = out_dir(tag);
  EXPECT_EQ(kite_run(out, 12, "--rt --link-fault " + fault), 0) << "see " << out;
  auto s = read_json(out + "/summary.json");
  *by_reason = s.value("frames_rejected_by_reason", std::string());
  EXPECT_TRUE(s.value("completed", false)) << out;
  expect_airborne(s);
  const long gap = count_in(*by_reason, "longest_gap_ms");
  EXPECT_GE(gap, 0) << "'" << *by_reason << "'";
  EXPECT_LT(gap, 1000) << "blind for " << gap << " ms; see " << out;
  EXPECT_GE(lines_with(out + "/logs/kite_sim.log", "injected:"), 1) << "fault not injected";
  // Rate-limited: a few lines, not one per rejected frame.
  EXPECT_LE(lines_with(out + "/logs/sensor_acquisition.log", "rejected frames"), 12);
  std::printf("%s: longest interval without an accepted frame %ld ms; %s\n", fault.c_str(), gap,
              by_reason->c_str());
  return s;
}

TEST(System, LinkForgedFutureFrame) {
  std::string by;
  link_fault_flight("link_forged", "forged_future@6", &by);
  EXPECT_EQ(count_in(by, "jump"), 1) << by;
  EXPECT_EQ(count_in(by, "epochs"), 0) << by;
}

TEST(System, LinkSenderRestart) {
  std::string by;
  link_fault_flight("link_restart", "restart@6", &by);
  EXPECT_EQ(count_in(by, "epochs"), 1) << by;
}

TEST(System, LinkReplayedStream) {
  std::string by;
  link_fault_flight("link_replay", "replay@6", &by);
  EXPECT_EQ(count_in(by, "jump") + count_in(by, "reordered"), 100) << by;
  EXPECT_EQ(count_in(by, "epochs"), 0) << by;
}

struct Child {
  pid_t pid = -1;
};

Child spawn(const std::vector<std::string>& args, const std::string& log) {
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stderr);
    (void)f;
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return c;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(System, ServicesStartReportStop) {
  const std::string out = out_dir("services");
  std::system(("mkdir -p " + out).c_str());
  const std::vector<std::string> names = {"kite_sim",     "sensor_acquisition", "estimator",
                                          "path_planner", "mpc_guidance",       "tracking_loop"};
  // A bad configuration is refused with exit code 2, before any DDS entity.
  for (const auto& n : names) {
    EXPECT_EQ(run(kBin + "/kite-" + n + " --set mpc.horizon=500 > /dev/null 2>&1"), 2) << n;
    EXPECT_EQ(run(kBin + "/kite-" + n + " --set no.such_key=1 > /dev/null 2>&1"), 2) << n;
    EXPECT_EQ(run(kBin + "/kite-" + n + " --domain-id 999 > /dev/null 2>&1"), 2) << n;
  }
  const std::string domain = "--domain-id=" + std::to_string(201 + getpid() % 30);
  Child mon =
      spawn({kBin + "/kite-monitor", domain, "--duration", "5", "--summary", out + "/monitor.json"},
            out + "/monitor.log");
  std::vector<Child> kids;
  const std::string port = std::to_string(30000 + getpid() % 20000);
  for (const auto& n : names) {
    std::vector<std::string> args = {kBin + "/kite-" + n, domain};
    if (n == "kite_sim" || n == "sensor_acquisition") args.insert(args.end(), {"--udp-port", port});
    kids.push_back(spawn(args, out + "/" + n + ".log"));
  }
  std::this_thread::sleep_for(std::chrono::seconds(4));
  for (const auto& k : kids) kill(k.pid, SIGTERM);
  for (size_t i = 0; i < kids.size(); ++i) {
    EXPECT_EQ(wait_exit(kids[i].pid), 0) << names[i] << " must stop cleanly on SIGTERM";
  }
  EXPECT_EQ(wait_exit(mon.pid), 0);
  const auto s = read_json(out + "/monitor.json");
  ASSERT_FALSE(s.is_discarded());
  for (const auto& n : names) {
    ASSERT_TRUE(s["services"].contains(n)) << n << " never reported on system/health";
    EXPECT_GE(s["services"][n].value("reports", 0), 2) << n;
  }
}

}  // namespace
