#include "dexhand/model/hand_data.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace dexhand {

namespace {

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

void load_finger(const JointVector& src, int finger, KDL::JntArray& dst) {
  for (int j = 0; j < kJointsPerFinger; ++j) dst(j) = src[finger * kJointsPerFinger + j];
}

Pose to_pose(const KDL::Frame& f) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p(r, c) = f.M(r, c);
    p(r, 3) = f.p(r);
  }
  return p;
}

}  // namespace

HandData::HandData(const HandModel& m) {
  mass.setZero();
  coriolis.setZero();
  gravity.setZero();
  gravity_vector = Eigen::Vector3d(0.0, 0.0, -9.81);
  for (int f = 0; f < kNumFingers; ++f) {
    const KDL::Chain& chain = m.chain(f);
    fk[f] = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    jac[f] = std::make_unique<KDL::ChainJntToJacSolver>(chain);
    dyn[f] = std::make_unique<KDL::ChainDynParam>(chain, to_kdl(gravity_vector));
    q[f] = KDL::JntArray(kJointsPerFinger);
    qd[f] = KDL::JntArray(kJointsPerFinger);
    kdl_coriolis[f] = KDL::JntArray(kJointsPerFinger);
    kdl_gravity[f] = KDL::JntArray(kJointsPerFinger);
    kdl_jacobian[f] = KDL::Jacobian(kJointsPerFinger);
    kdl_mass[f] = KDL::JntSpaceInertiaMatrix(kJointsPerFinger);
    tip_pose[f].setIdentity();
    tip_jacobian[f].setZero();
    const int n = static_cast<int>(chain.getNrOfSegments());
    if (n > kMaxSegments) {
      throw std::invalid_argument("HandData: finger chain has " + std::to_string(n) +
                                  " segments, at most " + std::to_string(kMaxSegments));
    }
    num_segments[f] = n;
    int j = 0;
    for (int i = 0; i < n; ++i) {
      SegmentData& sd = segments[f][i];
      sd.segment = chain.getSegment(static_cast<unsigned>(i));
      const KDL::Joint& joint = sd.segment.getJoint();
      sd.joint = joint.getType() == KDL::Joint::Fixed ? -1 : j++;
      const KDL::Vector a = joint.JointAxis();
      sd.axis = Eigen::Vector3d(a.x(), a.y(), a.z());
      const KDL::RigidBodyInertia& I = sd.segment.getInertia();
      sd.mass = I.getMass();
      sd.com = Eigen::Vector3d(I.getCOG().x(), I.getCOG().y(), I.getCOG().z());
      // KDL keeps the rotational inertia about the segment origin; move it to the COM.
      Eigen::Matrix3d Io;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) Io(r, c) = I.getRotationalInertia().data[3 * r + c];
      }
      sd.inertia_com = Io - sd.mass * (sd.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                       sd.com * sd.com.transpose());
    }
  }
}

void set_gravity(const HandModel& model, HandData& data, const Eigen::Vector3d& g) {
  data.gravity_vector = g;
  for (int f = 0; f < kNumFingers; ++f) {
    data.dyn[f] = std::make_unique<KDL::ChainDynParam>(model.chain(f), to_kdl(g));
  }
}

void forward_kinematics(const HandModel&, HandData& data, const JointVector& q) {
  KDL::Frame frame;
  for (int f = 0; f < kNumFingers; ++f) {
    load_finger(q, f, data.q[f]);
    data.fk[f]->JntToCart(data.q[f], frame);
    data.tip_pose[f] = to_pose(frame);
  }
}

void fingertip_jacobians(const HandModel& model, HandData& data, const JointVector& q) {
  forward_kinematics(model, data, q);
  for (int f = 0; f < kNumFingers; ++f) {
    // KDL: reference point at the chain's tip, expressed in the base (palm) frame,
    // rows [v; w] -- the library's [linear; angular] convention.
    data.jac[f]->JntToJac(data.q[f], data.kdl_jacobian[f]);
    data.tip_jacobian[f] = data.kdl_jacobian[f].data;
  }
}

void joint_dynamics(const HandModel&, HandData& data, const JointVector& q,
                    const JointVector& qd) {
  for (int f = 0; f < kNumFingers; ++f) {
    load_finger(q, f, data.q[f]);
    load_finger(qd, f, data.qd[f]);
    data.dyn[f]->JntToMass(data.q[f], data.kdl_mass[f]);
    data.dyn[f]->JntToCoriolis(data.q[f], data.qd[f], data.kdl_coriolis[f]);
    data.dyn[f]->JntToGravity(data.q[f], data.kdl_gravity[f]);
    const int o = f * kJointsPerFinger;
    data.mass.block<kJointsPerFinger, kJointsPerFinger>(o, o) = data.kdl_mass[f].data;
    data.coriolis.segment<kJointsPerFinger>(o) = data.kdl_coriolis[f].data;
    data.gravity.segment<kJointsPerFinger>(o) = data.kdl_gravity[f].data;
  }
}

void compute_all_terms(const HandModel& model, HandData& data, const JointVector& q,
                       const JointVector& qd) noexcept {
  (void)model;
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;
  constexpr int kS = HandData::kMaxSegments;
  const Vec3 g = data.gravity_vector;
  data.mass.setZero();
  for (int f = 0; f < kNumFingers; ++f) {
    const int n = data.num_segments[f];
    const int o = f * kJointsPerFinger;
    // Forward: frames, joint axes z and points p (base frame), COMs, link rotational
    // inertias, and the velocity-product accelerations (q'' = 0) of each link.
    std::array<Vec3, kS> c, omega, alpha, a_com;  // per segment
    std::array<Mat3, kS> Iw;
    std::array<Vec3, kJointsPerFinger> z, p;
    std::array<int, kS> last_joint{};  // last movable joint at or before segment i
    KDL::Frame X = KDL::Frame::Identity();
    Vec3 w = Vec3::Zero(), dw = Vec3::Zero();
    Vec3 a_origin = Vec3::Zero();  // acceleration of the current frame origin (velocity terms)
    Vec3 origin = Vec3::Zero();
    int lj = -1;
    for (int i = 0; i < n; ++i) {
      const HandData::SegmentData& sd = data.segments[f][i];
      const Mat3 R_parent = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(X.M.data);
      if (sd.joint >= 0) {
        const int j = sd.joint;
        z[j] = R_parent * sd.axis;
        const KDL::Vector jo = X * sd.segment.getJoint().JointOrigin();
        p[j] = Vec3(jo.x(), jo.y(), jo.z());
        const double qdj = qd[o + j];
        // Accelerations of the joint point from the parent link, then the joint's terms.
        a_origin += dw.cross(p[j] - origin) + w.cross(w.cross(p[j] - origin));
        origin = p[j];
        dw += w.cross(z[j] * qdj);
        w += z[j] * qdj;
        lj = j;
      }
      X = X * sd.segment.pose(sd.joint >= 0 ? q[o + sd.joint] : 0.0);
      const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(X.M.data);
      const Vec3 t(X.p.x(), X.p.y(), X.p.z());
      c[i] = t + R * sd.com;
      Iw[i] = R * sd.inertia_com * R.transpose();
      omega[i] = w;
      alpha[i] = dw;
      a_com[i] = a_origin + dw.cross(c[i] - origin) + w.cross(w.cross(c[i] - origin));
      last_joint[i] = lj;
    }
    // Fingertip pose and Jacobian at the chain's tip.
    Pose& T = data.tip_pose[f];
    T.setIdentity();
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) T(r, col) = X.M(r, col);
      T(r, 3) = X.p(r);
    }
    const Vec3 tip = T.block<3, 1>(0, 3);
    FingerJacobian& J = data.tip_jacobian[f];
    J.setZero();
    for (int j = 0; j <= lj; ++j) {
      J.block<3, 1>(0, j) = z[j].cross(tip - p[j]);
      J.block<3, 1>(3, j) = z[j];
    }
    // Backward Newton-Euler: C qd from the velocity terms, g from gravity, accumulated
    // as forces and moments about each joint point.
    Vec3 fc = Vec3::Zero(), fg = Vec3::Zero();   // force on the subtree beyond, velocity / gravity
    Vec3 nc = Vec3::Zero(), ng = Vec3::Zero();   // moment about the base origin
    Eigen::Matrix<double, kJointsPerFinger, 1> tc = Eigen::Matrix<double, kJointsPerFinger, 1>::Zero();
    Eigen::Matrix<double, kJointsPerFinger, 1> tg = tc;
    int next = n - 1;
    for (int j = lj; j >= 0; --j) {
      // Add every segment whose last movable joint is j (the links that joint j carries first).
      for (; next >= 0 && last_joint[next] == j; --next) {
        const HandData::SegmentData& sd = data.segments[f][next];
        const Vec3 F = sd.mass * a_com[next];
        const Vec3 N = Iw[next] * alpha[next] + omega[next].cross(Iw[next] * omega[next]);
        fc += F;
        nc += N + c[next].cross(F);
        const Vec3 Fg = -sd.mass * g;
        fg += Fg;
        ng += c[next].cross(Fg);
      }
      // Moment about p[j] = moment about the origin - p x force.
      tc[j] = z[j].dot(nc - p[j].cross(fc));
      tg[j] = z[j].dot(ng - p[j].cross(fg));
    }
    data.coriolis.segment<kJointsPerFinger>(o) = tc;
    data.gravity.segment<kJointsPerFinger>(o) = tg;
    // M = sum over links of m Jv^T Jv + Jw^T I Jw (COM Jacobians over joints <= last_joint).
    Eigen::Matrix<double, kJointsPerFinger, kJointsPerFinger> M =
        Eigen::Matrix<double, kJointsPerFinger, kJointsPerFinger>::Zero();
    for (int i = 0; i < n; ++i) {
      const int k = last_joint[i];
      if (k < 0) continue;
      Eigen::Matrix<double, 3, kJointsPerFinger> Jv = Eigen::Matrix<double, 3, kJointsPerFinger>::Zero();
      Eigen::Matrix<double, 3, kJointsPerFinger> Jw = Jv;
      for (int j = 0; j <= k; ++j) {
        Jv.col(j) = z[j].cross(c[i] - p[j]);
        Jw.col(j) = z[j];
      }
      M.noalias() += data.segments[f][i].mass * Jv.transpose() * Jv + Jw.transpose() * Iw[i] * Jw;
    }
    data.mass.block<kJointsPerFinger, kJointsPerFinger>(o, o) = M;
  }
}

}  // namespace dexhand
