#pragma once
/// \file
/// LinkContactForceEstimator: the forces of contacts on any finger link (inner links as
/// well as the fingertip: enveloping grasps, seed 001) from the 32 measured tendon
/// tensions. It sits beside TendonForceEstimator (one fingertip force per finger, seed 004
/// sec. 6), which it does not replace: that one inverts the tip Jacobian; this one solves
/// seed 001 eq. 1-2, tau = sum_i J_i^T f_i over a finger's contacts, for the f_i.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/model/hand_model.hpp"
#include "dexhand/model/link_point_jacobian.hpp"

namespace dexhand {

/// One contact on a finger link, fixed in the link's frame (it moves with the link).
struct LinkContactSpec {
  std::string link;                                          ///< URDF link, e.g. "index_middle"
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();   ///< m, link frame
  /// Unit, link frame: the contact normal into the object (grasp/ convention), so the
  /// link's normal force on the object is f . n >= 0.
  Eigen::Vector3d normal_in_link = Eigen::Vector3d::UnitZ();
};

struct LinkContactForceEstimatorConfig {
  /// Weight (m^2) of a contact's tangential force squared against the torque residual
  /// squared (N m)^2. A finger of 4 joints with k >= 2 link contacts has 3k force
  /// components for 4 torques: seed 001's contact force set {f : J^T f = tau} is not a
  /// point. The estimate is the member with the least friction (a small weight: the
  /// torques are matched first); 1e-6 m^2 is a 1 mm lever against the ~50 mm of a link.
  double friction_weight = 1e-6;
  /// Weight (m^2) on the normal force squared: keeps a contact whose normal the torques do
  /// not see (a contact on the line through all joint axes) at zero rather than unbounded.
  /// Its price: normal forces come out low by about normal_weight / friction_weight
  /// (relative; 1e-8 with the defaults), since friction can stand in for them.
  double normal_weight = 1e-14;
  /// First-order low-pass cut-off on the forces (Hz); 0 disables the filter.
  double filter_hz = 0.0;
  /// Tick period (s).
  double dt = 1e-3;
};

class LinkContactForceEstimator {
 public:
  /// Contacts per finger at most (the proximal, middle, distal and tip links).
  static constexpr int kMaxContactsPerFinger = 4;

  /// \brief Set up for \p contacts (any fingers, in any order; the estimates keep that order).
  /// \throws std::invalid_argument naming the contact and what is wrong: an unknown link, a
  /// non-finite point, a normal that is not a unit vector (within 1e-6), more than
  /// kMaxContactsPerFinger on a finger, an empty list, or a bad config value.
  LinkContactForceEstimator(const HandModel& model, const std::vector<LinkContactSpec>& contacts,
                            const LinkContactForceEstimatorConfig& config = {});

  /// \brief Move contact \p i on its link (a rolling contact, a new measurement).
  /// \return false (and nothing changes) if \p i is out of range or the numbers are not a
  /// finite point and a unit normal.
  /// @note Real-time safe: no allocation, no exception.
  bool set_contact(int i, const Eigen::Vector3d& point_in_link,
                   const Eigen::Vector3d& normal_in_link) noexcept;

  /// \brief Estimate every contact's force from the tensions.
  /// \param[in] q          joint positions (dim 16, rad), the measured ones
  /// \param[in] tension    measured tendon tensions (dim 32, N)
  /// \param[in] tau_model  torques of the fingers' own dynamics, M qdd + C qd + g (dim 16,
  ///                       N m; g alone for a quasi-static grasp)
  /// The external torque R T - tau_model is what the contacts cost: per finger
  /// tau_ext = sum_i J_i(q)^T f_i (seed 001 eq. 2), solved in least squares with the
  /// weights of the config. Fingers without contacts are skipped.
  /// @note Real-time safe: no allocation, no locks, no exception.
  void update(const JointVector& q, const TendonVector& tension, const JointVector& tau_model) noexcept;

  /// Clear the filter.
  void reset() noexcept;

  int num_contacts() const { return static_cast<int>(contacts_.size()); }
  /// Finger of contact \p i (model order).
  int finger(int i) const { return contacts_[i].link.finger; }
  /// Contact \p i's force on the object (palm frame, N), filtered / unfiltered.
  const Eigen::Vector3d& force(int i) const { return filtered_[i]; }
  const Eigen::Vector3d& raw_force(int i) const { return raw_[i]; }
  /// Contact \p i's point and normal in the palm frame at the last update().
  const Eigen::Vector3d& point(int i) const { return point_[i]; }
  const Eigen::Vector3d& normal(int i) const { return normal_[i]; }
  /// |sum_i J_i^T f_i - tau_ext| over finger \p f's joints at the last update() (N m).
  double torque_residual(int f) const { return residual_[f]; }
  /// Rank of finger \p f's map from its contact forces to its torques (0-4) at the last
  /// update(): 3 k - rank force components are not seen by the tendons (singular values
  /// below 1e-6 m count as zero).
  int observed_components(int f) const { return rank_[f]; }

 private:
  struct Slot {
    LinkRef link;
    Eigen::Vector3d point_in_link, normal_in_link;
  };
  LinkContactForceEstimatorConfig config_;
  const HandModel* model_;
  double alpha_ = 1.0;
  bool primed_ = false;
  std::vector<Slot> contacts_;
  std::array<std::array<int, kMaxContactsPerFinger>, kNumFingers> of_finger_{};
  std::array<int, kNumFingers> count_{};
  std::vector<Eigen::Vector3d> raw_, filtered_, point_, normal_;
  std::array<double, kNumFingers> residual_{};
  std::array<int, kNumFingers> rank_{};
};

}  // namespace dexhand
