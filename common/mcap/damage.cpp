#include "mcap/damage.hpp"

namespace kite::mcap {

const char* issue_kind_name(IssueKind kind) {
  switch (kind) {
    case IssueKind::kTruncated:
      return "truncated record";
    case IssueKind::kBadLength:
      return "bad length";
    case IssueKind::kChunkCrc:
      return "chunk CRC mismatch";
    case IssueKind::kChunkCorrupt:
      return "corrupt chunk";
    case IssueKind::kMalformedRecord:
      return "malformed record";
    case IssueKind::kUnknownChannel:
      return "message on an unknown channel";
    case IssueKind::kUndecodable:
      return "undecodable message";
    case IssueKind::kInconsistent:
      return "inconsistent redefinition";
    case IssueKind::kSummary:
      return "unusable summary";
  }
  return "problem";
}

bool issue_loses_data(IssueKind kind) { return kind != IssueKind::kSummary; }

void DamageReport::add(Issue issue) {
  ++counts[issue.kind];
  if (issues.size() < kMaxKeptIssues) issues.push_back(std::move(issue));
}

uint64_t DamageReport::total_issues() const {
  uint64_t n = 0;
  for (const auto& kv : counts) n += kv.second;
  return n;
}

uint64_t DamageReport::total_messages_skipped() const {
  uint64_t n = 0;
  for (const auto& kv : messages_skipped) n += kv.second;
  return n;
}

bool DamageReport::damaged() const {
  for (const auto& kv : counts) {
    if (kv.second > 0 && issue_loses_data(kv.first)) return true;
  }
  return false;
}

const Issue* DamageReport::first() const {
  for (const Issue& i : issues) {
    if (issue_loses_data(i.kind)) return &i;
  }
  return issues.empty() ? nullptr : &issues.front();
}

std::string DamageReport::describe(const std::map<uint16_t, Channel>& channels) const {
  std::string s;
  if (const Issue* f = first()) {
    s = "first problem at offset " + std::to_string(f->offset) + " (" + f->record + "): " +
        f->message.substr(f->message.find(": ") == std::string::npos ? 0
                                                                     : f->message.find(": ") + 2);
  } else {
    return "no problem";
  }
  s +=
      "; skipped: " + std::to_string(chunks_skipped) + (chunks_skipped == 1 ? " chunk" : " chunks");
  if (chunks_unindexed > 0) {
    s += " (" + std::to_string(chunks_unindexed) + " without index: their messages uncounted)";
  }
  s += ", " + std::to_string(total_messages_skipped()) + " messages";
  if (!messages_skipped.empty()) {
    s += " (";
    bool first_ch = true;
    for (const auto& kv : messages_skipped) {
      auto it = channels.find(kv.first);
      s += (first_ch ? "" : ", ") +
           (it == channels.end() ? "channel " + std::to_string(kv.first) : it->second.topic) + " " +
           std::to_string(kv.second);
      first_ch = false;
    }
    s += ")";
  }
  if (bytes_unread > 0) s += ", " + std::to_string(bytes_unread) + " trailing bytes";
  s += "; issues:";
  bool first_kind = true;
  for (const auto& kv : counts) {
    s += std::string(first_kind ? " " : ", ") + std::to_string(kv.second) + " " +
         issue_kind_name(kv.first);
    first_kind = false;
  }
  return s;
}

}  // namespace kite::mcap
