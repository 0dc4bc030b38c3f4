// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1",
// github.com/foxglove/ws-protocol docs/spec.md), the part kite-viewer speaks: the server
// sends serverInfo, advertise and status (JSON text frames) and Message Data (binary:
// opcode 0x01, u32 subscription id, u64 timestamp [ns], payload; little-endian); the
// client sends subscribe and unsubscribe. Pure: strings and bytes in and out, no sockets.
//
//   std::string info = server_info_json("kite-viewer 0.1", "1703170000");
//   std::string adv = advertise_json(channels);
//   ClientRequest req;
//   std::string err = parse_client_text(text, &req);   // "" or what is wrong
//   uint8_t prefix[kMessageDataPrefixSize];
//   write_message_data_prefix(subscription_id, stamp_ns, prefix);
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kite::viewer {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr uint8_t kOpMessageData = 0x01;
inline constexpr size_t kMessageDataPrefixSize = 1 + 4 + 8;

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

struct Channel {
  uint32_t id = 0;
  std::string topic;            // "kite/state", or "json/kite/state" for a JSON twin
  std::string encoding;         // "cdr" or "json"
  std::string schema_name;      // fully scoped type name, "kite_msgs::KiteState"
  std::string schema;           // the bundled IDL text (omgidl) or a JSON schema
  std::string schema_encoding;  // "omgidl" or "jsonschema"
};

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string status_json(StatusLevel level, const std::string& message);

struct Subscription {
  uint32_t id = 0;          // chosen by the client
  uint32_t channel_id = 0;  // from the advertise
};

struct ClientRequest {
  enum class Op { kSubscribe, kUnsubscribe } op = Op::kSubscribe;
  std::vector<Subscription> subscriptions;  // kSubscribe
  std::vector<uint32_t> unsubscribe_ids;    // kUnsubscribe
};

// Parses one text frame of the client. "" on success; else the problem, for a status
// message to the client (not JSON, no "op", an op this server does not support, a field of
// the wrong type or out of the u32 range).
std::string parse_client_text(const std::string& text, ClientRequest* out);

void write_message_data_prefix(uint32_t subscription_id, uint64_t timestamp_ns,
                               uint8_t out[kMessageDataPrefixSize]);

}  // namespace kite::viewer
