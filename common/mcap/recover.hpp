// recover(): rewrites a damaged MCAP file (typically one whose writer was killed: no
// DataEnd, summary or footer, maybe a torn last chunk) into a valid, indexed file.
//
// Semantics: the input is scanned linearly in partial mode. Every Schema and Channel that
// can be framed is kept; every chunk whose record is complete, decompresses and passes its
// CRC is salvaged message by message (re-chunked with `options`); complete loose Message
// records are salvaged too. Damaged chunks in the middle are skipped (the scan continues
// after them: record framing is still intact); the scan stops at the first record that
// runs past the end of the file. Channel and schema ids are preserved in order (renumbered
// 1..n only if the input had gaps). Metadata records are copied.
//
// check_file(): `kite-mcap doctor`: validates everything we can (magic, summary CRC,
// chunk CRCs, summary == linear scan, message indexes, data-section CRC).
#pragma once

#include <string>
#include <vector>

#include "mcap/types.hpp"
#include "mcap/writer.hpp"

namespace kite::mcap {

struct RecoverReport {
  uint64_t chunks_salvaged = 0;
  uint64_t chunks_dropped = 0;
  uint64_t messages = 0;
  uint64_t loose_messages = 0;
  uint64_t bytes_dropped = 0;  // input bytes after the last record that could be framed
  std::vector<std::string> problems;
};

Status recover(const std::string& in_path, const std::string& out_path,
               const WriterOptions& options, RecoverReport* report = nullptr);

// Returns every problem found (empty: the file is valid). Fails only if it cannot open
// the file at all (then the Status says why).
Status check_file(const std::string& path, std::vector<std::string>& problems);

}  // namespace kite::mcap
