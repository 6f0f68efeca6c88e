#pragma once
/// \file
/// ContactTracker: whether each finger is in contact, decided on the estimated normal
/// force with hysteresis, at the contact point and inward normal that the fingertip
/// geometry gives (grasp/fingertip_contact.hpp: the fingertip sphere, the object's
/// primitive shape and its measured pose). Nothing comes from a simulator's ground truth.

#include <array>

#include <Eigen/Geometry>

#include "dexhand/grasp/fingertip_contact.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/model/object_model.hpp"

namespace dexhand {

struct ContactTrackerConfig {
  double force_on = 0.3;   ///< N: the estimated normal force above which a finger is in contact
  double force_off = 0.1;  ///< N: ... and below which it is out again (hysteresis)
  double max_gap = 0.01;   ///< m: a finger farther than this from the object is never in contact
};

class ContactTracker {
 public:
  explicit ContactTracker(const ContactTrackerConfig& config = {}) : config_(config) {}

  /// \brief Update the geometry and contact state of every finger.
  /// \param[in] tips   fingertip sphere centres (palm frame)
  /// \param[in] force  estimated fingertip forces (palm frame, N)
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void update(const HandModel& hand, const ObjectModel& object,
              const Eigen::Isometry3d& object_pose,
              const std::array<Eigen::Vector3d, kNumFingers>& tips,
              const std::array<Eigen::Vector3d, kNumFingers>& force) noexcept;
  /// \brief The same from contact geometry already computed (fingertip_contact()) this tick.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void update(const std::array<FingertipContact, kNumFingers>& contacts,
              const std::array<Eigen::Vector3d, kNumFingers>& force) noexcept;

  void reset() noexcept { in_contact_.fill(false); }

  const FingertipContact& contact(int finger) const { return contact_[finger]; }
  bool in_contact(int finger) const { return in_contact_[finger]; }
  const std::array<bool, kNumFingers>& in_contact() const { return in_contact_; }
  double normal_force(int finger) const { return normal_force_[finger]; }
  int num_in_contact() const;

 private:
  ContactTrackerConfig config_;
  std::array<FingertipContact, kNumFingers> contact_{};
  std::array<bool, kNumFingers> in_contact_{};
  std::array<double, kNumFingers> normal_force_{};
};

}  // namespace dexhand
