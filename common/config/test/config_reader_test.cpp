#include "config/config_reader.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace kite::config {
namespace {

enum class Mode { kFixed, kAdaptive };

ConfigReader from(const std::string& yaml) {
  ConfigReader r;
  EXPECT_TRUE(r.load_string(yaml, "test"));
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
  EXPECT_EQ(r.errors()[0].to_string(), "b.c: duplicate key");
  EXPECT_EQ(r.errors()[1].to_string(), "a: duplicate key");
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
  EXPECT_NE(e.message.find("--set"), std::string::npos);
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

}  // namespace
}  // namespace kite::config
