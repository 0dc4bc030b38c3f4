// Generic CDR decoder driven by an IDL TypeLibrary: turns a serialized DDS sample
// (what a PubSubType's serialize() produces, i.e. what `cdr` MCAP messages hold) into
// JSON, without the generated types.
//
// Format: XCDR1 / plain CDR. A 4-byte encapsulation header (00 00 = CDR big-endian,
// 00 01 = CDR little-endian, then 2 option bytes), then the members in declaration order;
// each primitive aligned to its size (8-byte types to 8) relative to the first byte after
// the header. strings: u32 length incl. the NUL + bytes; sequences: u32 count + elements;
// enums: u32; booleans: 1 byte; unions: discriminator then the selected member.
// PL_CDR and XCDR2 encapsulations are rejected with a clear error.
//
// Output: struct -> object (member order kept), arrays / sequences -> arrays, enums ->
// the enumerator name (a number if unknown), char -> 1-character string, 64-bit integers
// exact, NaN/Inf -> null (JSON has no NaN).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "mcap/idl.hpp"
#include "mcap/types.hpp"

namespace kite::mcap {

using Json = nlohmann::ordered_json;

struct CdrDecodeOptions {
  bool allow_trailing = true;  // bytes after the last member (Fast DDS pads to 4)
  uint32_t max_depth = 64;     // nesting guard for recursive types
};

// Decodes `data` (with encapsulation header) as struct `type_name` of `lib`.
// Errors name the byte offset in the payload and the member path ("header.stamp_ns").
Status decode_cdr(const idl::TypeLibrary& lib, const std::string& type_name, const uint8_t* data,
                  size_t size, Json& out, const CdrDecodeOptions& options = {});

// Decoder for the messages of one MCAP channel: parses the schema once.
class ChannelDecoder {
 public:
  // Fails for schema encodings other than "omgidl", message encodings other than "cdr",
  // IDL that does not parse, or a schema name that is not a struct of the IDL.
  Status init(const Schema& schema, const std::string& message_encoding);
  Status decode(const uint8_t* data, size_t size, Json& out) const;
  const idl::TypeLibrary& library() const { return lib_; }

 private:
  idl::TypeLibrary lib_;
  std::string root_;
};

}  // namespace kite::mcap
