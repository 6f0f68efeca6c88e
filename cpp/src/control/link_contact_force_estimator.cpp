#include "dexhand/control/link_contact_force_estimator.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace dexhand {

namespace {

constexpr int kMaxUnknowns = 3 * LinkContactForceEstimator::kMaxContactsPerFinger;

bool unit(const Eigen::Vector3d& n) { return n.allFinite() && std::abs(n.norm() - 1.0) <= 1e-6; }

}  // namespace

LinkContactForceEstimator::LinkContactForceEstimator(const HandModel& model,
                                                     const std::vector<LinkContactSpec>& contacts,
                                                     const LinkContactForceEstimatorConfig& config)
    : config_(config), model_(&model) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("LinkContactForceEstimator: " + what);
  };
  if (contacts.empty()) bad("no contacts given");
  if (!(config.friction_weight > 0.0 && std::isfinite(config.friction_weight))) {
    bad("friction_weight must be finite and > 0");
  }
  if (!(config.normal_weight > 0.0 && std::isfinite(config.normal_weight))) {
    bad("normal_weight must be finite and > 0");
  }
  if (!(config.filter_hz >= 0.0 && std::isfinite(config.filter_hz))) bad("filter_hz must be finite and >= 0");
  if (!(config.dt > 0.0 && std::isfinite(config.dt))) bad("dt must be finite and > 0");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const LinkContactSpec& c = contacts[i];
    const std::string where = "contact " + std::to_string(i) + " (link '" + c.link + "')";
    LinkRef ref;
    try {
      ref = find_link(model, c.link);
    } catch (const std::invalid_argument&) {
      bad(where + ": no finger chain has that link");
    }
    if (!c.point_in_link.allFinite()) bad(where + ": non-finite point");
    if (!unit(c.normal_in_link)) bad(where + ": the normal is not a unit vector");
    int& n = count_[ref.finger];
    if (n == kMaxContactsPerFinger) {
      bad(where + ": more than " + std::to_string(kMaxContactsPerFinger) + " contacts on finger " +
          finger_names()[ref.finger]);
    }
    of_finger_[ref.finger][n++] = static_cast<int>(i);
    contacts_.push_back(Slot{ref, c.point_in_link, c.normal_in_link});
  }
  raw_.assign(contacts.size(), Eigen::Vector3d::Zero());
  filtered_ = raw_;
  point_ = raw_;
  normal_ = raw_;
  const double tc = config_.filter_hz > 0.0 ? 1.0 / (2.0 * M_PI * config_.filter_hz) : 0.0;
  alpha_ = config_.dt / (tc + config_.dt);
}

bool LinkContactForceEstimator::set_contact(int i, const Eigen::Vector3d& point_in_link,
                                            const Eigen::Vector3d& normal_in_link) noexcept {
  if (i < 0 || i >= num_contacts() || !point_in_link.allFinite() || !unit(normal_in_link)) return false;
  contacts_[i].point_in_link = point_in_link;
  contacts_[i].normal_in_link = normal_in_link;
  return true;
}

void LinkContactForceEstimator::reset() noexcept {
  primed_ = false;
  for (auto& f : filtered_) f.setZero();
}

void LinkContactForceEstimator::update(const JointVector& q, const TendonVector& tension,
                                       const JointVector& tau_model) noexcept {
  // Seed 001 eq. 2 (and seed 004 sec. 6 for the tendons): R T - tau_model = sum_i J_i^T f_i.
  const JointVector tau = model_->tendon_matrix() * tension - tau_model;
  using Unknowns = Eigen::Matrix<double, kMaxUnknowns, 1>;
  using Square = Eigen::Matrix<double, kMaxUnknowns, kMaxUnknowns>;
  using Map = Eigen::Matrix<double, kJointsPerFinger, kMaxUnknowns>;
  for (int f = 0; f < kNumFingers; ++f) {
    const int k = count_[f];
    if (k == 0) continue;
    const Eigen::Matrix<double, kJointsPerFinger, 1> b = tau.segment<kJointsPerFinger>(f * kJointsPerFinger);
    // A = [J_1^T ... J_k^T] (4 x 3k); H = A^T A + friction and normal weights, per contact
    // block w_t (I - n n^T) + w_n n n^T; unused blocks are the identity (their force is 0).
    Map A = Map::Zero();
    Square H = Square::Identity();
    for (int s = 0; s < k; ++s) {
      const int i = of_finger_[f][s];
      Eigen::Matrix<double, 3, kJointsPerFinger> J;
      Eigen::Matrix3d Rl;
      link_point_jacobian_into(*model_, q, contacts_[i].link, contacts_[i].point_in_link, point_[i], J, Rl);
      normal_[i] = Rl * contacts_[i].normal_in_link;
      A.block<kJointsPerFinger, 3>(0, 3 * s) = J.transpose();
      const Eigen::Matrix3d nn = normal_[i] * normal_[i].transpose();
      H.block<3, 3>(3 * s, 3 * s) =
          config_.friction_weight * (Eigen::Matrix3d::Identity() - nn) + config_.normal_weight * nn;
    }
    H.noalias() += A.transpose() * A;
    const Unknowns x = H.ldlt().solve(A.transpose() * b);
    residual_[f] = (A * x - b).norm();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A * A.transpose(), Eigen::EigenvaluesOnly);
    int rank = 0;
    for (int r = 0; r < kJointsPerFinger; ++r) rank += eig.eigenvalues()[r] > 1e-12 ? 1 : 0;
    rank_[f] = rank;
    for (int s = 0; s < k; ++s) {
      const int i = of_finger_[f][s];
      raw_[i] = x.segment<3>(3 * s);
      filtered_[i] = primed_ ? Eigen::Vector3d(filtered_[i] + alpha_ * (raw_[i] - filtered_[i])) : raw_[i];
    }
  }
  primed_ = true;
}

}  // namespace dexhand
