// A parser for the OMG IDL subset our topic types use, so that recordings can be decoded
// from the IDL text stored in their Schema records without linking generated types.
//
// Supported: modules (reopenable), structs (with single inheritance), enums (@value),
// typedefs, integer constants (+ - * / % << >> | & ^ ~ and parentheses), primitive types
// (boolean, char, octet, [u]int8..64, short, long, long long and their unsigned forms,
// float, double), string / string<N>, sequence<T> / sequence<T, N>, multi-dimensional
// fixed arrays, nested and scoped names (a::b::C, ::a::C), unions with an integer,
// enum, boolean or char discriminator. Annotations are accepted and ignored except
// @value; @optional, @mutable and @external are rejected (not XCDR1-final). Preprocessor
// lines are skipped (bundle_idl() inlines #include first).
// Errors name the line and column and what was expected.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mcap/types.hpp"

namespace kite::mcap::idl {

enum class Kind {
  kBool,
  kChar,
  kOctet,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kString,
  kSequence,
  kStruct,
  kEnum,
  kUnion
};

struct TypeRef {
  Kind kind = Kind::kInt32;
  uint64_t bound = 0;                // string / sequence bound, 0 = unbounded
  std::string name;                  // full name for struct / enum / union
  std::shared_ptr<TypeRef> element;  // sequence element
  std::vector<uint64_t> dims;        // fixed array dimensions, outermost first
};

struct Member {
  std::string name;
  TypeRef type;
};

struct StructDef {
  std::string full_name;  // "kite_msgs::KiteState"
  std::string base;       // full name of the base struct, or ""
  std::vector<Member> members;
};

struct EnumDef {
  std::string full_name;
  std::vector<std::pair<std::string, int64_t>> values;
};

struct UnionCase {
  std::vector<int64_t> labels;
  bool is_default = false;
  Member member;
};

struct UnionDef {
  std::string full_name;
  TypeRef discriminator;
  std::vector<UnionCase> cases;
};

class TypeLibrary {
 public:
  // Parses `text`; on error the Status message is "line L, column C: problem".
  Status parse(const std::string& text);

  // Accepts "a::B", "::a::B", "a/B", "a/msg/B" (ROS-like) forms.
  const StructDef* find_struct(const std::string& name) const;
  const EnumDef* find_enum(const std::string& full_name) const;
  const UnionDef* find_union(const std::string& full_name) const;
  const std::map<std::string, StructDef>& structs() const { return structs_; }

 private:
  friend class Parser;
  std::map<std::string, StructDef> structs_;
  std::map<std::string, EnumDef> enums_;
  std::map<std::string, UnionDef> unions_;
  std::map<std::string, TypeRef> typedefs_;
  std::map<std::string, int64_t> constants_;
  std::map<std::string, bool> forward_;  // forward-declared structs/unions
};

// Makes a self-contained IDL text from `file`: inlines every `#include "x.idl"` (looked
// up beside the including file, then in include_dirs) once, and drops all other
// preprocessor lines. This is the text recorders store in omgidl Schema records.
Status bundle_idl(const std::string& file, const std::vector<std::string>& include_dirs,
                  std::string& out);

}  // namespace kite::mcap::idl
