#include "viewer/foxglove.hpp"

#include <nlohmann/json.hpp>

namespace kite::viewer {

using Json = nlohmann::json;

std::string server_info_json(const std::string& name, const std::string& session_id) {
  Json j;
  j["op"] = "serverInfo";
  j["name"] = name;
  j["capabilities"] = Json::array();
  j["metadata"] = Json::object();
  j["sessionId"] = session_id;
  return j.dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  Json list = Json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  Json j;
  j["op"] = "advertise";
  j["channels"] = std::move(list);
  // Replacement for invalid UTF-8 instead of an exception (the IDL texts are ASCII).
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string status_json(StatusLevel level, const std::string& message) {
  Json j;
  j["op"] = "status";
  j["level"] = static_cast<int>(level);
  j["message"] = message;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

namespace {

bool get_u32(const Json& j, const char* key, uint32_t* out) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer()) return false;
  if (it->is_number_unsigned()) {
    const auto v = it->get<uint64_t>();
    if (v > 0xffffffffu) return false;
    *out = static_cast<uint32_t>(v);
    return true;
  }
  const auto v = it->get<int64_t>();
  if (v < 0 || v > 0xffffffffLL) return false;
  *out = static_cast<uint32_t>(v);
  return true;
}

}  // namespace

std::string parse_client_text(const std::string& text, ClientRequest* out) {
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return "message is not JSON";
  if (!j.is_object()) return "message is not a JSON object";
  auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return "message has no string field 'op'";
  const std::string name = op->get<std::string>();
  *out = ClientRequest{};
  if (name == "subscribe") {
    out->op = ClientRequest::Op::kSubscribe;
    auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) return "subscribe: 'subscriptions' is not an array";
    for (const auto& s : *subs) {
      Subscription sub;
      if (!s.is_object() || !get_u32(s, "id", &sub.id) ||
          !get_u32(s, "channelId", &sub.channel_id)) {
        return "subscribe: each subscription needs u32 'id' and 'channelId'";
      }
      out->subscriptions.push_back(sub);
    }
    return {};
  }
  if (name == "unsubscribe") {
    out->op = ClientRequest::Op::kUnsubscribe;
    auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) return "unsubscribe: 'subscriptionIds' is not an array";
    for (const auto& v : *ids) {
      Json w{{"id", v}};
      uint32_t id = 0;
      if (!get_u32(w, "id", &id)) return "unsubscribe: subscription ids must be u32";
      out->unsubscribe_ids.push_back(id);
    }
    return {};
  }
  return "unsupported op '" + name + "' (this server: subscribe, unsubscribe)";
}

void write_message_data_prefix(uint32_t subscription_id, uint64_t timestamp_ns,
                               uint8_t out[kMessageDataPrefixSize]) {
  out[0] = kOpMessageData;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<uint8_t>(timestamp_ns >> (8 * i));
}

}  // namespace kite::viewer
