// Runs the real kite-analyze binary: the JSON contract of `robust` and the exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd =
      std::string(KITE_BINARY_DIR) + "/bin/kite-analyze " + args + " 2>/dev/null";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(KiteAnalyze, RobustJsonForPaperExample) {
  const std::string csv = std::string(KITE_BINARY_DIR) + "/kite_analyze_test_fig3.csv";
  const CliRun r =
      run("robust --K -2 --td 0.6 --C0 -0.83 --dK-rel 0.2 --dtd-rel 0.2 --be 0.8 "
          "--lm 2.5 --json --csv " +
          csv);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"lr_max", "C0_max_rs", "lr_max_exact", "C0_best"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << "\n" << r.out;
  }
  EXPECT_NEAR(j["lr_max"].get<double>(), 0.89, 0.03);
  EXPECT_GE(j["lr_max_exact"].get<double>(), j["lr_max"].get<double>());
  EXPECT_LT(j["C0_max_rs"].get<double>(), -0.83);
  std::ifstream in(csv);
  std::string comment, header;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_EQ(header, "omega,S0,T0,inv_Wp,inv_Wm,rhs9,exact8,bound_appA");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_GE(rows, 2000);
}

TEST(KiteAnalyze, BadArgumentsExitTwo) {
  EXPECT_EQ(run("robust --K banana").code, 2);
  EXPECT_EQ(run("robust --C0 0.83").code, 2);  // wrong sign for K = -2
  EXPECT_EQ(run("robust --td -1").code, 2);
  EXPECT_EQ(run("robust --no-such-option").code, 2);
  EXPECT_EQ(run("").code, 2);  // a subcommand is required
  EXPECT_EQ(run("plan --ts 0").code, 2);
}

TEST(KiteAnalyze, PlanJson) {
  const CliRun r = run("plan --omega 0.3 --theta-c 0.5 --lr 0.89 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["closure_error"].get<double>(), 1e-9);
  const CliRun refused = run("plan --omega 1.0 --lr 0.89");
  EXPECT_EQ(refused.code, 1);
}

}  // namespace
