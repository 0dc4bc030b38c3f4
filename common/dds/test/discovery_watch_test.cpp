// check_writer: the topic table's writers column decides who may write a topic (the
// monitor's unexpected-writer alarm, docs/security.md).
#include "dds/discovery_watch.hpp"
#include "dds/topics.hpp"

#include <gtest/gtest.h>

namespace kite::dds {
namespace {

TEST(CheckWriter, OnlyTheTableWritersAreExpected) {
  EXPECT_EQ(check_writer("steering/command", "kite_msgs::SteeringCommand", "tracking_loop"), "");
  EXPECT_EQ(check_writer("kite/measurement", "kite_msgs::Measurement", "sensor_acquisition"), "");
  EXPECT_EQ(check_writer("guidance/heading_command", "kite_msgs::HeadingCommand", "mpc_guidance"),
            "");
  EXPECT_EQ(check_writer("system/health", "kite_msgs::Health", "estimator"), "");
  // replay may write every topic (kAnyTopicWriters).
  EXPECT_EQ(check_writer("steering/command", "kite_msgs::SteeringCommand", "replay"), "");

  const std::string e =
      check_writer("steering/command", "kite_msgs::SteeringCommand", "insecure_rogue_test_only");
  EXPECT_NE(e.find("insecure_rogue_test_only"), std::string::npos) << e;
  EXPECT_NE(e.find("tracking_loop"), std::string::npos) << e;
  EXPECT_NE(check_writer("steering/command", "kite_msgs::SteeringCommand", "monitor"), "");
  EXPECT_NE(check_writer("kite/state", "kite_msgs::KiteState", "mpc_guidance"), "");
  EXPECT_NE(check_writer("system/health", "kite_msgs::Health", "recorder"), "");
}

TEST(CheckWriter, AnotherTypeNameOrTopicIsUnexpected) {
  const std::string e = check_writer("kite/state", "other::KiteState", "estimator");
  EXPECT_NE(e.find("other::KiteState"), std::string::npos) << e;
  EXPECT_NE(check_writer("kite/stat", "kite_msgs::KiteState", "estimator").find("not in the topic"),
            std::string::npos);
}

// An instance identity SERVICE.INSTANCE (hot standby, swap replacement) has the grant of
// SERVICE and no other (docs/services.md "Standby and swap").
TEST(CheckWriter, AnInstanceIdentityHasTheGrantOfItsService) {
  EXPECT_EQ(check_writer("kite/state", "kite_msgs::KiteState", "estimator.b"), "");
  EXPECT_EQ(check_writer("steering/command", "kite_msgs::SteeringCommand", "tracking_loop.c"), "");
  EXPECT_NE(check_writer("steering/command", "kite_msgs::SteeringCommand", "estimator.b"), "");
  EXPECT_NE(check_writer("kite/state", "kite_msgs::KiteState", "estimatorx.b"), "");
  EXPECT_NE(check_writer("kite/state", "kite_msgs::KiteState", "monitor.estimator"), "");
}

TEST(TopicTable, EveryTopicHasAWriter) {
  for (const TopicSpec& t : kAllTopics) EXPECT_STRNE(t.writers, "") << t.name;
}

}  // namespace
}  // namespace kite::dds
