// What a reader skipped in a damaged MCAP file: typed, counted issues (docs/mcap.md,
// "Damaged files").
//
// Every problem the reader meets is one Issue of a kind below, with the byte offset of
// the record it concerns. A DamageReport keeps the first kMaxKeptIssues of them in the
// order found and counts all of them, by kind, with what they cost: chunks skipped and
// the messages lost per channel (known from the chunk's MessageIndex records when the
// writer left them; a chunk without them counts as "unindexed").
//
// Strict or lenient is decided in one place, McapReader::damage_status(): strict
// reading fails on the first issue that loses data, lenient reading goes on and the
// report says what was lost. kSummary is the one kind that loses nothing (the data
// section is scanned instead of the summary); it is reported, never fatal.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mcap/types.hpp"

namespace kite::mcap {

enum class IssueKind : uint8_t {
  kTruncated,        // the file ends inside a record, or without DataEnd/Footer
  kBadLength,        // a length field past the end of the file, over a limit, inconsistent
  kChunkCrc,         // a chunk whose records do not match its stored CRC
  kChunkCorrupt,     // a chunk that does not decompress, or whose records do not frame
  kMalformedRecord,  // a Schema/Channel/Metadata/Message/Header record that does not parse
  kUnknownChannel,   // a message on a channel id the file never defines
  kUndecodable,      // a message whose payload does not decode with its schema (short CDR)
  kInconsistent,     // a Schema or Channel id redefined differently
  kSummary,          // summary or footer unusable (CRC, offsets, overlapping ChunkIndex):
                     // the data section is scanned instead; no data lost
};

// "chunk CRC mismatch", "truncated record", ... (stable: tests and scripts match them).
const char* issue_kind_name(IssueKind kind);
// False only for kSummary.
bool issue_loses_data(IssueKind kind);

struct Issue {
  IssueKind kind = IssueKind::kChunkCorrupt;
  uint64_t offset = 0;      // file offset of the record (a message in a chunk: the chunk's)
  std::string record;       // "Chunk", "Message", "Summary", ...
  std::string message;      // "offset N: what is wrong" (as Status::message)
  uint16_t channel_id = 0;  // kUnknownChannel, kUndecodable; 0 otherwise
};

struct DamageReport {
  static constexpr size_t kMaxKeptIssues = 1000;

  std::vector<Issue> issues;                      // the first kMaxKeptIssues, in order found
  std::map<IssueKind, uint64_t> counts;           // every issue, by kind
  uint64_t chunks_skipped = 0;                    // chunks not read (CRC, corrupt, length, torn)
  uint64_t chunks_unindexed = 0;                  // of them: no MessageIndex, count unknown
  std::map<uint16_t, uint64_t> messages_skipped;  // per channel id: in skipped chunks (from
                                                  // their MessageIndex), undecodable, unknown
  uint64_t bytes_unread = 0;                      // after the last record that could be framed

  void add(Issue issue);
  uint64_t total_issues() const;
  uint64_t total_messages_skipped() const;
  // True if any issue loses data (strict reading fails).
  bool damaged() const;
  // The first issue that loses data, else the first issue; nullptr if none.
  const Issue* first() const;
  // One line: "first problem at offset 5327 (Chunk): chunk CRC mismatch (...); skipped:
  // 1 chunk, 41 messages (kite/state 20, kite/measurement 21); issues: 1 chunk CRC
  // mismatch". `channels` names the channel ids.
  std::string describe(const std::map<uint16_t, Channel>& channels) const;
};

}  // namespace kite::mcap
