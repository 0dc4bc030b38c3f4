#include "mcap/writer.hpp"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mcap/bytes.hpp"

namespace kite::mcap {

using namespace bytes;

std::string WriterOptions::validate() const {
  if (chunk_size < kMinChunkSize || chunk_size > kMaxChunkSize) {
    return "chunk_size: " + std::to_string(chunk_size) + " bytes, allowed " +
           std::to_string(kMinChunkSize) + " .. " + std::to_string(kMaxChunkSize);
  }
  if (library.size() > 1024) return "library: longer than 1024 characters";
  if (profile.size() > 1024) return "profile: longer than 1024 characters";
  return {};
}

McapWriter::McapWriter() = default;

McapWriter::~McapWriter() {
  if (file_ != nullptr) close();
}

Status McapWriter::fail(const std::string& problem) {
  if (error_.ok()) error_ = Status::error(path_ + ": " + problem);
  return error_;
}

Status McapWriter::write_bytes(const uint8_t* p, size_t n) {
  if (n == 0) return {};
  if (std::fwrite(p, 1, n, file_) != n) {
    return fail(std::string("write failed: ") + std::strerror(errno));
  }
  pos_ += n;
  return {};
}

Status McapWriter::open(const std::string& path, const WriterOptions& options) {
  if (file_ != nullptr) return Status::error(path + ": writer already open on " + path_);
  std::string bad = options.validate();
  if (!bad.empty()) return Status::error("WriterOptions." + bad);
  options_ = options;
  path_ = path;
  error_ = {};
  pos_ = 0;
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  metadata_index_.clear();
  metadata_names_.clear();
  stats_ = {};
  chunk_records_.clear();
  chunk_records_.reserve(static_cast<size_t>(options.chunk_size + options.chunk_size / 8));
  chunk_channel_index_.clear();
  chunk_channels_used_.clear();
  chunk_messages_ = 0;
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) return Status::error(path + ": cannot create: " + std::strerror(errno));

  scratch_.clear();
  put_raw(scratch_, kMagic, kMagicSize);
  size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kHeader));
  put_string(scratch_, options_.profile);
  put_string(scratch_, options_.library);
  end_record(scratch_, at);
  data_crc_ = static_cast<uint32_t>(crc32(0L, scratch_.data(), static_cast<uInt>(scratch_.size())));
  Status s = write_buffer(scratch_);
  if (s.ok() && std::fflush(file_) != 0) s = fail("flush failed");
  return s;
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& text) {
  return add_schema(name, encoding, std::vector<uint8_t>(text.begin(), text.end()));
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::vector<uint8_t>& data) {
  if (file_ == nullptr || !error_.ok()) {
    fail("add_schema on a writer that is not open");
    return 0;
  }
  if (schemas_.size() >= 65535) {
    fail("too many schemas (65535)");
    return 0;
  }
  Schema sc;
  sc.id = static_cast<uint16_t>(schemas_.size() + 1);
  sc.name = name;
  sc.encoding = encoding;
  sc.data = data;
  scratch_.clear();
  size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kSchema));
  put_u16(scratch_, sc.id);
  put_string(scratch_, sc.name);
  put_string(scratch_, sc.encoding);
  put_u32(scratch_, static_cast<uint32_t>(sc.data.size()));
  put_raw(scratch_, sc.data.data(), sc.data.size());
  end_record(scratch_, at);
  data_crc_ =
      static_cast<uint32_t>(crc32(data_crc_, scratch_.data(), static_cast<uInt>(scratch_.size())));
  if (!write_buffer(scratch_).ok()) return 0;
  schemas_.push_back(std::move(sc));
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  return schemas_.back().id;
}

uint16_t McapWriter::add_channel(const std::string& topic, uint16_t schema_id,
                                 const std::string& message_encoding, const KeyValueMap& metadata) {
  if (file_ == nullptr || !error_.ok()) {
    fail("add_channel on a writer that is not open");
    return 0;
  }
  if (schema_id > schemas_.size()) {
    fail("add_channel '" + topic + "': unknown schema id " + std::to_string(schema_id));
    return 0;
  }
  if (channels_.size() >= 65535) {
    fail("too many channels (65535)");
    return 0;
  }
  Channel ch;
  ch.id = static_cast<uint16_t>(channels_.size() + 1);
  ch.schema_id = schema_id;
  ch.topic = topic;
  ch.message_encoding = message_encoding;
  ch.metadata = metadata;
  scratch_.clear();
  size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kChannel));
  put_u16(scratch_, ch.id);
  put_u16(scratch_, ch.schema_id);
  put_string(scratch_, ch.topic);
  put_string(scratch_, ch.message_encoding);
  put_string_map(scratch_, ch.metadata);
  end_record(scratch_, at);
  data_crc_ =
      static_cast<uint32_t>(crc32(data_crc_, scratch_.data(), static_cast<uInt>(scratch_.size())));
  if (!write_buffer(scratch_).ok()) return 0;
  channels_.push_back(std::move(ch));
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.channel_message_counts[channels_.back().id] = 0;
  chunk_channel_index_.resize(channels_.size() + 1);
  return channels_.back().id;
}

Status McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                         uint64_t publish_time_ns, const uint8_t* data, size_t size) {
  if (file_ == nullptr) return Status::error("write on a writer that is not open");
  if (!error_.ok()) return error_;
  if (channel_id == 0 || channel_id > channels_.size()) {
    return Status::error(path_ + ": write: unknown channel id " + std::to_string(channel_id));
  }
  if (chunk_messages_ > 0 && options_.chunk_duration_ns > 0) {
    uint64_t lo = std::min(chunk_start_time_, log_time_ns);
    uint64_t hi = std::max(chunk_end_time_, log_time_ns);
    if (hi - lo > options_.chunk_duration_ns) {
      Status s = close_chunk();
      if (!s.ok()) return s;
    }
  }
  uint64_t offset = chunk_records_.size();
  put_u8(chunk_records_, static_cast<uint8_t>(Opcode::kMessage));
  put_u64(chunk_records_, 2 + 4 + 8 + 8 + static_cast<uint64_t>(size));
  put_u16(chunk_records_, channel_id);
  put_u32(chunk_records_, sequence);
  put_u64(chunk_records_, log_time_ns);
  put_u64(chunk_records_, publish_time_ns);
  put_raw(chunk_records_, data, size);

  ChannelIndex& ci = chunk_channel_index_[channel_id];
  if (ci.entries.empty()) chunk_channels_used_.push_back(channel_id);
  ci.entries.push_back(log_time_ns);
  ci.entries.push_back(offset);

  if (chunk_messages_ == 0) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
  } else {
    chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
    chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  }
  ++chunk_messages_;
  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time_ns;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_records_.size() >= options_.chunk_size) return close_chunk();
  return {};
}

Status McapWriter::close_chunk() {
  if (chunk_messages_ == 0) return {};
  const uint32_t crc = static_cast<uint32_t>(
      crc32(0L, chunk_records_.data(), static_cast<uInt>(chunk_records_.size())));
  const uint8_t* records = chunk_records_.data();
  size_t records_size = chunk_records_.size();
  if (options_.compression != Compression::kNone) {
    std::string err = compressor_.compress(options_.compression, chunk_records_.data(),
                                           chunk_records_.size(), compressed_);
    if (!err.empty()) return fail(err);
    records = compressed_.data();
    records_size = compressed_.size();
  }
  const std::string comp = compression_name(options_.compression);

  ChunkIndex idx;
  idx.message_start_time = chunk_start_time_;
  idx.message_end_time = chunk_end_time_;
  idx.chunk_start_offset = pos_;
  idx.compression = comp;
  idx.compressed_size = records_size;
  idx.uncompressed_size = chunk_records_.size();

  scratch_.clear();
  size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kChunk));
  put_u64(scratch_, chunk_start_time_);
  put_u64(scratch_, chunk_end_time_);
  put_u64(scratch_, chunk_records_.size());
  put_u32(scratch_, crc);
  put_string(scratch_, comp);
  put_u64(scratch_, records_size);
  // Patch the record length to cover the records that follow the prefix.
  uint64_t content_len = scratch_.size() - at - 8 + records_size;
  for (int i = 0; i < 8; ++i) {
    scratch_[at + static_cast<size_t>(i)] = static_cast<uint8_t>(content_len >> (8 * i));
  }
  idx.chunk_length = kRecordPrefixSize + content_len;
  data_crc_ =
      static_cast<uint32_t>(crc32(data_crc_, scratch_.data(), static_cast<uInt>(scratch_.size())));
  data_crc_ = static_cast<uint32_t>(crc32(data_crc_, records, static_cast<uInt>(records_size)));
  Status s = write_buffer(scratch_);
  if (s.ok()) s = write_bytes(records, records_size);
  if (!s.ok()) return s;

  // Message indexes, one per channel, in channel-id order (deterministic files).
  std::sort(chunk_channels_used_.begin(), chunk_channels_used_.end());
  scratch_.clear();
  const uint64_t index_start = pos_;
  for (uint16_t id : chunk_channels_used_) {
    ChannelIndex& ci = chunk_channel_index_[id];
    idx.message_index_offsets[id] = index_start + scratch_.size();
    size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kMessageIndex));
    put_u16(scratch_, id);
    put_u32(scratch_, static_cast<uint32_t>(ci.entries.size() * 8));
    for (uint64_t v : ci.entries) put_u64(scratch_, v);
    end_record(scratch_, a);
    ci.entries.clear();  // keeps capacity for the next chunk
  }
  idx.message_index_length = scratch_.size();
  data_crc_ =
      static_cast<uint32_t>(crc32(data_crc_, scratch_.data(), static_cast<uInt>(scratch_.size())));
  s = write_buffer(scratch_);
  if (!s.ok()) return s;
  chunk_channels_used_.clear();
  chunk_indexes_.push_back(std::move(idx));
  ++stats_.chunk_count;
  chunk_records_.clear();
  chunk_messages_ = 0;

  if (std::fflush(file_) != 0) return fail(std::string("flush failed: ") + std::strerror(errno));
  if (options_.sync_each_chunk && ::fsync(fileno(file_)) != 0) {
    return fail(std::string("fsync failed: ") + std::strerror(errno));
  }
  return {};
}

Status McapWriter::write_metadata(const std::string& name, const KeyValueMap& metadata) {
  if (file_ == nullptr) return Status::error("write_metadata on a writer that is not open");
  if (!error_.ok()) return error_;
  scratch_.clear();
  size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kMetadata));
  put_string(scratch_, name);
  put_string_map(scratch_, metadata);
  end_record(scratch_, at);
  metadata_index_.emplace_back(pos_, scratch_.size());
  metadata_names_.push_back(name);
  ++stats_.metadata_count;
  data_crc_ =
      static_cast<uint32_t>(crc32(data_crc_, scratch_.data(), static_cast<uInt>(scratch_.size())));
  return write_buffer(scratch_);
}

Status McapWriter::flush() {
  if (file_ == nullptr) return Status::error("flush on a writer that is not open");
  if (!error_.ok()) return error_;
  return close_chunk();
}

Status McapWriter::close() {
  if (file_ == nullptr) return Status::error("close on a writer that is not open");
  Status s = error_.ok() ? close_chunk() : error_;
  if (s.ok()) {
    scratch_.clear();
    size_t at = begin_record(scratch_, static_cast<uint8_t>(Opcode::kDataEnd));
    put_u32(scratch_, data_crc_);
    end_record(scratch_, at);

    // Summary: groups by opcode, each remembered for its SummaryOffset record.
    const uint64_t summary_start = pos_ + scratch_.size();
    struct Group {
      uint8_t opcode;
      uint64_t start;
      uint64_t length;
    };
    std::vector<Group> groups;
    auto group_begin = [&](uint8_t op) { groups.push_back({op, pos_ + scratch_.size(), 0}); };
    auto group_end = [&]() {
      groups.back().length = pos_ + scratch_.size() - groups.back().start;
      if (groups.back().length == 0) groups.pop_back();
    };
    group_begin(static_cast<uint8_t>(Opcode::kSchema));
    for (const Schema& sc : schemas_) {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kSchema));
      put_u16(scratch_, sc.id);
      put_string(scratch_, sc.name);
      put_string(scratch_, sc.encoding);
      put_u32(scratch_, static_cast<uint32_t>(sc.data.size()));
      put_raw(scratch_, sc.data.data(), sc.data.size());
      end_record(scratch_, a);
    }
    group_end();
    group_begin(static_cast<uint8_t>(Opcode::kChannel));
    for (const Channel& ch : channels_) {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kChannel));
      put_u16(scratch_, ch.id);
      put_u16(scratch_, ch.schema_id);
      put_string(scratch_, ch.topic);
      put_string(scratch_, ch.message_encoding);
      put_string_map(scratch_, ch.metadata);
      end_record(scratch_, a);
    }
    group_end();
    group_begin(static_cast<uint8_t>(Opcode::kStatistics));
    {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kStatistics));
      put_u64(scratch_, stats_.message_count);
      put_u16(scratch_, stats_.schema_count);
      put_u32(scratch_, stats_.channel_count);
      put_u32(scratch_, stats_.attachment_count);
      put_u32(scratch_, stats_.metadata_count);
      put_u32(scratch_, stats_.chunk_count);
      put_u64(scratch_, stats_.message_start_time);
      put_u64(scratch_, stats_.message_end_time);
      put_u16_u64_map(scratch_, stats_.channel_message_counts);
      end_record(scratch_, a);
    }
    group_end();
    group_begin(static_cast<uint8_t>(Opcode::kChunkIndex));
    for (const ChunkIndex& ci : chunk_indexes_) {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kChunkIndex));
      put_u64(scratch_, ci.message_start_time);
      put_u64(scratch_, ci.message_end_time);
      put_u64(scratch_, ci.chunk_start_offset);
      put_u64(scratch_, ci.chunk_length);
      put_u16_u64_map(scratch_, ci.message_index_offsets);
      put_u64(scratch_, ci.message_index_length);
      put_string(scratch_, ci.compression);
      put_u64(scratch_, ci.compressed_size);
      put_u64(scratch_, ci.uncompressed_size);
      end_record(scratch_, a);
    }
    group_end();
    group_begin(static_cast<uint8_t>(Opcode::kMetadataIndex));
    for (size_t i = 0; i < metadata_index_.size(); ++i) {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kMetadataIndex));
      put_u64(scratch_, metadata_index_[i].first);
      put_u64(scratch_, metadata_index_[i].second);
      put_string(scratch_, metadata_names_[i]);
      end_record(scratch_, a);
    }
    group_end();

    const uint64_t summary_offset_start = pos_ + scratch_.size();
    for (const Group& g : groups) {
      size_t a = begin_record(scratch_, static_cast<uint8_t>(Opcode::kSummaryOffset));
      put_u8(scratch_, g.opcode);
      put_u64(scratch_, g.start);
      put_u64(scratch_, g.length);
      end_record(scratch_, a);
    }
    put_u8(scratch_, static_cast<uint8_t>(Opcode::kFooter));
    put_u64(scratch_, 8 + 8 + 4);
    put_u64(scratch_, summary_start);
    put_u64(scratch_, summary_offset_start);
    // summary_crc: from the first summary record through summary_offset_start.
    const size_t crc_from = static_cast<size_t>(summary_start - pos_);
    const uint32_t summary_crc = static_cast<uint32_t>(
        crc32(0L, scratch_.data() + crc_from, static_cast<uInt>(scratch_.size() - crc_from)));
    put_u32(scratch_, summary_crc);
    put_raw(scratch_, kMagic, kMagicSize);
    s = write_buffer(scratch_);
  }
  if (std::fflush(file_) != 0 && s.ok()) s = fail("flush failed");
  if (::fsync(fileno(file_)) != 0 && s.ok()) {
    s = fail(std::string("fsync failed: ") + std::strerror(errno));
  }
  if (std::fclose(file_) != 0 && s.ok()) s = fail("close failed");
  file_ = nullptr;
  return s;
}

}  // namespace kite::mcap
