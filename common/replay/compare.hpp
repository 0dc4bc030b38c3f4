// The --compare engine of kite-replay (docs/replay.md, tests/golden): the outputs of a
// service under test against the same topic in the recording, without DDS.
//
// Samples are matched by header.seq. A replayed sample is equal if it is byte-identical
// to one recorded sample of its seq except header.publish_stamp_ns (wall clock, DESIGN
// rule 2), or, with CompareOptions::ignore, if both decode (the topic's schema) to the
// same value once the ignored members (dotted paths, e.g. solver.solve_time_us) and
// header.publish_stamp_ns are removed. A replayed seq not in the recording is
// "unmatched"; a recorded seq that was triggered but never replayed is "missing".
// The comparison passes if nothing differs, nothing is missing and something is equal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcap/cdr.hpp"
#include "mcap/reader.hpp"

namespace kite::replay {

// The recorded samples of one output topic, by header.seq (a seq may repeat).
class RecordedOutputs {
 public:
  // False (not kept) if the sample has no readable header.
  bool add(const uint8_t* data, size_t size);
  const std::map<uint64_t, std::vector<std::vector<uint8_t>>>& by_seq() const { return by_seq_; }

 private:
  std::map<uint64_t, std::vector<std::vector<uint8_t>>> by_seq_;
};

struct CompareOptions {
  std::vector<std::string> ignore;                // dotted member paths left out
  const mcap::ChannelDecoder* decoder = nullptr;  // the topic's schema (needed by `ignore`)
};

struct Difference {
  uint64_t seq = 0;
  size_t recorded_size = 0;
  size_t replayed_size = 0;
  size_t first_byte = 0;  // first differing byte (publish stamp skipped), vs the first recorded
};

struct CompareResult {
  static constexpr size_t kMaxDifferences = 5;
  uint64_t equal = 0, differ = 0, missing = 0, unmatched = 0;
  std::vector<Difference> differences;  // the first kMaxDifferences
  void add(const CompareResult& o);
  bool passed() const { return differ == 0 && missing == 0 && equal > 0; }
};

// `replayed`: the received samples of the topic, in arrival order; `triggered`: the seqs
// of the trigger inputs written (lockstep), whose outputs are expected.
CompareResult compare_outputs(const RecordedOutputs& recorded,
                              const std::vector<const std::vector<uint8_t>*>& replayed,
                              const std::set<uint64_t>& triggered, const CompareOptions& options);

// --compare over every output topic: `replayed` by topic (arrival order), the decoder of
// `ignore` from each topic's schema in `reader` (the recording). `differences` are the
// first kMaxDifferences over all topics; `warnings` name the topics whose schema could
// not be decoded (then compared byte by byte only).
struct TopicDifference {
  std::string topic;
  Difference difference;
};
struct CompareReport {
  CompareResult total;
  std::vector<TopicDifference> differences;
  std::vector<std::string> warnings;
};
CompareReport compare_topics(
    const mcap::McapReader& reader, const std::vector<std::string>& topics,
    const std::map<std::string, RecordedOutputs>& recorded,
    const std::map<std::string, std::vector<const std::vector<uint8_t>*>>& replayed,
    const std::set<uint64_t>& triggered, const std::vector<std::string>& ignore);

}  // namespace kite::replay
