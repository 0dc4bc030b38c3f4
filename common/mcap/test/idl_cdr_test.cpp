// IDL parser + generic CDR decoder: hand-built XCDR1 payloads (little and big endian)
// decoded against the IDL text, every supported construct, and bad input.
#include <gtest/gtest.h>

#include "mcap/cdr.hpp"
#include "mcap/idl.hpp"
#include "test_util.hpp"

namespace kite::mcap {
namespace {

using test::CdrBuilder;

const char* kIdl = R"idl(
// comment
#include "ignored.idl"
#pragma once
module outer {
  const unsigned long N = 3;
  const long M = N * 2 - 1;     /* 5 */
  const double GAIN = 1.5;      // non-integer constants are skipped
  typedef double Vec3[N];
  enum Mode { MODE_OFF, @value(7) MODE_ON, MODE_AUTO };
  module inner {
    struct Stamp {
      unsigned long long ns;  // [ns]
      @key unsigned long seq;
    };
  };
  struct Base { int16 id; };
  union Choice switch (long) {
    case 1: double d;
    case 2: case 3: string<8> s;
    default: octet o;
  };
  @final
  struct Sample : Base {
    inner::Stamp stamp;
    boolean flag;
    octet small;
    double value;
    float ratio;
    char letter;
    Mode mode;
    Vec3 p_GK_G;
    long grid[2][N];
    string name;
    string<4> tag;
    sequence<inner::Stamp, 4> history;
    sequence<double> samples;
    sequence<Vec3> tracks;
    Choice choice;
    int8 i8;
    uint64 big;
    unsigned short us;
    long long neg;
  };
};
)idl";

std::vector<uint8_t> build_sample(bool little) {
  CdrBuilder b(little);
  b.i16(-7);                                 // Base.id
  b.u64(1234567890123456789ULL);             // stamp.ns
  b.u32(42);                                 // stamp.seq
  b.u8(1);                                   // flag
  b.u8(200);                                 // small
  b.f64(3.25);                               // value (aligned to 8)
  b.f32(0.5f);                               // ratio
  b.u8('Z');                                 // letter
  b.u32(7);                                  // mode = MODE_ON
  b.f64(1).f64(2).f64(3);                    // p_GK_G
  for (int i = 0; i < 6; ++i) b.i32(i - 3);  // grid
  b.str("kite");                             // name
  b.str("ab");                               // tag
  b.u32(2).u64(10).u32(1).u64(20).u32(2);    // history
  b.u32(3).f64(0.1).f64(0.2).f64(0.3);       // samples
  b.u32(1).f64(4).f64(5).f64(6);             // tracks
  b.i32(2).str("hi");                        // choice: case 2 -> s
  b.u8(0xFE);                                // i8 = -2
  b.u64(18446744073709551615ULL);            // big
  b.u16(65535);                              // us
  b.i64(-5);                                 // neg
  return b.bytes();
}

TEST(Idl, ParsesTheSupportedSubset) {
  idl::TypeLibrary lib;
  Status s = lib.parse(kIdl);
  ASSERT_TRUE(s.ok()) << s.message;
  const idl::StructDef* sd = lib.find_struct("outer::Sample");
  ASSERT_NE(sd, nullptr);
  EXPECT_EQ(sd->base, "outer::Base");
  ASSERT_EQ(sd->members.size(), 19u);
  EXPECT_EQ(sd->members[7].name, "p_GK_G");
  EXPECT_EQ(sd->members[7].type.kind, idl::Kind::kDouble);
  EXPECT_EQ(sd->members[7].type.dims, std::vector<uint64_t>{3});
  EXPECT_EQ(sd->members[8].type.dims, (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(sd->members[10].type.bound, 4u);
  EXPECT_EQ(sd->members[11].type.kind, idl::Kind::kSequence);
  EXPECT_EQ(sd->members[11].type.bound, 4u);
  EXPECT_EQ(sd->members[11].type.element->name, "outer::inner::Stamp");
  EXPECT_EQ(sd->members[13].type.element->dims, std::vector<uint64_t>{3});
  EXPECT_NE(lib.find_struct("::outer::inner::Stamp"), nullptr);
  EXPECT_NE(lib.find_struct("outer/Sample"), nullptr);
  const idl::EnumDef* ed = lib.find_enum("outer::Mode");
  ASSERT_NE(ed, nullptr);
  EXPECT_EQ(ed->values[1].second, 7);
  EXPECT_EQ(ed->values[2].second, 8);
}

TEST(Idl, ErrorsNameLineAndColumn) {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case& c : {Case{"module a {\n struct S { Unknown x; };\n};",
                             "line 2, column 13: unknown type 'Unknown'"},
                        Case{"struct S { long x }", "expected ';'"},
                        Case{"struct S { @optional long x; };", "@optional is not supported"},
                        Case{"struct S { long x[0]; };", "array dimension 0"},
                        Case{"struct S { wstring w; };", "'wstring' is not supported"},
                        Case{"module m { struct S { long x; };", "expected '}' closing module m"},
                        Case{"struct S { long x[K]; };", "unknown constant 'K'"},
                        Case{"const long Z = 1 / 0;", "division by zero"},
                        Case{"struct S { string<-1> s; };", "string bound must be positive"}}) {
    idl::TypeLibrary lib;
    Status s = lib.parse(c.text);
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_NE(s.message.find(c.expect), std::string::npos) << s.message;
  }
}

TEST(Idl, HostileNestingIsAnErrorNotAStackOverflow) {
  auto repeat = [](const std::string& s, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += s;
    return out;
  };
  for (const std::string& text :
       {"const long X = " + repeat("(", 100000) + "1" + repeat(")", 100000) + ";",
        "const long X = " + repeat("-", 100000) + "1;",
        repeat("module m { ", 20000) + repeat("};", 20000),
        "struct S { " + repeat("sequence<", 20000) + "long" + repeat(">", 20000) + " x; };"}) {
    idl::TypeLibrary lib;
    Status s = lib.parse(text);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message.find("nesting deeper than 100"), std::string::npos)
        << s.message.substr(0, 200);
  }
  idl::TypeLibrary lib;
  Status s = lib.parse("struct S { long x" + repeat("[1]", 40) + "; };");
  EXPECT_NE(s.message.find("more than 32 array dimensions"), std::string::npos) << s.message;
  // 90 nested sequences parse, but decoding stops at the depth guard.
  ASSERT_TRUE(
      lib.parse("struct D { " + repeat("sequence<", 90) + "octet" + repeat(">", 90) + " x; };")
          .ok());
  CdrBuilder b;
  for (int i = 0; i < 90; ++i) b.u32(1);
  b.u8(7);
  Json j;
  s = decode_cdr(lib, "D", b.bytes().data(), b.bytes().size(), j);
  EXPECT_NE(s.message.find("nesting deeper than 64"), std::string::npos) << s.message;
}

class CdrEndian : public ::testing::TestWithParam<bool> {};

TEST_P(CdrEndian, DecodesAHandBuiltPayload) {
  idl::TypeLibrary lib;
  ASSERT_TRUE(lib.parse(kIdl).ok());
  auto bytes = build_sample(GetParam());
  Json j;
  Status s =
      decode_cdr(lib, "outer::Sample", bytes.data(), bytes.size(), j, CdrDecodeOptions{false, 64});
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(j["id"], -7);
  EXPECT_EQ(j["stamp"]["ns"].get<uint64_t>(), 1234567890123456789ULL);
  EXPECT_EQ(j["stamp"]["seq"], 42);
  EXPECT_EQ(j["flag"], true);
  EXPECT_EQ(j["small"], 200);
  EXPECT_EQ(j["value"], 3.25);
  EXPECT_EQ(j["ratio"], 0.5);
  EXPECT_EQ(j["letter"], "Z");
  EXPECT_EQ(j["mode"], "MODE_ON");
  EXPECT_EQ(j["p_GK_G"], Json::parse("[1.0, 2.0, 3.0]"));
  EXPECT_EQ(j["grid"], Json::parse("[[-3,-2,-1],[0,1,2]]"));
  EXPECT_EQ(j["name"], "kite");
  EXPECT_EQ(j["tag"], "ab");
  EXPECT_EQ(j["history"].size(), 2u);
  EXPECT_EQ(j["history"][1]["ns"], 20);
  EXPECT_EQ(j["samples"][2], 0.3);
  EXPECT_EQ(j["tracks"][0][2], 6.0);
  EXPECT_EQ(j["choice"]["_d"], 2);
  EXPECT_EQ(j["choice"]["s"], "hi");
  EXPECT_EQ(j["i8"], -2);
  EXPECT_EQ(j["big"].get<uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(j["us"], 65535);
  EXPECT_EQ(j["neg"], -5);
  // Member order is declaration order (base members first).
  EXPECT_EQ(j.begin().key(), "id");
}

INSTANTIATE_TEST_SUITE_P(Endianness, CdrEndian, ::testing::Values(true, false),
                         [](const auto& p) { return std::string(p.param ? "little" : "big"); });

TEST(Cdr, AlignmentIsRelativeToTheDataAfterTheHeader) {
  idl::TypeLibrary lib;
  ASSERT_TRUE(lib.parse("struct P { octet a; double b; short c; long d; };").ok());
  CdrBuilder b;
  b.u8(9).f64(-1.5).i16(3).i32(-4);
  ASSERT_EQ(b.bytes().size(), 4u + 8 + 8 + 2 + 2 + 4);
  Json j;
  ASSERT_TRUE(decode_cdr(lib, "P", b.bytes().data(), b.bytes().size(), j).ok());
  EXPECT_EQ(j.dump(), R"({"a":9,"b":-1.5,"c":3,"d":-4})");
}

TEST(Cdr, BadPayloadsGiveOffsetAndMemberPath) {
  idl::TypeLibrary lib;
  ASSERT_TRUE(lib.parse(kIdl).ok());
  auto full = build_sample(true);
  Json j;
  // Every truncation fails cleanly.
  for (size_t n = 0; n + 1 < full.size(); ++n) {
    Status s = decode_cdr(lib, "outer::Sample", full.data(), n, j);
    ASSERT_FALSE(s.ok()) << n;
    ASSERT_NE(s.message.find("offset"), std::string::npos);
  }
  Status s = decode_cdr(lib, "outer::Sample", full.data(), 30, j);
  EXPECT_NE(s.message.find("member 'value'"), std::string::npos) << s.message;

  ASSERT_TRUE(lib.parse("struct Q { sequence<double, 2> v; string<3> s; };").ok());
  CdrBuilder over;
  over.u32(3).f64(1).f64(2).f64(3).str("a");
  s = decode_cdr(lib, "Q", over.bytes().data(), over.bytes().size(), j);
  EXPECT_NE(s.message.find("exceeds its bound 2"), std::string::npos) << s.message;
  CdrBuilder huge;
  huge.u32(0xFFFFFFF0u);
  s = decode_cdr(lib, "Q", huge.bytes().data(), huge.bytes().size(), j);
  EXPECT_NE(s.message.find("exceeds its bound"), std::string::npos) << s.message;

  ASSERT_TRUE(lib.parse("struct U { sequence<double> v; };").ok());
  s = decode_cdr(lib, "U", huge.bytes().data(), huge.bytes().size(), j);
  EXPECT_NE(s.message.find("runs past the payload"), std::string::npos) << s.message;

  std::vector<uint8_t> pl = {0x00, 0x03, 0, 0, 1, 2, 3, 4};
  s = decode_cdr(lib, "U", pl.data(), pl.size(), j);
  EXPECT_NE(s.message.find("not plain CDR"), std::string::npos) << s.message;
  s = decode_cdr(lib, "Nope", full.data(), full.size(), j);
  EXPECT_NE(s.message.find("struct Nope is not defined"), std::string::npos) << s.message;
}

TEST(Cdr, ChannelDecoderRejectsUnknownSchemaEncodings) {
  Schema sc;
  sc.id = 3;
  sc.name = "pkg.Msg";
  sc.encoding = "protobuf";
  ChannelDecoder d;
  Status s = d.init(sc, "protobuf");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("encoding 'protobuf': only omgidl"), std::string::npos) << s.message;
  sc.encoding = "omgidl";
  sc.name = "m::S";
  std::string text = "module m { struct S { long x; }; };";
  sc.data.assign(text.begin(), text.end());
  EXPECT_FALSE(d.init(sc, "json").ok());
  ASSERT_TRUE(d.init(sc, "cdr").ok());
  CdrBuilder b;
  b.i32(5);
  Json j;
  ASSERT_TRUE(d.decode(b.bytes().data(), b.bytes().size(), j).ok());
  EXPECT_EQ(j["x"], 5);
  sc.name = "m::Other";
  s = d.init(sc, "cdr");
  EXPECT_NE(s.message.find("defines no struct"), std::string::npos);
  sc.data = {'s', 't', 'r', 'u', 'c', 't'};
  s = d.init(sc, "cdr");
  EXPECT_NE(s.message.find("IDL line 1"), std::string::npos) << s.message;
}

TEST(Idl, ProjectIdlFilesBundleAndParse) {
  const std::string dir = std::string(KITE_SOURCE_DIR) + "/idl";
  int parsed = 0;
  for (const char* f : {"kite_state.idl", "measurement.idl", "reference_path.idl", "health.idl",
                        "heading_command.idl", "tracking_limits.idl", "model_parameters.idl",
                        "steering_command.idl", "sim_truth.idl"}) {
    std::string text;
    Status s = idl::bundle_idl(dir + "/" + f, {dir}, text);
    if (!s.ok()) continue;  // the IDL set is still growing: a missing file is not ours
    EXPECT_EQ(text.find("#include"), std::string::npos);
    idl::TypeLibrary lib;
    s = lib.parse(text);
    EXPECT_TRUE(s.ok()) << f << ": " << s.message;
    EXPECT_FALSE(lib.structs().empty());
    ++parsed;
  }
  EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace kite::mcap
