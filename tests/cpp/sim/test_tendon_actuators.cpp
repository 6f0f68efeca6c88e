// TendonActuators and ElastoPlasticFriction against closed forms: the first-order lag
// T_k = T_c + (T_0 - T_c) e^{-k dt / tau}, the slew limit (max_rate dt per tick), the command
// check (each kind of bad entry counted and never applied), tau = R T and the friction bound
// |R| (f0 + mu T) computed here by hand from the routing matrix, and the bristle model's
// sticking (|load| < F holds after a presliding deflection load / k) and sliding (the torque
// saturates at the bound).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dexhand/sim/tendon_actuators.hpp"

namespace dexhand::sim {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

TendonActuators make(const ActuatorParams& p) {
  return TendonActuators(hand().tendon_matrix(), hand().tension_min(), hand().tension_max(), p);
}

TEST(TendonActuators, FollowTheFirstOrderLag) {
  ActuatorParams p;
  p.time_constant = 0.01;
  p.max_rate = std::numeric_limits<double>::infinity();
  TendonActuators a = make(p);
  const double t0 = hand().tension_min()[0];
  a.command(TendonVector::Constant(11.0));
  for (int k = 1; k <= 30; ++k) {
    const TendonVector& T = a.update(1e-3);
    EXPECT_NEAR(T[0], 11.0 + (t0 - 11.0) * std::exp(-k * 1e-3 / 0.01), 1e-12) << "tick " << k;
  }
}

TEST(TendonActuators, SlewAtMaxRate) {
  ActuatorParams p;
  p.time_constant = 0.0;
  p.max_rate = 2000.0;
  TendonActuators a = make(p);
  a.command(TendonVector::Constant(50.0));
  EXPECT_NEAR(a.update(1e-3)[5], hand().tension_min()[5] + 2.0, 1e-12);  // 2000 N/s x 1 ms
  for (int k = 0; k < 30; ++k) a.update(1e-3);
  EXPECT_NEAR(a.tension()[5], 50.0, 1e-12);  // reaches T_max and stays
}

TEST(TendonActuators, CountAndNeverApplyBadEntries) {
  ActuatorParams p;
  p.time_constant = 0.0;
  p.max_rate = std::numeric_limits<double>::infinity();
  TendonActuators a = make(p);
  a.command(TendonVector::Constant(3.0));
  TendonVector bad = TendonVector::Constant(4.0);
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  bad[1] = std::numeric_limits<double>::infinity();
  bad[2] = -1.0;
  bad[3] = 1e6;
  const TendonVector& applied = a.command(bad);
  EXPECT_EQ(applied[0], 3.0);  // the previous command of that tendon
  EXPECT_EQ(applied[1], 3.0);
  EXPECT_EQ(applied[2], 0.0);
  EXPECT_EQ(applied[3], hand().tension_max()[3]);
  EXPECT_EQ(applied[4], 4.0);
  const CommandCounters& c = a.counters();
  EXPECT_EQ(c.nonfinite, 2);
  EXPECT_EQ(c.negative, 1);
  EXPECT_EQ(c.above_max, 1);
  EXPECT_EQ(c.total(), 4);
  EXPECT_EQ(c.commands, 2);
  EXPECT_EQ(c.rejected_commands, 1);
  EXPECT_EQ(c.per_tendon[0], 1);
  EXPECT_EQ(c.per_tendon[4], 0);
  EXPECT_TRUE(a.update(1e-3).allFinite());
}

TEST(TendonActuators, TorqueIsRTAndFrictionIsAbsRTimesTheTendonFriction) {
  ActuatorParams p;
  p.time_constant = 0.0;
  TendonActuators a = make(p);
  TendonVector T;
  for (int i = 0; i < kNumTendons; ++i) T[i] = 1.0 + 0.5 * i;
  a.command(T);
  p.max_rate = std::numeric_limits<double>::infinity();
  TendonActuators b = make(p);
  b.command(T);
  b.update(1e-3);
  JointVector tau, friction;
  b.torque_and_friction(tau, friction);
  const TendonMatrix& R = hand().tendon_matrix();
  for (int j = 0; j < kNumJoints; ++j) {
    double t = 0.0, f = 0.0;
    for (int i = 0; i < kNumTendons; ++i) {
      t += R(j, i) * T[i];
      f += std::abs(R(j, i)) * (p.friction_offset + p.friction_coefficient * T[i]);
    }
    EXPECT_NEAR(tau[j], t, 1e-12);
    EXPECT_NEAR(friction[j], f, 1e-12);
  }
}

TEST(TendonActuators, BadParametersNameTheField) {
  ActuatorParams p;
  p.friction_coefficient = -0.1;
  try {
    make(p);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("friction_coefficient"), std::string::npos) << e.what();
  }
}

TEST(ElastoPlasticFriction, SticksBelowItsBoundAndSlidesAtIt) {
  // A joint of inertia I under a constant load, integrated with the explicit
  // (semi-implicit Euler) step Bullet uses; all joints get the same numbers.
  const double I = 1e-5, dt = 1e-3, F = 0.01;
  ElastoPlasticFriction fr(JointVector::Constant(1.0 / I), dt);
  const double k = 0.1 * I / (dt * dt);
  for (double load : {0.5 * F, 2.0 * F}) {
    ElastoPlasticFriction f = fr;
    JointVector q = JointVector::Zero(), qd = JointVector::Zero();
    for (int n = 0; n < 3000; ++n) {
      const JointVector tau = f.torque(qd, JointVector::Constant(F));
      qd += dt * (JointVector::Constant(load) + tau) / I;
      q += dt * qd;
    }
    if (load < F) {
      EXPECT_NEAR(q[0], load / k, 0.05 * load / k) << "sticks after the presliding deflection";
      EXPECT_NEAR(qd[0], 0.0, 1e-6);
    } else {
      // Slides against the Coulomb bound plus the viscous part -c qd: the terminal velocity
      // is (load - F) / c, c = 0.05 I / dt (20 rad/s), far beyond the presliding range.
      const double c = 0.05 * I / dt;
      EXPECT_NEAR(qd[0], (load - F) / c, 1e-6 * (load - F) / c);
      EXPECT_GT(q[0], 100.0 * F / k);
    }
  }
}

}  // namespace
}  // namespace dexhand::sim
