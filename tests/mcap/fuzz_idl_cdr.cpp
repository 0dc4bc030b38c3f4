// libFuzzer target: the IDL parser and the CDR decoder.
// Input byte 0 selects the mode: even = the rest is IDL text (parsed; if it defines
// structs, a fixed payload is decoded against each); odd = the rest is a CDR payload
// decoded against one of the built-in schemas (byte 1 picks the root type).
#include <cstddef>
#include <cstdint>
#include <string>

#include "mcap/cdr.hpp"
#include "mcap/idl.hpp"

namespace {
const char* kIdl = R"idl(
module outer {
  const unsigned long N = 3;
  typedef double Vec3[N];
  enum Mode { MODE_OFF, @value(7) MODE_ON };
  module inner { struct Stamp { unsigned long long ns; unsigned long seq; }; };
  struct Base { int16 id; };
  union Choice switch (long) { case 1: double d; case 2: case 3: string<8> s; default: octet o; };
  struct Node;
  struct Node { long v; sequence<Node> kids; };
  struct Sample : Base {
    inner::Stamp stamp; boolean flag; octet small; double value; float ratio; char letter;
    Mode mode; Vec3 p; long grid[2][N]; string name; string<4> tag;
    sequence<inner::Stamp, 4> history; sequence<double> samples; sequence<Vec3> tracks;
    Choice choice; Node tree; int8 i8; uint64 big;
  };
};
)idl";
const char* kRoots[] = {"outer::Sample", "outer::Node", "outer::inner::Stamp", "outer::Base"};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kite::mcap;
  if (size < 2) return 0;
  static idl::TypeLibrary* lib = [] {
    auto* l = new idl::TypeLibrary();
    if (!l->parse(kIdl).ok()) __builtin_trap();
    return l;
  }();
  if ((data[0] & 1) == 0) {
    idl::TypeLibrary t;
    if (!t.parse(std::string(reinterpret_cast<const char*>(data + 1), size - 1)).ok()) return 0;
    static const uint8_t payload[] = {0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 4, 0, 0, 0,
                                      5, 0, 0, 0, 6, 0, 0, 0, 7, 0, 0, 0, 8, 0, 0, 0, 9, 0, 0, 0};
    for (const auto& kv : t.structs()) {
      Json j;
      decode_cdr(t, kv.first, payload, sizeof(payload), j);
    }
    return 0;
  }
  Json j;
  const char* root = kRoots[data[1] % (sizeof(kRoots) / sizeof(kRoots[0]))];
  decode_cdr(*lib, root, data + 2, size - 2, j);
  return 0;
}
