// kite-mcap: command-line tool for MCAP recordings (docs/mcap.md).
//
//   kite-mcap info FILE [--json] [--lenient]     topics, types, counts, rates, duration
//   kite-mcap cat FILE [--topic T]... [--limit N] [--order log|file] [--lenient]
//                                                decoded samples as JSON lines
//   kite-mcap export FILE --topic T --csv OUT [--lenient]
//                                                flattened columns (OUT "-" = stdout)
//   kite-mcap recover IN OUT [--compression none|lz4|zstd]
//   kite-mcap doctor FILE                        validate CRCs, indexes, summary
//
// info, cat and export first verify the whole file (every chunk, every payload of the
// channels they read: McapReader::verify). Strict (default): a damaged file is an error
// before any output; --lenient: the damage is reported and skipped.
// Exit codes: 0 ok (with --lenient: also over damage, reported on stderr), 1 unreadable
// file or failed command (message on stderr), 2 usage error, 3 data damaged (strict: the
// file, the first problem and the counts of what would be skipped on stderr).
#include <CLI/CLI.hpp>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcap/cdr.hpp"
#include "mcap/reader.hpp"
#include "mcap/recover.hpp"

namespace {

using kite::mcap::Json;
namespace mc = kite::mcap;

constexpr int kExitBadFile = 1;
constexpr int kExitUsage = 2;
constexpr int kExitDamaged = 3;

// Recorded strings may hold bytes that are not UTF-8: replace them instead of throwing.
std::string safe_dump(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

int fail(const std::string& msg) {
  std::cerr << "kite-mcap: " << msg << "\n";
  return kExitBadFile;
}

std::string format_time(uint64_t ns) {
  std::time_t secs = static_cast<std::time_t>(ns / 1'000'000'000ULL);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  char out[128];
  std::snprintf(out, sizeof(out), "%s.%09" PRIu64 "Z (%" PRIu64 ".%09" PRIu64 ")", buf,
                static_cast<uint64_t>(ns % 1'000'000'000U),
                static_cast<uint64_t>(ns / 1'000'000'000U),
                static_cast<uint64_t>(ns % 1'000'000'000U));
  return out;
}

std::string human_bytes(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (b >= 1024.0 && u < 4) {
    b /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f %s", b, units[u]);
  return buf;
}

// What the reader found, on stderr: the file, the first problem, the counts. Returns
// kExitDamaged if strict reading must stop, 0 to go on.
int report_damage(const mc::McapReader& r, const std::string& path, bool lenient) {
  const mc::DamageReport& d = r.damage_report();
  if (d.total_issues() == 0) return 0;
  if (!d.damaged()) {  // only the summary: the data section was scanned, nothing lost
    std::cerr << "kite-mcap: warning: " << path << ": " << d.describe(r.channels()) << "\n";
    return 0;
  }
  if (lenient) {
    std::cerr << "kite-mcap: " << path << ": damaged, read leniently: " << d.describe(r.channels())
              << "\n";
    return 0;
  }
  std::cerr << "kite-mcap: " << path << ": damaged: " << d.describe(r.channels()) << "\n"
            << "kite-mcap: " << path
            << ": strict reading stops (exit 3); --lenient reads over the damage, "
               "`kite-mcap doctor` diagnoses it\n";
  return kExitDamaged;
}

// Opens for reading (a file without a valid summary is scanned). Strict: damage found
// by the scan is exit 3; lenient: reported and skipped.
int open_reader(mc::McapReader& r, const std::string& path, bool lenient) {
  mc::ReaderOptions o;
  o.allow_partial = lenient;
  mc::Status s = r.open(path, o);
  if (!s.ok()) {
    if (r.damage_report().damaged()) return report_damage(r, path, false);
    return fail(s.message);
  }
  return 0;
}

// The pre-scan of info/cat/export: every chunk, every payload of `ids` (nullptr: all).
int verify_reader(mc::McapReader& r, const std::string& path, bool lenient,
                  const std::set<uint16_t>* ids) {
  mc::VerifyOptions vo;
  vo.channel_ids = ids;
  mc::Status s = r.verify(vo);
  if (!s.ok() && !r.damage_report().damaged()) return fail(s.message);  // I/O
  return report_damage(r, path, lenient);
}

mc::Json damage_json(const mc::McapReader& r) {
  const mc::DamageReport& d = r.damage_report();
  mc::Json j;
  j["damaged"] = d.damaged();
  j["chunks_skipped"] = d.chunks_skipped;
  j["chunks_unindexed"] = d.chunks_unindexed;
  j["bytes_unread"] = d.bytes_unread;
  j["messages_skipped"] = d.total_messages_skipped();
  j["messages_skipped_by_topic"] = Json::object();
  for (const auto& kv : d.messages_skipped) {
    auto it = r.channels().find(kv.first);
    j["messages_skipped_by_topic"][it == r.channels().end() ? "channel " + std::to_string(kv.first)
                                                            : it->second.topic] = kv.second;
  }
  j["issues"] = Json::object();
  for (const auto& kv : d.counts) j["issues"][mc::issue_kind_name(kv.first)] = kv.second;
  if (const mc::Issue* f = d.first()) {
    j["first"] = {{"offset", f->offset}, {"record", f->record}, {"message", f->message}};
  }
  return j;
}

int cmd_info(const std::string& path, bool as_json, bool lenient) {
  mc::McapReader r;
  if (int rc = open_reader(r, path, lenient)) return rc;
  if (int rc = verify_reader(r, path, lenient, nullptr)) return rc;
  const mc::Statistics& st = r.statistics();
  const double duration =
      st.message_count > 0 ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9
                           : 0.0;
  struct Comp {
    uint64_t chunks = 0, compressed = 0, uncompressed = 0;
  };
  std::map<std::string, Comp> comps;
  for (const mc::ChunkIndex& ci : r.chunk_indexes()) {
    Comp& c = comps[ci.compression.empty() ? "none" : ci.compression];
    ++c.chunks;
    c.compressed += ci.compressed_size;
    c.uncompressed += ci.uncompressed_size;
  }
  auto rate = [&](uint64_t n) { return duration > 0.0 ? static_cast<double>(n) / duration : 0.0; };
  auto count_of = [&](uint16_t id) {
    auto it = st.channel_message_counts.find(id);
    return it == st.channel_message_counts.end() ? uint64_t{0} : it->second;
  };
  if (as_json) {
    Json j;
    j["file"] = path;
    j["library"] = r.header().library;
    j["profile"] = r.header().profile;
    j["summary"] = r.summary_used();
    j["messages"] = st.message_count;
    j["start_ns"] = st.message_start_time;
    j["end_ns"] = st.message_end_time;
    j["duration_s"] = duration;
    j["chunks"] = r.chunk_indexes().size();
    j["compression"] = Json::object();
    for (const auto& kv : comps) {
      j["compression"][kv.first] = {{"chunks", kv.second.chunks},
                                    {"compressed_bytes", kv.second.compressed},
                                    {"uncompressed_bytes", kv.second.uncompressed}};
    }
    j["channels"] = Json::array();
    for (const auto& kv : r.channels()) {
      const mc::Channel& ch = kv.second;
      auto sc = r.schemas().find(ch.schema_id);
      j["channels"].push_back(
          {{"id", ch.id},
           {"topic", ch.topic},
           {"schema", sc == r.schemas().end() ? "" : sc->second.name},
           {"schema_encoding", sc == r.schemas().end() ? "" : sc->second.encoding},
           {"message_encoding", ch.message_encoding},
           {"messages", count_of(ch.id)},
           {"rate_hz", rate(count_of(ch.id))},
           {"metadata", ch.metadata}});
    }
    j["schemas"] = r.schemas().size();
    j["attachments"] = st.attachment_count;
    j["metadata"] = st.metadata_count;
    j["problems"] = Json::array();
    for (const mc::Status& p : r.problems()) j["problems"].push_back(p.message);
    j["damage"] = damage_json(r);
    std::cout << safe_dump(j, 2) << "\n";
    return 0;
  }
  std::printf("library:     %s\n", r.header().library.c_str());
  std::printf("profile:     %s\n", r.header().profile.c_str());
  if (!r.summary_used()) {
    std::printf("summary:     none (counts from a linear scan; kite-mcap recover adds one)\n");
  }
  std::printf("messages:    %" PRIu64 "\n", st.message_count);
  std::printf("duration:    %.3fs\n", duration);
  if (st.message_count > 0) {
    std::printf("start:       %s\n", format_time(st.message_start_time).c_str());
    std::printf("end:         %s\n", format_time(st.message_end_time).c_str());
  }
  std::printf("compression:\n");
  for (const auto& kv : comps) {
    const Comp& c = kv.second;
    std::printf("\t%s: [%" PRIu64 "/%zu chunks] [%s/%s (%.2f%%)]", kv.first.c_str(), c.chunks,
                r.chunk_indexes().size(), human_bytes(static_cast<double>(c.uncompressed)).c_str(),
                human_bytes(static_cast<double>(c.compressed)).c_str(),
                c.uncompressed > 0 ? 100.0 * (1.0 - static_cast<double>(c.compressed) /
                                                        static_cast<double>(c.uncompressed))
                                   : 0.0);
    if (duration > 0.0) {
      std::printf(" [%s/sec]", human_bytes(static_cast<double>(c.compressed) / duration).c_str());
    }
    std::printf("\n");
  }
  std::printf("chunks:      %zu\n", r.chunk_indexes().size());
  std::printf("channels:\n");
  size_t width = 0;
  for (const auto& kv : r.channels()) width = std::max(width, kv.second.topic.size());
  for (const auto& kv : r.channels()) {
    const mc::Channel& ch = kv.second;
    auto sc = r.schemas().find(ch.schema_id);
    std::printf("\t(%u) %-*s %8" PRIu64 " msgs (%.2f Hz)   : %s [%s/%s]\n", ch.id,
                static_cast<int>(width), ch.topic.c_str(), count_of(ch.id), rate(count_of(ch.id)),
                sc == r.schemas().end() ? "<no schema>" : sc->second.name.c_str(),
                sc == r.schemas().end() ? "" : sc->second.encoding.c_str(),
                ch.message_encoding.c_str());
  }
  std::printf("schemas:     %zu\n", r.schemas().size());
  std::printf("attachments: %u\n", st.attachment_count);
  std::printf("metadata:    %u\n", st.metadata_count);
  if (r.damage_report().damaged()) {
    const mc::DamageReport& d = r.damage_report();
    std::printf("damaged:     %" PRIu64 " chunks and %" PRIu64
                " messages skipped (counts above: what was readable)\n",
                d.chunks_skipped, d.total_messages_skipped());
  }
  return 0;
}

// Resolves --topic names to channel ids; empty list = every channel.
int select_channels(const mc::McapReader& r, const std::vector<std::string>& topics,
                    std::set<uint16_t>& ids) {
  if (topics.empty()) {
    for (const auto& kv : r.channels()) ids.insert(kv.first);
    return 0;
  }
  for (const std::string& t : topics) {
    bool found = false;
    for (const auto& kv : r.channels()) {
      if (kv.second.topic == t) {
        ids.insert(kv.first);
        found = true;
      }
    }
    if (!found) {
      std::string all;
      for (const auto& kv : r.channels()) all += (all.empty() ? "" : ", ") + kv.second.topic;
      return fail("no topic '" + t + "' in the file (topics: " + all + ")");
    }
  }
  return 0;
}

// Per-channel decoders, built on first use.
class Decoders {
 public:
  // Returns nullptr and sets `err` if the channel cannot be decoded.
  const mc::ChannelDecoder* get(const mc::MessageView& m, std::string& err) {
    auto it = dec_.find(m.channel_id);
    if (it == dec_.end()) {
      auto d = std::make_unique<mc::ChannelDecoder>();
      mc::Status s;
      if (m.channel == nullptr) {
        s = mc::Status::error("channel " + std::to_string(m.channel_id) +
                              " is not defined in the file");
      } else if (m.schema == nullptr) {
        s = mc::Status::error("topic '" + m.channel->topic + "' has no schema");
      } else {
        s = d->init(*m.schema, m.channel->message_encoding);
      }
      it = dec_.emplace(m.channel_id, s.ok() ? std::move(d) : nullptr).first;
      errs_[m.channel_id] = s.message;
    }
    err = errs_[m.channel_id];
    return it->second.get();
  }

 private:
  std::map<uint16_t, std::unique_ptr<mc::ChannelDecoder>> dec_;
  std::map<uint16_t, std::string> errs_;
};

int cmd_cat(const std::string& path, const std::vector<std::string>& topics, uint64_t limit,
            const std::string& order, bool lenient) {
  mc::McapReader r;
  if (int rc = open_reader(r, path, lenient)) return rc;
  std::set<uint16_t> ids;
  if (int rc = select_channels(r, topics, ids)) return rc;
  if (int rc = verify_reader(r, path, lenient, &ids)) return rc;
  Decoders decoders;
  uint64_t n = 0;
  std::string error;
  bool damaged = false;
  mc::Status s = r.read_messages(
      [&](const mc::MessageView& m) {
        if (limit > 0 && n >= limit) return false;
        if (r.flagged(m)) return true;  // undecodable, counted by verify (lenient)
        std::string err;
        const mc::ChannelDecoder* d = decoders.get(m, err);
        if (d == nullptr) {
          error = err;
          return false;
        }
        Json data;
        mc::Status ds = d->decode(m.data, static_cast<size_t>(m.size), data);
        if (!ds.ok()) {
          if (r.report_undecodable(m, ds.message).ok()) return true;  // lenient: skipped
          damaged = true;
          return false;
        }
        Json line;
        line["topic"] = m.channel->topic;
        line["log_time"] = m.log_time;
        line["publish_time"] = m.publish_time;
        line["sequence"] = m.sequence;
        line["data"] = std::move(data);
        std::cout << safe_dump(line) << "\n";
        ++n;
        return true;
      },
      order == "file" ? mc::ReadOrder::kFile : mc::ReadOrder::kLogTime, &ids);
  std::cout.flush();
  if (!error.empty()) return fail(path + ": " + error);
  if (damaged || (!s.ok() && r.damage_report().damaged())) return report_damage(r, path, lenient);
  if (!s.ok()) return fail(s.message);
  return 0;
}

void flatten(const Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, const Json*>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) {
      flatten(j[i], prefix + "[" + std::to_string(i) + "]", out);
    }
  } else {
    out.emplace_back(prefix, &j);
  }
}

std::string csv_cell(const Json& v) {
  if (v.is_null()) return "nan";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return v.dump();
}

int cmd_export(const std::string& path, const std::string& topic, const std::string& out_path,
               bool lenient) {
  mc::McapReader r;
  if (int rc = open_reader(r, path, lenient)) return rc;
  std::set<uint16_t> ids;
  if (int rc = select_channels(r, {topic}, ids)) return rc;
  if (int rc = verify_reader(r, path, lenient, &ids)) return rc;
  Decoders decoders;
  bool damaged = false;
  // Pass 1: the union of columns (sequences may change length between samples).
  std::vector<std::string> columns;
  std::map<std::string, size_t> col_index;
  std::string error;
  // False to stop; `data` stays null for a message skipped over damage (lenient).
  auto decode = [&](const mc::MessageView& m, Json& data) {
    if (r.flagged(m)) return true;
    std::string err;
    const mc::ChannelDecoder* d = decoders.get(m, err);
    if (d == nullptr) {
      error = err;
      return false;
    }
    mc::Status ds = d->decode(m.data, static_cast<size_t>(m.size), data);
    if (!ds.ok()) {
      data = Json();
      if (r.report_undecodable(m, ds.message).ok()) return true;
      damaged = true;
      return false;
    }
    return true;
  };
  mc::Status s = r.read_messages(
      [&](const mc::MessageView& m) {
        Json data;
        if (!decode(m, data)) return false;
        if (data.is_null()) return true;
        std::vector<std::pair<std::string, const Json*>> flat;
        flatten(data, "", flat);
        // A column first seen in this sample goes right after its predecessor in the
        // sample, so columns stay in declaration order when sequences grow.
        size_t prev = 0;
        bool have_prev = false;
        for (const auto& kv : flat) {
          auto it = col_index.find(kv.first);
          if (it == col_index.end()) {
            const size_t at = have_prev ? prev + 1 : 0;
            columns.insert(columns.begin() + static_cast<long>(at), kv.first);
            for (size_t k = at; k < columns.size(); ++k) col_index[columns[k]] = k;
            prev = at;
          } else {
            prev = it->second;
          }
          have_prev = true;
        }
        return true;
      },
      mc::ReadOrder::kLogTime, &ids);
  if (!error.empty()) return fail(path + ": " + error);
  if (damaged || (!s.ok() && r.damage_report().damaged())) return report_damage(r, path, lenient);
  if (!s.ok()) return fail(s.message);

  std::ofstream file;
  std::ostream* out = &std::cout;
  if (out_path != "-") {
    file.open(out_path, std::ios::trunc);
    if (!file) return fail(out_path + ": cannot create");
    out = &file;
  }
  *out << "log_time,publish_time,sequence";
  for (const std::string& c : columns) *out << "," << c;
  *out << "\n";
  uint64_t rows = 0;
  std::vector<std::string> cells(columns.size());
  s = r.read_messages(
      [&](const mc::MessageView& m) {
        Json data;
        if (!decode(m, data)) return false;
        if (data.is_null()) return true;
        std::vector<std::pair<std::string, const Json*>> flat;
        flatten(data, "", flat);
        for (std::string& c : cells) c.clear();
        for (const auto& kv : flat) cells[col_index[kv.first]] = csv_cell(*kv.second);
        *out << m.log_time << "," << m.publish_time << "," << m.sequence;
        for (const std::string& c : cells) *out << "," << c;
        *out << "\n";
        ++rows;
        return true;
      },
      mc::ReadOrder::kLogTime, &ids);
  if (!error.empty()) return fail(path + ": " + error);
  if (damaged || (!s.ok() && r.damage_report().damaged())) return report_damage(r, path, lenient);
  if (!s.ok()) return fail(s.message);
  out->flush();
  if (!*out) return fail(out_path + ": write failed");
  std::cerr << "kite-mcap: exported " << rows << " rows x " << columns.size() + 3 << " columns of "
            << topic;
  if (r.damage_report().damaged()) {
    std::cerr << " (" << r.damage_report().total_messages_skipped() << " messages and "
              << r.damage_report().chunks_skipped << " chunks of the file skipped over damage)";
  }
  std::cerr << "\n";
  return 0;
}

int cmd_recover(const std::string& in, const std::string& out, const std::string& compression,
                uint64_t chunk_size) {
  mc::WriterOptions o;
  if (!mc::parse_compression(compression, o.compression)) {
    std::cerr << "kite-mcap: --compression: '" << compression
              << "' is not one of none, lz4, zstd\n";
    return kExitUsage;
  }
  o.chunk_size = chunk_size;
  if (std::string bad = o.validate(); !bad.empty()) {
    std::cerr << "kite-mcap: --chunk-size: " << bad << "\n";
    return kExitUsage;
  }
  mc::RecoverReport rep;
  mc::Status s = mc::recover(in, out, o, &rep);
  for (const std::string& p : rep.problems) std::cerr << "kite-mcap: " << in << ": " << p << "\n";
  if (!s.ok()) return fail(s.message);
  std::printf("recovered %" PRIu64 " messages (%" PRIu64 " loose) from %" PRIu64
              " chunks; dropped %" PRIu64 " damaged chunks and %" PRIu64 " trailing bytes -> %s\n",
              rep.messages, rep.loose_messages, rep.chunks_salvaged, rep.chunks_dropped,
              rep.bytes_dropped, out.c_str());
  return 0;
}

int cmd_doctor(const std::string& path) {
  std::vector<std::string> problems;
  mc::Status s = mc::check_file(path, problems);
  if (!s.ok()) return fail(s.message);
  // Also decode every message, which validates the schemas against the payloads.
  mc::McapReader r;
  mc::ReaderOptions o;
  o.allow_partial = true;
  if (r.open(path, o).ok()) {
    Decoders decoders;
    std::map<uint16_t, uint64_t> bad;
    std::map<uint16_t, std::string> first;
    r.read_messages([&](const mc::MessageView& m) {
      std::string err;
      const mc::ChannelDecoder* d = decoders.get(m, err);
      if (d == nullptr) {
        if (first.emplace(m.channel_id, err).second) ++bad[m.channel_id];
        return true;
      }
      Json j;
      mc::Status ds = d->decode(m.data, static_cast<size_t>(m.size), j);
      if (!ds.ok()) {
        ++bad[m.channel_id];
        first.emplace(m.channel_id, ds.message);
      }
      return true;
    });
    for (const auto& kv : first) {
      const mc::Channel* ch = r.channels().count(kv.first) ? &r.channels().at(kv.first) : nullptr;
      problems.push_back("topic '" + (ch ? ch->topic : std::to_string(kv.first)) + "': " +
                         std::to_string(bad[kv.first]) + " messages not decodable: " + kv.second);
    }
  }
  for (const std::string& p : problems) std::printf("%s: %s\n", path.c_str(), p.c_str());
  if (!problems.empty()) return kExitBadFile;
  std::printf("%s: ok\n", path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kite-mcap: inspect, decode, export, recover and validate MCAP recordings"};
  app.require_subcommand(1);
  std::string file, topic, out, in, compression = "zstd", order = "log";
  std::vector<std::string> topics;
  bool as_json = false, lenient = false;
  const char* lenient_help =
      "read over damage (skipped chunks and messages counted on stderr, exit 0) instead of "
      "failing with exit 3";
  uint64_t limit = 0, chunk_size = 1024 * 1024;

  CLI::App* info = app.add_subcommand("info", "topics, types, message counts, rates, duration");
  info->add_option("file", file, "MCAP file")->required();
  info->add_flag("--json", as_json, "machine-readable output");
  info->add_flag("--lenient", lenient, lenient_help);

  CLI::App* cat = app.add_subcommand("cat", "decoded messages as JSON lines");
  cat->add_option("file", file, "MCAP file")->required();
  cat->add_option("--topic,-t", topics, "topic(s) to print (default: all)");
  cat->add_option("--limit,-n", limit, "stop after N messages (0: all)")
      ->check(CLI::NonNegativeNumber);  // on the text: "-1" would convert to 2^64-1
  cat->add_flag("--lenient", lenient, lenient_help);
  cat->add_option("--order", order, "log (log-time order) or file")
      ->check(CLI::IsMember({"log", "file"}));

  CLI::App* exp = app.add_subcommand("export", "one topic as CSV, nested fields flattened");
  exp->add_option("file", file, "MCAP file")->required();
  exp->add_option("--topic,-t", topic, "topic to export")->required();
  exp->add_option("--csv", out, "output CSV file (- for stdout)")->required();
  exp->add_flag("--lenient", lenient, lenient_help);

  CLI::App* rec =
      app.add_subcommand("recover", "rewrite a damaged/unfinished file with a valid summary");
  rec->add_option("in", in, "damaged MCAP file")->required();
  rec->add_option("out", out, "output MCAP file")->required();
  rec->add_option("--compression", compression, "none, lz4 or zstd (default zstd)");
  rec->add_option("--chunk-size", chunk_size, "chunk size in bytes (default 1 MiB)")
      ->check(CLI::Range(mc::WriterOptions::kMinChunkSize, mc::WriterOptions::kMaxChunkSize));

  CLI::App* doc =
      app.add_subcommand("doctor", "validate magic, CRCs, indexes, summary and payloads");
  doc->add_option("file", file, "MCAP file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  try {
    if (info->parsed()) return cmd_info(file, as_json, lenient);
    if (cat->parsed()) return cmd_cat(file, topics, limit, order, lenient);
    if (exp->parsed()) return cmd_export(file, topic, out, lenient);
    if (rec->parsed()) return cmd_recover(in, out, compression, chunk_size);
    if (doc->parsed()) return cmd_doctor(file);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what());
  }
  return kExitUsage;
}
