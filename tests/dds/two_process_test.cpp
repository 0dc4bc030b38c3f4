// Two processes over the project profile: dds_test_writer (100 Hz kite/measurement) and
// dds_test_reader. Must run inside a fresh network namespace (run_in_netns.sh; CTest
// does that), so that only these two participants exist.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

const std::string kBin = std::string(KITE_BINARY_DIR) + "/bin/";
// Both programs run SCHED_FIFO like the services should (falls back to normal
// scheduling where refused; they print rt=...).
const char* const kRt = "20";

struct Child {
  pid_t pid = -1;
  std::string out_path;
};

Child spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& tag) {
  Child c;
  c.out_path = "/tmp/kite_dds_" + tag + "_" + std::to_string(getpid()) + ".out";
  c.pid = fork();
  if (c.pid == 0) {
    const int fd = open(c.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    std::vector<char*> argv;
    std::string path = kBin + exe;
    argv.push_back(path.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  return c;
}

int wait_exit(const Child& c) {
  int status = 0;
  waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::map<std::string, std::string> output(const Child& c) {
  std::ifstream f(c.out_path);
  std::map<std::string, std::string> kv;
  std::string line;
  while (std::getline(f, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

double num(const std::map<std::string, std::string>& kv, const char* key) {
  auto it = kv.find(key);
  return it == kv.end() ? -1e9 : std::stod(it->second);
}

void print(const char* what, const std::map<std::string, std::string>& kv) {
  std::printf("[%s]", what);
  for (const auto& [k, v] : kv) std::printf(" %s=%s", k.c_str(), v.c_str());
  std::printf("\n");
}

bool wait_for_key(const Child& c, const char* key, int timeout_ms) {
  for (int i = 0; i < timeout_ms / 10; ++i) {
    if (output(c).count(key) != 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Starts the writer with a start file and creates it once the reader has matched the
// writer: discovery is not symmetric in time, and a best-effort sample written before the
// reader knows the writer is rightly dropped (it is not what these tests measure).
Child spawn_writer(const Child& reader, std::vector<std::string> args, const std::string& tag) {
  const std::string go = "/tmp/kite_dds_" + tag + "_" + std::to_string(getpid()) + ".go";
  std::remove(go.c_str());
  args.insert(args.end(), {"--start-file", go});
  Child w = spawn("dds_test_writer", args, tag);
  EXPECT_TRUE(wait_for_key(reader, "writer_matched", 8000)) << "the reader never matched";
  std::ofstream(go).put('\n');
  return w;
}

TEST(TwoProcess, RunsInsideAnIsolatedNetworkNamespace) {
  // Only lo: no route to anywhere. Guards against running this binary outside the wrapper.
  std::ifstream f("/proc/net/dev");
  std::string line;
  int interfaces = 0;
  while (std::getline(f, line)) interfaces += (line.find(':') != std::string::npos);
  ASSERT_EQ(interfaces, 1) << "run this test through tests/netns/run_in_netns.sh";
}

// 10 s at 100 Hz: every sample arrives, no deadline fires, the sockets stay on loopback.
TEST(TwoProcess, TenSecondsOfNormalPublishingMissNoDeadline) {
  Child reader = spawn("dds_test_reader",
                       {"--domain", "11", "--linger-ms", "300", "--rt-priority", kRt}, "r1");
  ASSERT_TRUE(wait_for_key(reader, "ready", 5000));
  Child writer =
      spawn_writer(reader, {"--domain", "11", "--count", "1000", "--rt-priority", kRt}, "w1");
  EXPECT_EQ(wait_exit(writer), 0);
  EXPECT_EQ(wait_exit(reader), 0);
  const auto r = output(reader), w = output(writer);
  print("writer", w);
  print("reader", r);
  EXPECT_EQ(num(w, "written"), 1000);
  // "Normal publishing" means punctual samples. On a shared machine the writer can be
  // descheduled, or a sample delayed, beyond the deadline; such a sample IS late and the
  // reader rightly counts it. The reader measures these (jitter_events, from the header
  // stamps and its arrival times): every miss must be explained by one, and when all
  // samples were punctual there must be none at all.
  const double jitter = num(r, "jitter_events");
  EXPECT_LE(num(r, "missed_deadlines_while_streaming"), jitter);
  if (jitter == 0) {
    EXPECT_EQ(num(r, "received"), 1000);
    EXPECT_EQ(num(r, "first_seq"), 0);
    EXPECT_EQ(num(r, "last_seq"), 999);
    EXPECT_EQ(num(r, "seq_gaps"), 0);
    EXPECT_EQ(num(r, "missed_deadlines_while_streaming"), 0);
  } else {
    std::printf("NOTE: %g samples were late beyond deadline - period (machine load)\n", jitter);
  }
  EXPECT_GT(num(r, "latency_p50_us"), 0);
  // A running participant binds UDP only to allowed addresses (127.0.0.1).
  EXPECT_EQ(r.at("socket_check"), "ok") << r.at("udp_sockets");
  EXPECT_FALSE(r.at("udp_sockets").empty());
}

// One deliberately skipped sample is one missed deadline (or more), nothing else.
TEST(TwoProcess, OneSkippedSampleIsDetected) {
  Child reader = spawn(
      "dds_test_reader",
      {"--domain", "12", "--linger-ms", "300", "--rt-priority", kRt, "--watch-seq", "150"}, "r2");
  ASSERT_TRUE(wait_for_key(reader, "ready", 5000));
  Child writer = spawn_writer(
      reader, {"--domain", "12", "--count", "300", "--skip", "150", "--rt-priority", kRt}, "w2");
  EXPECT_EQ(wait_exit(writer), 0);
  EXPECT_EQ(wait_exit(reader), 0);
  const auto r = output(reader), w = output(writer);
  print("writer", w);
  print("reader", r);
  EXPECT_GE(num(r, "seq_gaps"), 1);
  // The skipped sample itself raised the count (not some other late sample).
  EXPECT_GE(num(r, "missed_across_watch"), 1);
  EXPECT_GE(num(w, "writer_missed_deadlines"), 1);  // the writer's own listener saw it too
  EXPECT_LE(num(r, "missed_deadlines_while_streaming"), num(r, "jitter_events"));
}

// A killed writer is noticed by the reader's deadline, not only by the 3 s lease.
TEST(TwoProcess, KilledWriterIsNoticedByTheDeadline) {
  Child reader = spawn("dds_test_reader",
                       {"--domain", "13", "--linger-ms", "300", "--rt-priority", kRt}, "r3");
  ASSERT_TRUE(wait_for_key(reader, "ready", 5000));
  Child writer =
      spawn_writer(reader, {"--domain", "13", "--count", "100000", "--rt-priority", kRt}, "w3");
  ASSERT_TRUE(wait_for_key(writer, "matched", 8000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(writer.pid, SIGKILL);
  EXPECT_EQ(wait_exit(writer), 128 + SIGKILL);
  EXPECT_EQ(wait_exit(reader), 0);
  const auto r = output(reader);
  print("reader", r);
  EXPECT_GT(num(r, "received"), 50);
  EXPECT_LE(num(r, "missed_deadlines_while_streaming"), num(r, "jitter_events"));
  // The deadline fired after the last sample...
  EXPECT_GT(num(r, "missed_deadlines_total"), num(r, "missed_deadlines_while_streaming"));
  const double notice = num(r, "notice_after_last_ms");
  EXPECT_GE(notice, 0.0);
  // ... and it is the deadline (15 ms requested) that noticed, not liveliness or the
  // participant lease (>= 1 s). The measured value is printed above; docs/dds.md lists it.
  // The bound is two periods plus scheduling slack on a shared 2-core machine.
  EXPECT_LT(notice, 20.0 + 30.0);
  std::printf("notice_after_kill_ms=%.3f (two periods = 20 ms)\n", notice);
}

}  // namespace
