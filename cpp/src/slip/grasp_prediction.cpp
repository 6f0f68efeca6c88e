#include "dexhand/slip/grasp_prediction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dexhand/slip/contact_type.hpp"

namespace dexhand::slip {

namespace {

void check_finite(const Eigen::Ref<const Eigen::MatrixXd>& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument("grasp snapshot: " + what + " is not finite");
}

std::string contact_name(int i, int finger) {
  return "contact " + std::to_string(i) + " (finger " + std::to_string(finger) + ")";
}

FingertipStiffness stiffness_of(const PredictionSettings& s) {
  FingertipStiffness k;
  k << s.tangential_stiffness, s.tangential_stiffness, s.normal_stiffness, 0.0, 0.0,
      s.twist_stiffness;
  return k;
}

}  // namespace

GraspPrediction prediction_inputs(const GraspSnapshot& snapshot, const PredictionSettings& settings) {
  GraspPrediction p;
  const int n = snapshot.num_contacts;
  if (n < 0 || n > kMaxSnapshotContacts) {
    throw std::invalid_argument("grasp snapshot: num_contacts " + std::to_string(n) +
                                " outside [0, " + std::to_string(kMaxSnapshotContacts) + "]");
  }
  if (!(std::isfinite(settings.mu) && settings.mu > 0.0) ||
      !(std::isfinite(settings.twisting_coefficient) && settings.twisting_coefficient >= 0.0)) {
    throw std::invalid_argument("prediction settings: mu must be > 0 and the twisting "
                                "coefficient >= 0 (finite)");
  }
  p.num_contacts = n;
  p.finger = snapshot.finger;
  if (n < 2) {
    p.status = GraspPrediction::Status::kNoGrasp;
    return p;
  }
  check_finite(snapshot.com, "com");
  check_finite(snapshot.gravity, "gravity");
  if (!(std::isfinite(snapshot.mass) && snapshot.mass >= 0.0)) {
    throw std::invalid_argument("grasp snapshot: mass " + std::to_string(snapshot.mass) +
                                " must be finite and >= 0 kg");
  }
  std::array<Eigen::Vector3d, kMaxSnapshotContacts> outward{};
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string name = contact_name(i, snapshot.finger[k]);
    check_finite(snapshot.point[k], name + " point");
    check_finite(snapshot.inward_normal[k], name + " normal");
    if (std::abs(snapshot.inward_normal[k].norm() - 1.0) > 1e-6) {
      throw std::invalid_argument("grasp snapshot: " + name + " normal is not a unit vector (|n| = " +
                                  std::to_string(snapshot.inward_normal[k].norm()) + ")");
    }
    if (!(std::isfinite(snapshot.normal_force[k]) && snapshot.normal_force[k] > 0.0)) {
      throw std::invalid_argument("grasp snapshot: " + name + " normal force " +
                                  std::to_string(snapshot.normal_force[k]) + " N must be > 0");
    }
    outward[k] = -snapshot.inward_normal[k];  // the slip library's normals point out of the object
    p.normal_force[k] = snapshot.normal_force[k];
  }
  const Eigen::Vector3d f = snapshot.mass * snapshot.gravity;  // the weight, at the COM

  // Two contacts nearly on their line: the pinch frame of controlled_pinch.measure_pinch.
  bool pinch = false;
  if (n == 2) {
    const Eigen::Vector3d d = snapshot.point[1] - snapshot.point[0];
    if (d.norm() > 1e-9) {
      const Eigen::Vector3d u = d.normalized();
      const double cos_band = std::cos(settings.line_band_deg * M_PI / 180.0);
      pinch = outward[0].dot(-u) >= cos_band && outward[1].dot(u) >= cos_band;
    }
  }
  if (pinch) {
    const Eigen::Vector3d d = snapshot.point[1] - snapshot.point[0];
    const Eigen::Vector3d u = d.normalized();
    // x = u, z = the palm z made perpendicular to u (palm y when u is near z).
    const Eigen::Vector3d ref = std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d z = (ref - ref.dot(u) * u).normalized();
    Eigen::Matrix3d A;
    A.col(0) = u;
    A.col(1) = z.cross(u);
    A.col(2) = z;
    const Eigen::Vector3d mid = 0.5 * (snapshot.point[0] + snapshot.point[1]);
    const double half = 0.5 * d.norm();
    p.pinch_frame = true;
    p.frame_axes = A;
    p.frame_origin = mid;
    p.point[0] = Eigen::Vector3d(-half, 0.0, 0.0);
    p.point[1] = Eigen::Vector3d(half, 0.0, 0.0);
    p.normal[0] = -Eigen::Vector3d::UnitX();
    p.normal[1] = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d com = A.transpose() * (snapshot.com - mid);
    const Eigen::Vector3d fa = A.transpose() * f;
    p.load << fa, com.cross(fa);
  } else {
    p.frame_axes.setIdentity();
    p.frame_origin = snapshot.com;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      p.point[k] = snapshot.point[k] - snapshot.com;
      p.normal[k] = outward[k];
    }
    p.load << f, Eigen::Vector3d::Zero();
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // Eq. 6.17 with Bullet's twisting law c F: beta F^(4/3) = c F.
    p.beta[k] = settings.twisting_coefficient / std::cbrt(p.normal_force[k]);
  }
  p.status = GraspPrediction::Status::kAnalysed;
  return p;
}

SlipGrasp prediction_grasp(const GraspPrediction& prediction, const PredictionSettings& settings,
                           std::vector<Wrench>& grasp_wrenches) {
  SlipGrasp g;
  g.finite_step = settings.finite_step;
  grasp_wrenches.clear();
  const FingertipStiffness k = stiffness_of(settings);
  for (int i = 0; i < prediction.num_contacts; ++i) {
    const auto j = static_cast<std::size_t>(i);
    g.contacts.push_back(make_slip_contact(prediction.point[j], prediction.normal[j], k, settings.mu,
                                           prediction.beta[j], LocalSurface::plane()));
    Wrench w = Wrench::Zero();
    w(2) = -prediction.normal_force[j];  // the grasp force presses along -z, into the object
    grasp_wrenches.push_back(w);
  }
  return g;
}

bool narrow_by_finite_motion(const SlipGrasp& grasp, const ConstraintState& state,
                             const SlipMotion& motion, double tol, Twist& twist) {
  std::vector<Twist> candidates = motion.closure.rays;
  for (const Twist& v : motion.closure.lineality) {
    candidates.push_back(v);
    candidates.push_back(-v);
  }
  std::vector<Twist> left;
  for (const Twist& c : candidates) {
    const double n = c.norm();
    if (n < 1e-12) continue;
    const Twist t = c / n;
    bool ok = true;
    for (std::size_t i = 0; i < grasp.contacts.size() && ok; ++i) {
      if (state[i] == ContactType::kNoContact) continue;
      const SlipContact& sc = grasp.contacts[i];
      ok = finite_motion_permitted(sc.surface, sc.frame, t, grasp.finite_step, 8, tol);
    }
    if (!ok) continue;
    bool seen = false;
    for (const Twist& u : left) seen = seen || ((t - u).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + u.cwiseAbs().maxCoeff()));
    if (!seen) left.push_back(t);
  }
  if (left.size() != 1) return false;
  twist = left.front();
  return true;
}

GraspPrediction predict_constraint_state(const GraspSnapshot& snapshot,
                                         const PredictionSettings& settings) noexcept {
  try {
    GraspPrediction p = prediction_inputs(snapshot, settings);
    if (p.status != GraspPrediction::Status::kAnalysed) return p;
    std::vector<Wrench> gw;
    const SlipGrasp g = prediction_grasp(p, settings, gw);
    // Eq. 5.9 (contact wrenches from the stiffness and the grasp force) + 6.2 / 6.17 (types).
    const ConstraintState state = constraint_state(g, gw, p.load);
    for (std::size_t i = 0; i < state.size(); ++i) p.types[i] = static_cast<int>(state[i]);
    p.code = constraint_state_code(state);
    // Eq. 3.2 (T = Tp n T[c1..cm]) with eq. 2.43 on a unique twist.
    const StateMotion mo = state_motion(g, state, p.load);
    p.outcome = mo.outcome;
    p.finite_blocked = mo.finite_blocked;
    Twist t = Twist::Zero();
    bool have = false;
    if (mo.outcome == SlipOutcome::kUniqueTwist) {
      t = mo.twist;
      have = true;
    } else if (mo.outcome == SlipOutcome::kMultipleTwists) {
      const SlipMotion sm = slip_motion(grasp_permissible_twists(g, state), p.load);
      have = p.narrowed = narrow_by_finite_motion(g, state, sm, settings.finite_tolerance, t);
    }
    if (have) {
      // [v; w] at A's origin, A's axes -> at the centre of mass, palm axes.
      const Eigen::Vector3d com = p.frame_axes.transpose() * (snapshot.com - p.frame_origin);
      const Eigen::Vector3d v = t.head<3>(), w = t.tail<3>();
      Twist palm;
      palm << p.frame_axes * (v + w.cross(com)), p.frame_axes * w;
      p.twist = palm / palm.norm();
    }
    return p;
  } catch (const std::exception& e) {
    GraspPrediction p;
    p.status = GraspPrediction::Status::kFailed;
    p.error = e.what();
    p.num_contacts = std::max(0, std::min(snapshot.num_contacts, kMaxSnapshotContacts));
    p.finger = snapshot.finger;
    return p;
  } catch (...) {
    GraspPrediction p;
    p.status = GraspPrediction::Status::kFailed;
    p.error = "unknown error";
    return p;
  }
}

}  // namespace dexhand::slip
