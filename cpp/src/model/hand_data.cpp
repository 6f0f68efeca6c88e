#include "dexhand/model/hand_data.hpp"

#include <cmath>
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


Eigen::Vector3d to_eigen(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

Eigen::Matrix3d to_eigen(const KDL::Rotation& r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  }
  return m;
}

/// HandData's per-joint bodies of finger f from its chain (see HandData::JointBody).
void extract_bodies(const KDL::Chain& chain, int f, HandData& d) {
  // F: the current body's frame (the palm before the first joint) -> the parent frame of
  // the next segment, through the fixed segments passed since.
  KDL::Frame F = KDL::Frame::Identity();
  std::array<KDL::RigidBodyInertia, kJointsPerFinger> inertia;
  int b = -1;
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
    const KDL::Segment& seg = chain.getSegment(i);
    const KDL::Joint& joint = seg.getJoint();
    const KDL::Frame X0 = F * seg.pose(0.0);
    if (joint.getType() == KDL::Joint::Fixed) {
      if (b >= 0) inertia[b] = inertia[b] + X0 * seg.getInertia();  // merged into body b
      F = X0;
      continue;
    }
    if (joint.getType() != KDL::Joint::RotAxis) {
      throw std::invalid_argument("HandData: finger " + finger_names()[f] + " joint '" +
                                  joint.getName() + "' is not revolute");
    }
    if (++b >= kJointsPerFinger) break;
    HandData::JointBody& body = d.bodies[f][b];
    body.axis = to_eigen(F.M * joint.JointAxis());
    body.origin = to_eigen(F * joint.JointOrigin());
    body.rest_rotation = to_eigen(X0.M);
    body.rest_offset = to_eigen(X0.p) - body.origin;
    inertia[b] = seg.getInertia();
    F = KDL::Frame::Identity();
  }
  if (b + 1 != kJointsPerFinger) {
    throw std::invalid_argument("HandData: finger " + finger_names()[f] + " has " +
                                std::to_string(b + 1) + " revolute joints, expected " +
                                std::to_string(kJointsPerFinger));
  }
  d.tip_rotation[f] = to_eigen(F.M);
  d.tip_offset[f] = to_eigen(F.p);
  for (int j = 0; j < kJointsPerFinger; ++j) {
    HandData::JointBody& body = d.bodies[f][j];
    const KDL::RigidBodyInertia& I = inertia[j];
    body.mass = I.getMass();
    body.com = to_eigen(I.getCOG());
    // KDL keeps the rotational inertia about the body origin; move it to the COM.
    Eigen::Matrix3d Io;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Io(r, c) = I.getRotationalInertia().data[3 * r + c];
    }
    body.inertia_com = Io - body.mass * (body.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                         body.com * body.com.transpose());
  }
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
    extract_bodies(chain, f, *this);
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
  constexpr int N = kJointsPerFinger;
  const Vec3 g = data.gravity_vector;
  for (int f = 0; f < kNumFingers; ++f) {
    const int o = f * N;
    // Forward: body frames (R, t), joint axes z and points p, COMs c and world-axes
    // inertias Iw; velocities and velocity-product accelerations (qdd = 0), and each
    // body's Newton-Euler force (at its COM) and moment (about its COM) for them.
    std::array<Vec3, N> z, p, c, Fv, Nv;
    std::array<Mat3, N> Iw;
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
    Vec3 w = Vec3::Zero(), dw = Vec3::Zero(), a_p = Vec3::Zero(), p_prev = Vec3::Zero();
    for (int j = 0; j < N; ++j) {
      const HandData::JointBody& b = data.bodies[f][j];
      z[j].noalias() = R * b.axis;
      p[j].noalias() = R * b.origin;
      p[j] += t;
      // Rot(a, q) = cos q I + sin q [a]x + (1 - cos q) a a^T (Rodrigues).
      const double s = std::sin(q[o + j]), co = std::cos(q[o + j]);
      const Vec3& a = b.axis;
      Mat3 Rj = (1.0 - co) * (a * a.transpose());
      Rj(0, 0) += co;
      Rj(1, 1) += co;
      Rj(2, 2) += co;
      Rj(0, 1) -= s * a.z();
      Rj(1, 0) += s * a.z();
      Rj(0, 2) += s * a.y();
      Rj(2, 0) -= s * a.y();
      Rj(1, 2) -= s * a.x();
      Rj(2, 1) += s * a.x();
      const Mat3 Rq = R * Rj;
      R.noalias() = Rq * b.rest_rotation;
      t.noalias() = Rq * b.rest_offset;
      t += p[j];
      c[j].noalias() = R * b.com;
      c[j] += t;
      const Mat3 RI = R * b.inertia_com;
      Iw[j].noalias() = RI * R.transpose();
      const Vec3 dp = p[j] - p_prev;
      a_p += dw.cross(dp) + w.cross(w.cross(dp));  // acceleration of the joint point
      const Vec3 wz = z[j] * qd[o + j];
      dw += w.cross(wz);
      w += wz;
      const Vec3 r = c[j] - p[j];
      Fv[j] = b.mass * (a_p + dw.cross(r) + w.cross(w.cross(r)));
      Nv[j] = Iw[j] * dw + w.cross(Iw[j] * w);
      p_prev = p[j];
    }
    // Fingertip pose and Jacobian ([linear; angular], palm frame) at the chain's tip.
    Pose& T = data.tip_pose[f];
    T.setIdentity();
    T.topLeftCorner<3, 3>().noalias() = R * data.tip_rotation[f];
    const Vec3 tip = t + R * data.tip_offset[f];
    T.block<3, 1>(0, 3) = tip;
    FingerJacobian& J = data.tip_jacobian[f];
    for (int j = 0; j < N; ++j) {
      J.block<3, 1>(0, j) = z[j].cross(tip - p[j]);
      J.block<3, 1>(3, j) = z[j];
    }
    // Backward: RNEA for C qd (force f and moment n about p_j on the links beyond joint
    // j) and, with the composite body beyond j (mass mc, COM cc, inertia Ic about cc),
    // g and the CRBA column j of M.
    Eigen::Matrix<double, N, N> M;
    Eigen::Matrix<double, N, 1> tc, tg;
    Vec3 fv = Vec3::Zero(), nv = Vec3::Zero();
    double mc = 0.0;
    Vec3 cc = Vec3::Zero();
    Mat3 Ic = Mat3::Zero();
    for (int j = N - 1; j >= 0; --j) {
      const HandData::JointBody& b = data.bodies[f][j];
      if (j + 1 < N) nv += (p[j + 1] - p[j]).cross(fv);
      nv += Nv[j] + (c[j] - p[j]).cross(Fv[j]);
      fv += Fv[j];
      tc[j] = z[j].dot(nv);
      const double m = mc + b.mass;
      if (m > 0.0) {
        const Vec3 cn = (mc * cc + b.mass * c[j]) / m;
        const Vec3 d1 = cc - cn, d2 = c[j] - cn;
        Ic += Iw[j];
        Ic += mc * (d1.squaredNorm() * Mat3::Identity() - d1 * d1.transpose());
        Ic += b.mass * (d2.squaredNorm() * Mat3::Identity() - d2 * d2.transpose());
        cc = cn;
      } else {
        Ic += Iw[j];
      }
      mc = m;
      tg[j] = z[j].dot((cc - p[j]).cross(-mc * g));
      // Unit acceleration of joint j: the composite's force and moment about cc.
      const Vec3 Fu = mc * z[j].cross(cc - p[j]);
      const Vec3 Nu = Ic * z[j];
      for (int i = 0; i <= j; ++i) {
        M(i, j) = z[i].dot(Nu + (cc - p[i]).cross(Fu));
        M(j, i) = M(i, j);
      }
    }
    // Only the diagonal blocks are written (the constructor zeroed the rest).
    data.mass.block<N, N>(o, o) = M;
    data.coriolis.segment<N>(o) = tc;
    data.gravity.segment<N>(o) = tg;
  }
}

}  // namespace dexhand
