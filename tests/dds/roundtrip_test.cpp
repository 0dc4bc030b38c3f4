// Every kite_msgs type survives PubSubType serialize -> deserialize with non-trivial
// values, and every registry topic names the type it carries.
#include "dds/messages.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

namespace {

using namespace kite_msgs;  // NOLINT(google-build-using-namespace): test of the generated types

template <class T, class P>
T roundtrip(const T& in) {
  P type;
  const uint32_t size = type.getSerializedSizeProvider(const_cast<T*>(&in))();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(const_cast<T*>(&in), &payload));
  EXPECT_LE(payload.length, size);
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  EXPECT_FALSE(out == T{}) << "test values must be non-trivial";
  return out;
}

Header header(uint64_t k) {
  Header h;
  h.stamp_ns(1765700000123456789ull + k);
  h.seq(4000000000ull + k);  // beyond 32 bits
  h.publish_stamp_ns(1765700000123999999ull + k);
  return h;
}

TEST(Roundtrip, Header) {
  const Header in = header(1);
  const Header out = roundtrip<Header, HeaderPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_EQ(out.seq(), 4000000001ull);
}

TEST(Roundtrip, Measurement) {
  Measurement in;
  in.header(header(2));
  in.frame_seq(77);
  in.theta(0.7123);
  in.phi(-0.3456);
  in.r(151.25);
  in.line_force(3456.5);
  in.reel_speed(0.31);
  in.theta_valid(true);
  in.phi_valid(false);
  in.r_valid(true);
  in.line_force_valid(true);
  in.reel_speed_valid(false);
  const auto out = roundtrip<Measurement, MeasurementPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_DOUBLE_EQ(out.phi(), -0.3456);
  EXPECT_FALSE(out.phi_valid());
  EXPECT_EQ(out.header().stamp_ns(), in.header().stamp_ns());
}

TEST(Roundtrip, KiteState) {
  KiteState in;
  in.header(header(3));
  in.theta(0.5);
  in.phi(0.25);
  in.r(180.0);
  in.theta_dot(-0.1);
  in.phi_dot(0.15);
  in.r_dot(0.3);
  in.gamma(-2.9);
  in.v_theta_phi(24.5);
  in.quality(0.875f);
  in.status(ESTIMATE_DEGRADED);
  const auto out = roundtrip<KiteState, KiteStatePubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_EQ(out.status(), ESTIMATE_DEGRADED);
}

ModelParams params() {
  ModelParams p;
  p.K(-2.1);
  p.t_d(0.55);
  p.v(26.0);
  p.r(160.5);
  return p;
}

TEST(Roundtrip, ModelParameters) {
  ModelParameters in;
  in.header(header(4));
  in.params(params());
  in.quality(0.5f);
  in.update_count(12);
  in.valid(true);
  const auto out = roundtrip<ModelParameters, ModelParametersPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_DOUBLE_EQ(out.params().t_d(), 0.55);
}

TEST(Roundtrip, ReferencePathAtItsBound) {
  ReferencePath in;
  in.header(header(5));
  in.path_id(3);
  in.version(9);
  in.ts(0.01);
  in.omega(0.45);
  in.params(params());
  for (std::size_t i = 0; i < kite::dds::kMaxPathPoints; ++i) {
    PathPoint p;
    const double s = 2.0 * M_PI * static_cast<double>(i) / kite::dds::kMaxPathPoints;
    p.theta(0.6 + 0.1 * std::sin(2 * s));
    p.phi(0.4 * std::sin(s));
    p.gamma(std::atan2(std::cos(s), std::cos(2 * s)));
    in.points().push_back(p);
  }
  const auto out = roundtrip<ReferencePath, ReferencePathPubSubType>(in);
  EXPECT_EQ(out, in);
  ASSERT_EQ(out.points().size(), kite::dds::kMaxPathPoints);
  EXPECT_DOUBLE_EQ(out.points()[1234].gamma(), in.points()[1234].gamma());
  // The full-bound sample fits the advertised maximum size.
  EXPECT_LE(ReferencePathPubSubType().getSerializedSizeProvider(&in)(),
            ReferencePathPubSubType().m_typeSize);
}

TEST(Roundtrip, TrackingLimits) {
  TrackingLimits in;
  in.header(header(6));
  in.c0(-0.83);
  in.l_r(0.89);
  in.l_m(2.5);
  in.b_e(0.8);
  in.delta_k_rel(0.2);
  in.delta_t_d_rel(0.2);
  in.robust_stability_margin(0.12);
  in.robust_performance_margin(0.03);
  in.valid(true);
  const auto out = roundtrip<TrackingLimits, TrackingLimitsPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_DOUBLE_EQ(out.c0(), -0.83);
}

TEST(Roundtrip, HeadingCommand) {
  HeadingCommand in;
  in.header(header(7));
  in.gamma_cmd(1.25);
  in.reference_index(321);
  in.path_version(9);
  for (int i = 0; i < 60; ++i) {
    LineAngles a;
    a.theta(0.5 + 0.001 * i);
    a.phi(-0.2 + 0.002 * i);
    in.delay_prediction().push_back(a);
  }
  for (int i = 0; i < 30; ++i) {
    LineAngles a;
    a.theta(0.6 - 0.001 * i);
    a.phi(0.1 * i);
    in.predicted_trajectory().push_back(a);
    in.u_opt().push_back(0.01 * i);
    in.du_opt().push_back(-0.001 * i);
  }
  SolverStats st;
  st.status(SOLVER_MAX_ITERATIONS);
  st.iterations(25);
  st.primal_residual(1e-7);
  st.dual_residual(2e-8);
  st.duality_gap(3e-9);
  st.cost(12.5);
  st.solve_time_us(850);
  in.solver(st);
  const auto out = roundtrip<HeadingCommand, HeadingCommandPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_EQ(out.predicted_trajectory().size(), 30u);
  EXPECT_EQ(out.solver().status(), SOLVER_MAX_ITERATIONS);
  EXPECT_DOUBLE_EQ(out.du_opt()[29], -0.029);
}

TEST(Roundtrip, SteeringCommand) {
  SteeringCommand in;
  in.header(header(8));
  in.delta(-0.12);
  in.mode(STEERING_FALLBACK);
  in.gamma_cmd(0.3);
  in.gamma_predicted(0.28);
  const auto out = roundtrip<SteeringCommand, SteeringCommandPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_EQ(out.mode(), STEERING_FALLBACK);
}

TEST(Roundtrip, SimTruth) {
  SimTruth in;
  in.header(header(9));
  in.sim_time(12.34);
  in.theta(0.61);
  in.phi(-0.11);
  in.r(150.2);
  in.gamma(2.2);
  in.v(27.5);
  in.p_GK_G_x(120.0);
  in.p_GK_G_y(-16.4);
  in.p_GK_G_z(85.9);
  in.k_effective(-1.95);
  in.t_d_effective(0.48);
  in.tether_force(4100.0);
  in.delta_applied(0.05);
  const auto out = roundtrip<SimTruth, SimTruthPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_DOUBLE_EQ(out.p_GK_G_z(), 85.9);
}

TEST(Roundtrip, Health) {
  Health in;
  in.header(header(10));
  in.service("mpc_guidance");
  in.state(SERVICE_DEGRADED);
  for (const char* t : {"kite/state", "guidance/reference_path"}) {
    TopicDeadlineCount c;
    c.topic(t);
    c.missed_deadlines(in.deadlines().size() + 3);
    in.deadlines().push_back(c);
  }
  in.cycles(123456);
  in.cycle_time_p50_us(310);
  in.cycle_time_p99_us(1900);
  in.cycle_time_max_us(9000);
  in.rejected_inputs(2);
  in.rejected_frames(5);
  in.text("kite/state: 2 missed deadlines, following last plan");
  const auto out = roundtrip<Health, HealthPubSubType>(in);
  EXPECT_EQ(out, in);
  EXPECT_STREQ(out.deadlines()[1].topic().c_str(), "guidance/reference_path");
  EXPECT_EQ(out.deadlines()[1].missed_deadlines(), 4u);
  EXPECT_STREQ(out.service().c_str(), "mpc_guidance");
}

// The registry and the generated types agree on every type name.
TEST(Registry, TopicTypeNamesMatchGeneratedTypes) {
  using kite::dds::find_topic;
  EXPECT_EQ(std::string(find_topic("kite/measurement")->type_name),
            MeasurementPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("kite/state")->type_name), KiteStatePubSubType().getName());
  EXPECT_EQ(std::string(find_topic("model/parameters")->type_name),
            ModelParametersPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("guidance/reference_path")->type_name),
            ReferencePathPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("guidance/limits")->type_name),
            TrackingLimitsPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("guidance/heading_command")->type_name),
            HeadingCommandPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("steering/command")->type_name),
            SteeringCommandPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("sim/truth")->type_name), SimTruthPubSubType().getName());
  EXPECT_EQ(std::string(find_topic("system/health")->type_name), HealthPubSubType().getName());
  EXPECT_EQ(find_topic("kite/nope"), nullptr);
}

// 100 Hz topics stay unkeyed and bounded (what data-sharing needs; fastddsgen 2.3 counts
// a type with an enum as unbounded, hence octet constants). The fixed-size ones are also
// plain: zero-copy loans possible.
TEST(Registry, PeriodicTypesAreUnkeyedAndBounded) {
  EXPECT_FALSE(MeasurementPubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(KiteStatePubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(HeadingCommandPubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(SteeringCommandPubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(SimTruthPubSubType().m_isGetKeyDefined);
  EXPECT_TRUE(MeasurementPubSubType().is_bounded());
  EXPECT_TRUE(KiteStatePubSubType().is_bounded());
  EXPECT_TRUE(HeadingCommandPubSubType().is_bounded());
  EXPECT_TRUE(SteeringCommandPubSubType().is_bounded());
  EXPECT_TRUE(SimTruthPubSubType().is_bounded());
  EXPECT_TRUE(MeasurementPubSubType().is_plain());
  EXPECT_TRUE(KiteStatePubSubType().is_plain());
  EXPECT_TRUE(SteeringCommandPubSubType().is_plain());
  EXPECT_TRUE(SimTruthPubSubType().is_plain());
}

TEST(Registry, QosOfEachKind) {
  kite::dds::DdsSettings s;
  namespace f = eprosima::fastdds::dds;
  const auto pw = kite::dds::writer_qos(kite::dds::kKiteState, s);
  const auto pr = kite::dds::reader_qos(kite::dds::kKiteState, s);
  EXPECT_EQ(pw.reliability().kind, f::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(pr.reliability().kind, f::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(pw.durability().kind, f::VOLATILE_DURABILITY_QOS);
  // Readers of EXCLUSIVE topics keep 2 (issue 14, topics.cpp); the others keep-last 1.
  EXPECT_EQ(pr.history().depth, 2);
  EXPECT_EQ(kite::dds::reader_qos(kite::dds::kMeasurement, s).history().depth, 1);
  EXPECT_EQ(pr.deadline().period.seconds, 0);
  EXPECT_EQ(pr.deadline().period.nanosec, 16000000u);
  EXPECT_LE(pw.deadline().period.to_ns(), pr.deadline().period.to_ns());  // offered <= requested
  const auto cw = kite::dds::writer_qos(kite::dds::kReferencePath, s);
  const auto cr = kite::dds::reader_qos(kite::dds::kReferencePath, s);
  EXPECT_EQ(cw.reliability().kind, f::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(cr.durability().kind, f::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(cr.history().depth, 2);  // exclusive (guidance/reference_path)
  EXPECT_EQ(cr.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  const auto hr = kite::dds::reader_qos(kite::dds::kHealth, s);
  EXPECT_EQ(hr.reliability().kind, f::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(hr.durability().kind, f::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(hr.history().depth, kite::dds::kHealthDepth);
}

// The sequence bounds of idl/*.idl are the constants of dds/messages.hpp (the producers'
// limits and the static_asserts of services/svc_common/convert.cpp rest on them).
TEST(IdlBounds, SequenceBoundsMatchTheConstants) {
  std::map<std::string, long> bound;  // "file:field" -> bound
  const std::regex seq(R"(sequence<\s*\w+\s*,\s*(\d+)\s*>\s*(\w+)\s*;)");
  for (const char* f : {"heading_command", "reference_path", "health", "hold_plan"}) {
    std::ifstream in(std::string(KITE_SOURCE_DIR) + "/idl/" + f + ".idl");
    ASSERT_TRUE(in) << f;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    for (std::sregex_iterator it(text.begin(), text.end(), seq), end; it != end; ++it) {
      bound[std::string(f) + ":" + (*it)[2].str()] = std::stol((*it)[1].str());
    }
  }
  namespace d = kite::dds;
  const std::map<std::string, std::size_t> want = {
      {"heading_command:delay_prediction", d::kMaxDelayPrediction},
      {"heading_command:predicted_trajectory", d::kMaxPredictedTrajectory},
      {"heading_command:u_opt", d::kMaxHorizon},
      {"heading_command:du_opt", d::kMaxHorizon},
      {"reference_path:points", d::kMaxPathPoints},
      {"health:deadlines", d::kMaxHealthTopics},
      {"hold_plan:delta", d::kMaxHoldPlanPoints}};
  EXPECT_EQ(bound.size(), want.size()) << "a bounded sequence without its constant";
  for (const auto& [k, v] : want) {
    ASSERT_EQ(bound.count(k), 1u) << k;
    EXPECT_EQ(static_cast<std::size_t>(bound[k]), v) << k;
  }
}

}  // namespace
