#include "replay/compare.hpp"

#include "replay/sample_header.hpp"

namespace kite::replay {
namespace {

// Removes the ignored members and header.publish_stamp_ns.
void strip(mcap::Json& j, const std::vector<std::string>& ignore) {
  for (const auto& path : ignore) {
    mcap::Json* node = &j;
    size_t pos = 0;
    while (node != nullptr && node->is_object()) {
      const size_t dot = path.find('.', pos);
      const std::string key =
          path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      if (dot == std::string::npos) {
        node->erase(key);
        break;
      }
      auto it = node->find(key);
      node = it == node->end() ? nullptr : &*it;
      pos = dot + 1;
    }
  }
  if (j.contains("header") && j["header"].is_object()) j["header"].erase("publish_stamp_ns");
}

bool same_ignoring(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b,
                   const CompareOptions& o) {
  if (o.decoder == nullptr || o.ignore.empty()) return false;
  mcap::Json ja, jb;
  if (!o.decoder->decode(a.data(), a.size(), ja).ok() ||
      !o.decoder->decode(b.data(), b.size(), jb).ok()) {
    return false;
  }
  strip(ja, o.ignore);
  strip(jb, o.ignore);
  return ja == jb;
}

}  // namespace

bool RecordedOutputs::add(const uint8_t* data, size_t size) {
  uint64_t seq = 0;
  if (!read_header(data, size, nullptr, &seq, nullptr)) return false;
  by_seq_[seq].emplace_back(data, data + size);
  return true;
}

void CompareResult::add(const CompareResult& o) {
  equal += o.equal;
  differ += o.differ;
  missing += o.missing;
  unmatched += o.unmatched;
  for (const Difference& d : o.differences) {
    if (differences.size() < kMaxDifferences) differences.push_back(d);
  }
}

CompareResult compare_outputs(const RecordedOutputs& recorded,
                              const std::vector<const std::vector<uint8_t>*>& replayed,
                              const std::set<uint64_t>& triggered, const CompareOptions& options) {
  CompareResult r;
  const auto& rec = recorded.by_seq();
  std::set<uint64_t> seen;
  for (const std::vector<uint8_t>* smp : replayed) {
    uint64_t seq = 0;
    read_header(smp->data(), smp->size(), nullptr, &seq, nullptr);
    seen.insert(seq);
    auto it = rec.find(seq);
    if (it == rec.end()) {
      ++r.unmatched;
      continue;
    }
    bool same = false;
    for (const auto& x : it->second) {
      same = same || same_except_publish_stamp(x.data(), x.size(), smp->data(), smp->size()) ||
             same_ignoring(x, *smp, options);
    }
    if (same) {
      ++r.equal;
      continue;
    }
    ++r.differ;
    if (r.differences.size() < CompareResult::kMaxDifferences) {
      const auto& x = it->second.front();
      size_t first = 0;
      while (first < x.size() && first < smp->size() &&
             (x[first] == (*smp)[first] ||
              (first >= kPublishStampOffset && first < kPublishStampOffset + kPublishStampSize))) {
        ++first;
      }
      r.differences.push_back(Difference{seq, x.size(), smp->size(), first});
    }
  }
  for (const auto& [seq, v] : rec) {
    if (triggered.count(seq) > 0 && seen.count(seq) == 0) ++r.missing;
  }
  return r;
}

CompareReport compare_topics(
    const mcap::McapReader& reader, const std::vector<std::string>& topics,
    const std::map<std::string, RecordedOutputs>& recorded,
    const std::map<std::string, std::vector<const std::vector<uint8_t>*>>& replayed,
    const std::set<uint64_t>& triggered, const std::vector<std::string>& ignore) {
  CompareReport report;
  static const RecordedOutputs kNone;
  static const std::vector<const std::vector<uint8_t>*> kNoSamples;
  for (const auto& t : topics) {
    // Decoder for `ignore`: bytes that differ are compared member by member.
    mcap::ChannelDecoder decoder;
    CompareOptions co;
    if (!ignore.empty()) {
      const auto* ch = reader.channel_by_topic(t);
      auto sc = ch != nullptr ? reader.schemas().find(ch->schema_id) : reader.schemas().end();
      if (sc != reader.schemas().end() && decoder.init(sc->second, ch->message_encoding).ok()) {
        co.ignore = ignore;
        co.decoder = &decoder;
      } else {
        report.warnings.push_back("--compare-ignore: no decodable schema for '" + t + "'");
      }
    }
    auto rec = recorded.find(t);
    auto rep = replayed.find(t);
    const CompareResult r =
        compare_outputs(rec == recorded.end() ? kNone : rec->second,
                        rep == replayed.end() ? kNoSamples : rep->second, triggered, co);
    for (const auto& d : r.differences) {
      if (report.differences.size() >= CompareResult::kMaxDifferences) break;
      report.differences.push_back(TopicDifference{t, d});
    }
    report.total.add(r);
  }
  return report;
}

}  // namespace kite::replay
