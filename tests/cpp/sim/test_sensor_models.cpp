// Sensor models against their definitions: the joint reading is quantise(q + b + s z) with the
// draws given, and its velocity the low-passed backward difference (alpha from the cut-off);
// the tension play operator lags a rising and a falling tension by exactly h (a loop of height
// 2 h over a load/unload cycle); motion-capture noise rotates the quaternion by the rotation
// vector s z (checked against Eigen's AngleAxis) and keeps it unit.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "dexhand/sim/sensor_models.hpp"

namespace dexhand::sim {
namespace {

TEST(JointSensors, AddBiasAndNoiseThenQuantise) {
  SensorParams p;
  p.joint_noise_std = 0.001;
  p.joint_quantum = 0.0005;
  JointVector bias = JointVector::Constant(0.002);
  p.joint_bias_std = 1.0;  // any > 0: the given bias is used
  JointSensors s(p, bias, 1e-3);
  JointVector z;
  for (int i = 0; i < kNumJoints; ++i) z[i] = -2.0 + 0.2137 * i;  // no ties on the grid
  JointVector q_true = JointVector::Constant(0.3), q, qd;
  s.read(q_true, z.data(), q, qd);
  for (int i = 0; i < kNumJoints; ++i) {
    const double raw = 0.3 + 0.002 + 0.001 * z[i];
    EXPECT_NEAR(q[i], std::round(raw / 0.0005) * 0.0005, 1e-15);
    EXPECT_NEAR(std::remainder(q[i], 0.0005), 0.0, 1e-15);  // on the quantum grid
  }
  EXPECT_EQ(qd, JointVector::Zero());  // no velocity before a second reading
}

TEST(JointSensors, VelocityIsTheLowPassedDifference) {
  SensorParams p = {};
  p.joint_noise_std = 0.0;
  p.joint_quantum = 0.0;
  p.velocity_cutoff_hz = 100.0;
  const double dt = 1e-3;
  JointSensors s(p, JointVector::Zero(), dt);
  const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * 100.0));
  EXPECT_DOUBLE_EQ(s.alpha(), alpha);
  JointVector q, qd;
  double expect = 0.0;
  for (int k = 0; k < 50; ++k) {
    s.read(JointVector::Constant(2.0 * k * dt), nullptr, q, qd);  // a 2 rad/s ramp
    if (k > 0) expect += alpha * (2.0 - expect);
    EXPECT_NEAR(qd[3], expect, 1e-9);
  }
  EXPECT_NEAR(qd[3], 2.0, 2.0 * std::pow(1.0 - alpha, 49) + 1e-9);
}

TEST(TensionSensors, PlayOperatorLagsByTheHalfWidth) {
  SensorParams p;
  p.tension_noise_std = 0.0;
  p.tension_hysteresis = 0.2;
  TensionSensors s(p, TendonVector::Zero());
  TendonVector m;
  s.read(TendonVector::Constant(5.0), nullptr, m);
  EXPECT_EQ(m[0], 5.0);  // the first reading starts on the truth
  for (double T = 5.0; T <= 10.0; T += 0.01) s.read(TendonVector::Constant(T), nullptr, m);
  const double top = m[0];
  EXPECT_NEAR(top, 10.0 - 0.2, 0.011);  // rising: reads h low
  for (double T = 10.0; T >= 6.0; T -= 0.01) s.read(TendonVector::Constant(T), nullptr, m);
  EXPECT_NEAR(m[0], 6.0 + 0.2, 0.011);  // falling: reads h high
  s.read(TendonVector::Constant(6.1), nullptr, m);
  EXPECT_NEAR(m[0], 6.2, 0.011);  // inside the dead band: no change
}

TEST(TensionSensors, AddBiasAndScaledNoise) {
  SensorParams p;
  p.tension_noise_std = 0.03;
  p.tension_hysteresis = 0.0;
  const TendonVector bias = TendonVector::LinSpaced(-0.3, 0.3);
  TensionSensors s(p, bias);
  TendonVector z = TendonVector::LinSpaced(-1.0, 1.0), m;
  s.read(TendonVector::Constant(4.0), z.data(), m);
  EXPECT_LT((m - (TendonVector::Constant(4.0) + bias + 0.03 * z)).norm(), 1e-14);
}

TEST(MotionCapture, NoiseIsARotationVectorAndAShift) {
  SensorParams p;
  p.object_position_noise_std = 0.001;
  p.object_orientation_noise_std = 0.01;
  p.object_velocity_noise_std = 0.1;
  ASSERT_EQ(p.mocap_draws(), 12);
  const MotionCapture mc(p);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector4d q0v(q0.w(), q0.x(), q0.y(), q0.z());
  const double z[12] = {1, -2, 0.5, 3, -1, 2, 1, 1, 1, -1, -1, -1};
  ObjectState out;
  mc.read(Eigen::Vector3d(0.1, 0.0, 0.07), q0v, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), z, out);
  EXPECT_LT((out.position - Eigen::Vector3d(0.101, -0.002, 0.0705)).norm(), 1e-15);
  const Eigen::Vector3d rv = 0.01 * Eigen::Vector3d(3, -1, 2);
  const Eigen::Quaterniond expect = Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized())) * q0;
  const Eigen::Vector4d ev(expect.w(), expect.x(), expect.y(), expect.z());
  EXPECT_LT((out.quaternion - ev).norm(), 1e-14);
  EXPECT_NEAR(out.quaternion.norm(), 1.0, 1e-14);
  EXPECT_LT((out.linear_velocity - Eigen::Vector3d::Constant(0.1)).norm(), 1e-15);
  EXPECT_LT((out.angular_velocity + Eigen::Vector3d::Constant(0.1)).norm(), 1e-15);
}

TEST(SensorParams, BadValuesNameTheField) {
  SensorParams p;
  p.tension_hysteresis = -1.0;
  try {
    p.check();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tension_hysteresis"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexhand::sim
