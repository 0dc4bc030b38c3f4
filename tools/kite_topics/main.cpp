// kite-topics: prints the project's one topic table (common/dds/topics.hpp) for tools that
// are not C++: the keystore tool generates the governance and permissions documents from
// `kite-topics --json` (deploy/security/kite-keystore), so there is no second list.
//
//   kite-topics          one line per topic: name, type, kind, writers
//   kite-topics --json   {"topics": [{"name", "type", "kind", "writers": [...]}],
//                         "any_topic_writers": [...], "subscribe_only": [...]}
#include "dds/topics.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> words(const char* s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

const char* kind_name(kite::dds::TopicKind k) {
  switch (k) {
    case kite::dds::TopicKind::kPeriodic:
      return "periodic";
    case kite::dds::TopicKind::kConfig:
      return "config";
    case kite::dds::TopicKind::kHealth:
      return "health";
    case kite::dds::TopicKind::kCommand:
      return "command";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  const bool json = argc == 2 && std::strcmp(argv[1], "--json") == 0;
  if (argc > 2 || (argc == 2 && !json)) {
    std::fprintf(stderr, "usage: kite-topics [--json]\n");
    return 2;
  }
  if (!json) {
    for (const auto& t : kite::dds::kAllTopics) {
      std::printf("%-26s %-28s %-9s %s\n", t.name, t.type_name, kind_name(t.kind), t.writers);
    }
    return 0;
  }
  nlohmann::json j;
  j["topics"] = nlohmann::json::array();
  for (const auto& t : kite::dds::kAllTopics) {
    j["topics"].push_back({{"name", t.name},
                           {"type", t.type_name},
                           {"kind", kind_name(t.kind)},
                           {"writers", words(t.writers)},
                           {"exclusive", t.exclusive}});
  }
  j["any_topic_writers"] = words(kite::dds::kAnyTopicWriters);
  j["subscribe_only"] = words(kite::dds::kSubscribeOnly);
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
