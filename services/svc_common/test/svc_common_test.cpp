// svc_common: the simulator's truth as sim/truth (every field of idl/sim_truth.idl that
// kite_sim fills, from its own member of sim::Truth).
#include <gtest/gtest.h>

#include "svc_common/convert.hpp"

namespace kite::svc {
namespace {

TEST(SimTruthConversion, EveryFieldFromItsOwnMember) {
  sim::Truth t;
  t.stamp_ns = 12'340'000'000;
  t.theta_rad = 0.1;
  t.phi_rad = -0.2;
  t.r_m = 150.5;
  t.gamma_rad = 1.25;
  t.v_theta_phi = 21.0;
  t.p_GK_G = sim::Vec3(1.0, -2.0, 3.0);
  t.K_eff = 0.75;
  t.t_d_eff = 0.31;
  t.tether_force_n = 900.0;
  t.delta_applied_m = -0.04;
  kite_msgs::SimTruth m;
  to_idl(t, 777, 42, &m);
  EXPECT_EQ(m.header().stamp_ns(), 777u);
  EXPECT_EQ(m.header().seq(), 42u);
  EXPECT_DOUBLE_EQ(m.sim_time(), 12.34);
  EXPECT_EQ(m.theta(), 0.1);
  EXPECT_EQ(m.phi(), -0.2);
  EXPECT_EQ(m.r(), 150.5);
  EXPECT_EQ(m.gamma(), 1.25);
  EXPECT_EQ(m.v(), 21.0);
  EXPECT_EQ(m.p_GK_G_x(), 1.0);
  EXPECT_EQ(m.p_GK_G_y(), -2.0);
  EXPECT_EQ(m.p_GK_G_z(), 3.0);
  EXPECT_EQ(m.k_effective(), 0.75);
  EXPECT_EQ(m.t_d_effective(), 0.31);
  EXPECT_EQ(m.tether_force(), 900.0);
  EXPECT_EQ(m.delta_applied(), -0.04);
}

}  // namespace
}  // namespace kite::svc
