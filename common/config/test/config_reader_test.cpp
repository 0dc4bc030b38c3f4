#include "config/config_reader.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace kite::config {
namespace {

enum class Mode { kFixed, kAdaptive };

ConfigReader from(const std::string& yaml) {
  ConfigReader r;
  EXPECT_TRUE(r.load_string(yaml));  // no origin: messages name no source
  return r;
}

// The one error recorded for `key`, or a failure.
ConfigError only_error(const ConfigReader& r) {
  EXPECT_EQ(r.errors().size(), 1u) << format_errors(r.errors());
  return r.errors().empty() ? ConfigError{} : r.errors().front();
}

TEST(ConfigReader, ReadsTypedValues) {
  ConfigReader r = from("a: {i: 7, d: 0.25, b: true, s: hello, big: 123456789012}");
  int i = 0;
  double d = 0.0;
  bool b = false;
  std::string s;
  std::int64_t big = 0;
  EXPECT_TRUE(r.get("a.i", &i));
  EXPECT_TRUE(r.get("a.d", &d));
  EXPECT_TRUE(r.get("a.b", &b));
  EXPECT_TRUE(r.get("a.s", &s));
  EXPECT_TRUE(r.get("a.big", &big));
  r.check_unknown_keys();
  EXPECT_TRUE(r.ok()) << format_errors(r.errors());
  EXPECT_EQ(i, 7);
  EXPECT_EQ(d, 0.25);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "hello");
  EXPECT_EQ(big, 123456789012);
}

TEST(ConfigReader, MissingKeysKeepDefaults) {
  ConfigReader r = from("a: {}");
  int i = 42;
  std::array<double, 2> q{1, 2};
  EXPECT_TRUE(r.get("a.i", &i, Range<int>{1, 100}));
  EXPECT_TRUE(r.get("b.c.d", &q));
  r.check_unknown_keys();
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(i, 42);
  EXPECT_EQ(q[1], 2.0);
  ASSERT_EQ(r.values().size(), 2u);
  EXPECT_EQ(r.values()[0].source, "default");
  EXPECT_EQ(r.values()[1].value, "[1, 2]");
}

TEST(ConfigReader, WrongTypeNamesKeyAndValue) {
  ConfigReader r = from("mpc: {horizon: thirty}");
  int h = 30;
  EXPECT_FALSE(r.get("mpc.horizon", &h, Range<int>{1, 200}, "steps"));
  EXPECT_EQ(h, 30);
  const ConfigError e = only_error(r);
  EXPECT_EQ(e.key, "mpc.horizon");
  EXPECT_EQ(e.value, "thirty");
  EXPECT_NE(e.message.find("expected an integer"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("[1, 200] steps"), std::string::npos) << e.message;
}

TEST(ConfigReader, FractionIsNotAnInteger) {
  ConfigReader r = from("h: 2.5");
  int h = 0;
  EXPECT_FALSE(r.get("h", &h));
}

TEST(ConfigReader, BoolIsStrict) {
  ConfigReader r = from("b: yes_please");
  bool b = false;
  EXPECT_FALSE(r.get("b", &b));
  EXPECT_NE(only_error(r).message.find("true or false"), std::string::npos);
}

TEST(ConfigReader, InclusiveRangeEnds) {
  ConfigReader r = from("lo: 1\nhi: 200\nout: 201\nzero: 0");
  int v = 0;
  EXPECT_TRUE(r.get("lo", &v, Range<int>{1, 200}));
  EXPECT_TRUE(r.get("hi", &v, Range<int>{1, 200}));
  EXPECT_FALSE(r.get("out", &v, Range<int>{1, 200}, "steps"));
  EXPECT_FALSE(r.get("zero", &v, Range<int>{1, 200}, "steps"));
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.errors()[0].to_string(), "out = 201: out of range, allowed [1, 200] steps");
  EXPECT_EQ(v, 200);
}

TEST(ConfigReader, ExclusiveRangeEnds) {
  ConfigReader r = from("a: 0.0\nb: 3.14\nc: 1.0e-9");
  double v = 1.0;
  EXPECT_FALSE(r.get("a", &v, Range<double>::open(0.0, 3.14), "rad"));
  EXPECT_FALSE(r.get("b", &v, Range<double>::open(0.0, 3.14), "rad"));
  EXPECT_TRUE(r.get("c", &v, Range<double>::greater_than(0.0), "s"));
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.errors()[0].message, "out of range, allowed (0, 3.14) rad");
  EXPECT_EQ(v, 1.0e-9);
}

TEST(ConfigReader, OneSidedRangeDescription) {
  EXPECT_EQ(describe(Range<double>::greater_than(0.0), "s"), "> 0 s");
  EXPECT_EQ(describe(Range<double>::at_most(2.5), ""), "<= 2.5");
  EXPECT_EQ(describe(Range<double>::any(), "rad"), "any finite number rad");
  EXPECT_EQ(describe(Range<int>::closed_open(0, 10), ""), "[0, 10)");
}

TEST(ConfigReader, NanAndInfinityRejected) {
  ConfigReader r = from("a: .nan\nb: .inf\nc: -.inf\nd: nan");
  double v = 0.5;
  EXPECT_FALSE(r.get("a", &v));
  EXPECT_FALSE(r.get("b", &v));
  EXPECT_FALSE(r.get("c", &v));
  EXPECT_FALSE(r.get("d", &v));
  EXPECT_EQ(r.errors().size(), 4u) << format_errors(r.errors());
  EXPECT_EQ(v, 0.5);
  EXPECT_EQ(r.errors()[0].key, "a");
  EXPECT_NE(r.errors()[0].message.find("not a finite number"), std::string::npos);
}

TEST(ConfigReader, EnumStringsAndEnumTypes) {
  ConfigReader r = from("m: adaptive\nn: sideways\nname: fixed");
  Mode m = Mode::kFixed;
  const std::vector<std::pair<std::string, Mode>> names = {{"fixed", Mode::kFixed},
                                                           {"adaptive", Mode::kAdaptive}};
  EXPECT_TRUE(r.get_enum("m", &m, names));
  EXPECT_EQ(m, Mode::kAdaptive);
  EXPECT_FALSE(r.get_enum("n", &m, names));
  EXPECT_EQ(m, Mode::kAdaptive);
  std::string s = "adaptive";
  EXPECT_TRUE(r.get("name", &s, OneOf{{"fixed", "adaptive"}}));
  EXPECT_EQ(s, "fixed");
  const ConfigError e = only_error(r);
  EXPECT_EQ(e.to_string(), "n = sideways: not an allowed value, allowed one of {fixed, adaptive}");
}

TEST(ConfigReader, FixedSizeVector) {
  ConfigReader r = from("good: [1, 2.5]\nshort: [1]\nbad: [1, -3]\nscalar: 4");
  std::array<double, 2> q{0, 0};
  EXPECT_TRUE(r.get("good", &q, Range<double>::greater_than(0.0)));
  EXPECT_EQ(q[1], 2.5);
  EXPECT_FALSE(r.get("short", &q, Range<double>::greater_than(0.0)));
  EXPECT_FALSE(r.get("bad", &q, Range<double>::greater_than(0.0), "1/rad^2"));
  EXPECT_FALSE(r.get("scalar", &q));
  EXPECT_EQ(q[1], 2.5);
  ASSERT_EQ(r.errors().size(), 3u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].to_string(), "short = [1]: expected a list of exactly 2 numbers in > 0");
  EXPECT_EQ(r.errors()[1].to_string(), "bad[1] = -3: out of range, allowed > 0 1/rad^2");
}

TEST(ConfigReader, VariableSizeVectors) {
  ConfigReader r = from("v: [1, 2, 3]\nn: [a, b]\ni: [4, 5]");
  std::vector<double> v;
  std::vector<std::string> n;
  std::vector<int> i;
  EXPECT_TRUE(r.get("v", &v, SizeRange{1, 5}));
  EXPECT_TRUE(r.get("n", &n, SizeRange{1, 2}));
  EXPECT_FALSE(r.get("i", &i, SizeRange{3, 4}));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(n[1], "b");
  EXPECT_NE(only_error(r).message.find("3 to 4 integers"), std::string::npos);
}

TEST(ConfigReader, UnknownKeysNamedWithFullPath) {
  ConfigReader r = from("mpc: {horizon: 30, horizn: 31, extra: {deep: 1}}\nfoo: {bar: 1}\n");
  int h = 0;
  r.get("mpc.horizon", &h);
  r.check_unknown_keys();
  ASSERT_EQ(r.errors().size(), 3u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].key, "mpc.horizn");
  EXPECT_NE(r.errors()[0].message.find("did you mean 'mpc.horizon'"), std::string::npos);
  EXPECT_EQ(r.errors()[1].key, "mpc.extra");  // the highest unknown node, once
  EXPECT_EQ(r.errors()[2].key, "foo");
}

TEST(ConfigReader, ConsumeSkipsSection) {
  ConfigReader r = from("other: {x: 1}");
  r.consume("other");
  r.check_unknown_keys();
  EXPECT_TRUE(r.ok());
}

TEST(ConfigReader, DuplicateKeyReported) {
  ConfigReader r;
  EXPECT_FALSE(r.load_string("a: 1\nb: {c: 1, c: 2}\na: 2\n", "dup.yaml"));
  ASSERT_EQ(r.errors().size(), 2u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].to_string(), "b.c: duplicate key (in dup.yaml)");
  EXPECT_EQ(r.errors()[1].to_string(), "a: duplicate key (in dup.yaml)");
}

TEST(ConfigReader, SectionExpectedWhereScalarFound) {
  ConfigReader r = from("mpc: 5");
  int h = 0;
  EXPECT_FALSE(r.get("mpc.horizon", &h));
  r.check_unknown_keys();
  const ConfigError e = only_error(r);
  EXPECT_EQ(e.key, "mpc");
  EXPECT_NE(e.message.find("expected a section"), std::string::npos);
}

TEST(ConfigReader, EmptyValueIsAnError) {
  ConfigReader r = from("a:\n");
  double v = 1.0;
  EXPECT_FALSE(r.get("a", &v, Range<double>::greater_than(0.0), "s"));
  EXPECT_NE(only_error(r).message.find("no value given"), std::string::npos);
}

TEST(ConfigReader, OverridesScalarsAndLists) {
  ConfigReader r = from("mpc: {horizon: 30, q_diag: [1, 2]}");
  EXPECT_TRUE(r.apply_overrides({"mpc.horizon=40", "mpc.q_diag=[3, 4.5]", "new.sec.key=abc"}));
  int h = 0;
  std::array<double, 2> q{0, 0};
  std::string s;
  EXPECT_TRUE(r.get("mpc.horizon", &h));
  EXPECT_TRUE(r.get("mpc.q_diag", &q));
  EXPECT_TRUE(r.get("new.sec.key", &s));
  r.check_unknown_keys();
  EXPECT_TRUE(r.ok()) << format_errors(r.errors());
  EXPECT_EQ(h, 40);
  EXPECT_EQ(q[1], 4.5);
  EXPECT_EQ(s, "abc");
  EXPECT_EQ(r.values()[0].source, "--set");
}

TEST(ConfigReader, OverrideOfUnknownKeyIsNamed) {
  ConfigReader r = from("mpc: {horizon: 30}");
  EXPECT_TRUE(r.apply_override("mpc.horizonn=40"));
  int h = 0;
  r.get("mpc.horizon", &h);
  r.check_unknown_keys();
  const ConfigError e = only_error(r);
  EXPECT_EQ(e.key, "mpc.horizonn");
  EXPECT_NE(e.message.find("unknown key"), std::string::npos);
  EXPECT_EQ(e.source, "--set");
  EXPECT_NE(e.to_string().find("(from --set)"), std::string::npos);
  EXPECT_EQ(h, 30);
}

TEST(ConfigReader, OverrideOutOfRangeSaysSet) {
  ConfigReader r = from("mpc: {horizon: 30}");
  EXPECT_TRUE(r.apply_override("mpc.horizon=0"));
  int h = 0;
  EXPECT_FALSE(r.get("mpc.horizon", &h, Range<int>{1, 200}, "steps"));
  EXPECT_EQ(only_error(r).to_string(),
            "mpc.horizon = 0: out of range, allowed [1, 200] steps (from --set)");
}

TEST(ConfigReader, MalformedOverrides) {
  ConfigReader r = from("mpc: {horizon: 30}");
  EXPECT_FALSE(r.apply_override("noequals"));
  EXPECT_FALSE(r.apply_override("=5"));
  EXPECT_FALSE(r.apply_override("a..b=5"));
  EXPECT_FALSE(r.apply_override("mpc.horizon="));
  EXPECT_FALSE(r.apply_override("mpc={horizon: 3}"));
  EXPECT_FALSE(r.apply_override("mpc.horizon.sub=3"));  // horizon is not a section
  EXPECT_FALSE(r.apply_override("mpc=3"));              // would replace a section
  EXPECT_FALSE(r.apply_override("x=[1, 2"));
  EXPECT_EQ(r.errors().size(), 8u) << format_errors(r.errors());
}

TEST(ConfigReader, MissingFileIsAnError) {
  ConfigReader r;
  EXPECT_FALSE(r.load_file("/nonexistent/kite.yaml"));
  EXPECT_EQ(only_error(r).to_string(), "--config = /nonexistent/kite.yaml: config file not found");
}

TEST(ConfigReader, MalformedYamlAndNonMapTop) {
  ConfigReader a;
  EXPECT_FALSE(a.load_string("a: [1, 2", "x.yaml"));
  EXPECT_NE(only_error(a).to_string().find("x.yaml: malformed YAML"), std::string::npos);
  ConfigReader b;
  EXPECT_FALSE(b.load_string("- 1\n- 2\n", "y.yaml"));
  ConfigReader c;
  EXPECT_TRUE(c.load_string("", "empty.yaml"));
}

TEST(ConfigReader, OverlayMergesSectionsAndReplacesValues) {
  ConfigReader r = from("mpc: {horizon: 30, q_diag: [1, 2]}\ntiming: {ts_s: 0.01}");
  EXPECT_TRUE(r.merge_string("mpc: {q_diag: [3]}\nsim: {seed: 7}", "scenario"));
  int h = 0;
  std::vector<double> q;
  double ts = 0.0;
  int seed = 0;
  r.get("mpc.horizon", &h);
  r.get("mpc.q_diag", &q, SizeRange{1, 2});
  r.get("timing.ts_s", &ts);
  r.get("sim.seed", &seed);
  r.check_unknown_keys();
  EXPECT_TRUE(r.ok()) << format_errors(r.errors());
  EXPECT_EQ(h, 30);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0], 3.0);
  EXPECT_EQ(ts, 0.01);
  EXPECT_EQ(seed, 7);
  ConfigReader bad;
  EXPECT_FALSE(bad.merge_file("/nonexistent/scenario.yaml"));
  EXPECT_EQ(only_error(bad).key, "--overlay");
}

TEST(ConfigReader, CrossFieldErrorsAndValidation) {
  ConfigReader r = from("a: 1");
  r.add_validation("sim", "");
  EXPECT_TRUE(r.ok());
  r.add_validation("sim", "wind_mps must be in [0, 40] m/s");
  r.add_error("x.max", "1", "must be greater than x.min = 2");
  EXPECT_EQ(format_errors(r.errors()),
            "sim: wind_mps must be in [0, 40] m/s\nx.max = 1: must be greater than x.min = 2\n");
}

TEST(ConfigReader, NumberFormatting) {
  EXPECT_EQ(format_number(0.01), "0.01");
  EXPECT_EQ(format_number(1.0e5), "100000");
  EXPECT_EQ(format_number(1.0e20), "1e+20");
  EXPECT_EQ(format_number(-1.5e-7), "-1.5e-07");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(2.5), "2.5");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
}

// --- Bounded input (issue 12): each hostile document is refused quickly, naming the file. --

// The one error of loading `yaml` as "hostile.yaml", and the time it took.
ConfigError load_error(const std::string& yaml, double* seconds = nullptr) {
  ConfigReader r;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.load_string(yaml, "hostile.yaml"));
  const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
  if (seconds != nullptr) *seconds = dt.count();
  return only_error(r);
}

// 9 anchors of 9 aliases each: 9^9 (387 million) leaves when expanded, in 480 bytes.
std::string alias_bomb() {
  std::string y = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    y += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 9; ++j) y += (j > 0 ? ", " : "") + prev;
    y += "]\n";
  }
  return y + "mpc: {horizon: *a8}\n";
}

TEST(ConfigReaderBounds, SelfReferencingAnchorIsRefused) {
  const ConfigError e = load_error("mpc: &m {horizon: 30, self: *m}\n");
  EXPECT_EQ(e.value, "hostile.yaml");
  EXPECT_NE(e.message.find("alias inside its own anchor"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("line 1"), std::string::npos) << e.message;
  // Indirect: the alias sits two levels below its anchor.
  EXPECT_NE(load_error("a: &x {b: {c: [1, *x]}}\n").message.find("own anchor"), std::string::npos);
}

TEST(ConfigReaderBounds, AliasBombIsRefusedBeforeExpanding) {
  const std::string y = alias_bomb();
  EXPECT_LT(y.size(), 500u);
  double s = 0.0;
  const ConfigError e = load_error(y, &s);
  EXPECT_NE(e.message.find("more than 100000 nodes"), std::string::npos) << e.message;
  EXPECT_LT(s, 1.0);  // a correctness bound (minutes without the check), not a speed target
}

TEST(ConfigReaderBounds, AliasesWithinTheBoundsAreFine) {
  ConfigReader r = from("base: &b {horizon: 30}\nmpc: *b\nq: &q [1, 2]\nw: *q\n");
  int h = 0;
  std::array<double, 2> w{0, 0};
  EXPECT_TRUE(r.get("mpc.horizon", &h));
  EXPECT_TRUE(r.get("w", &w));
  EXPECT_EQ(h, 30);
  EXPECT_EQ(w[1], 2.0);
}

TEST(ConfigReaderBounds, DeepNestingIsRefused) {
  const int n = 100000;
  double s = 0.0;
  const ConfigError e = load_error("mpc: " + std::string(n, '[') + std::string(n, ']') + "\n", &s);
  EXPECT_NE(e.message.find("nested deeper than 32 levels"), std::string::npos) << e.message;
  EXPECT_LT(s, 1.0);
  // Block maps too, and through an alias: 20 + 20 levels.
  std::string block;
  for (int i = 0; i < 40; ++i) block += std::string(2 * i, ' ') + "k" + std::to_string(i) + ":\n";
  EXPECT_NE(load_error(block + std::string(80, ' ') + "v\n").message.find("deeper"),
            std::string::npos);
  const std::string twenty_open(20, '[');
  const std::string twenty_close(20, ']');
  const std::string via_alias =
      "a: &d " + twenty_open + twenty_close + "\nb: " + twenty_open + "*d" + twenty_close + "\n";
  EXPECT_NE(load_error(via_alias).message.find("aliases expanded"), std::string::npos);
  // 31 levels below the top-level map are fine.
  ConfigReader ok;
  EXPECT_TRUE(ok.load_string("a: " + std::string(31, '[') + std::string(31, ']') + "\n"))
      << format_errors(ok.errors());
}

TEST(ConfigReaderBounds, FormattingAHugeValueIsCutWithoutExpandingIt) {
  // 8^6 = 262144 leaves below `v`... over the node bound, so build a wide one just under it
  // and check the message shows a cut value.
  ConfigReader r = from(
      "a: &a [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nb: &b [*a, *a, *a, *a, *a, *a, *a]\n"
      "c: &c [*b, *b, *b, *b, *b, *b, *b]\nv: [*c, *c, *c, *c, *c, *c, *c]\n");
  std::string s;
  EXPECT_FALSE(r.get("v", &s));
  const ConfigError e = only_error(r);
  EXPECT_LE(e.value.size(), 80u);
  EXPECT_EQ(e.value.substr(e.value.size() - 3), "...");
}

TEST(ConfigReaderBounds, HostileOverrideValues) {
  ConfigReader r = from("mpc: {horizon: 30}");
  EXPECT_FALSE(r.apply_override("mpc.horizon=&a [1, *a]"));
  EXPECT_FALSE(r.apply_override("mpc.horizon=" + std::string(1000, '[')));
  ASSERT_EQ(r.errors().size(), 2u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].source, "--set");
  EXPECT_NE(r.errors()[0].message.find("own anchor"), std::string::npos);
  EXPECT_NE(r.errors()[1].message.find("deeper"), std::string::npos);
}

// A scratch directory for file tests, removed at the end.
class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/kite_config_test.XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (const auto& f : files_) std::remove(f.c_str());
    rmdir(dir_.c_str());
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    files_.push_back(path);
    return path;
  }
  std::string dir_;
  std::vector<std::string> files_;
};

TEST_F(ConfigFiles, OnlyRegularFilesUnderTheSizeLimit) {
  const std::string fifo = dir_ + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  files_.push_back(fifo);
  const std::string big = write("big.yaml", "a: 1\n" + std::string(kMaxFileBytes, '#'));
  const std::string fits =
      write("fits.yaml", "a: 1\n" + std::string(kMaxFileBytes - 6, '#') + "\n");
  struct Case {
    std::string path;
    const char* text;
  };
  const Case cases[] = {{"/dev/zero", "is a character device"},
                        {fifo, "is a FIFO"},
                        {dir_, "is a directory"},
                        {big, "larger than 1048576 bytes (1 MiB)"}};
  for (const Case& c : cases) {
    ConfigReader r;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(r.load_file(c.path)) << c.path;
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    EXPECT_LT(dt.count(), 1.0) << c.path;  // a FIFO must not block, /dev/zero not be read
    const ConfigError e = only_error(r);
    EXPECT_EQ(e.key, "--config");
    EXPECT_EQ(e.value, c.path);
    EXPECT_NE(e.message.find(c.text), std::string::npos) << e.message;
  }
  ConfigReader ok;
  EXPECT_TRUE(ok.load_file(fits)) << format_errors(ok.errors());
  ConfigReader overlay;
  EXPECT_FALSE(overlay.merge_file("/dev/zero"));
  EXPECT_EQ(only_error(overlay).key, "--overlay");
}

TEST_F(ConfigFiles, EveryErrorNamesTheFileThatHoldsIt) {
  const std::string base =
      write("base.yaml", "mpc: {horizon: 30, r: 1, lm_rad: 2}\nsim: {seed: 1}\n");
  const std::string scen = write("scenario.yaml", "mpc: {horizon: 500, r: -1, horizn: 3}\n");
  ConfigReader r;
  EXPECT_TRUE(r.load_file(base));
  EXPECT_TRUE(r.merge_file(scen));
  EXPECT_TRUE(r.apply_override("sim.seed=-4"));
  int h = 0;
  int seed = 0;
  double rr = 0.0;
  double lm = 0.0;
  r.get("mpc.horizon", &h, Range<int>{1, 128}, "steps");
  r.get("mpc.r", &rr, Range<double>::greater_than(0.0));
  r.get("mpc.lm_rad", &lm, Range<double>::closed(0.0, 1.0), "rad");
  r.get("sim.seed", &seed, Range<int>::at_least(0));
  r.add_validation("mpc", "a rule of the section");
  r.check_unknown_keys();
  ASSERT_EQ(r.errors().size(), 6u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].key, "mpc.horizon");
  EXPECT_EQ(r.errors()[0].source, scen);  // set in both files: the overlay's value counts
  EXPECT_EQ(r.errors()[1].source, scen);
  EXPECT_EQ(r.errors()[2].key, "mpc.lm_rad");
  EXPECT_EQ(r.errors()[2].source, base);  // the overlay left it alone
  EXPECT_EQ(r.errors()[3].source, "--set");
  EXPECT_EQ(r.errors()[4].source, base + ", " + scen);  // a section: both files
  EXPECT_EQ(r.errors()[5].key, "mpc.horizn");
  EXPECT_EQ(r.errors()[5].to_string(),
            "mpc.horizn = 3: unknown key (did you mean 'mpc.horizon'?) (in " + scen + ")");
}

TEST_F(ConfigFiles, ErrorsOfEveryFileAtOnce) {
  const std::string a = write("a.yaml", "x: {y: 1, y: 2}\n");
  const std::string b = write("b.yaml", "x: [1\n");
  ConfigReader r;
  EXPECT_FALSE(r.load_file(a));
  EXPECT_FALSE(r.merge_file(b));
  EXPECT_FALSE(r.merge_file("/dev/null"));
  ASSERT_EQ(r.errors().size(), 3u) << format_errors(r.errors());
  EXPECT_EQ(r.errors()[0].source, a);
  EXPECT_EQ(r.errors()[1].value, b);
  EXPECT_EQ(r.errors()[2].value, "/dev/null");
}

}  // namespace
}  // namespace kite::config
