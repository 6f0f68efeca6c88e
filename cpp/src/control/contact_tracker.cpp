#include "dexhand/control/contact_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace dexhand {

void ContactTracker::update(const HandModel& hand, const ObjectModel& object,
                            const Eigen::Isometry3d& object_pose,
                            const std::array<Eigen::Vector3d, kNumFingers>& tips,
                            const std::array<Eigen::Vector3d, kNumFingers>& force) noexcept {
  std::array<FingertipContact, kNumFingers> contacts;
  for (int f = 0; f < kNumFingers; ++f) {
    contacts[f] = fingertip_contact(object, object_pose, tips[f], hand.fingertip_radius(f));
  }
  update(contacts, force);
}

void ContactTracker::update(const std::array<FingertipContact, kNumFingers>& contacts,
                            const std::array<Eigen::Vector3d, kNumFingers>& force) noexcept {
  for (int f = 0; f < kNumFingers; ++f) {
    contact_[f] = contacts[f];
    normal_force_[f] = force[f].dot(contact_[f].normal);
    const bool near = contact_[f].gap < config_.max_gap;
    if (in_contact_[f]) {
      in_contact_[f] = near && normal_force_[f] > config_.force_off;
    } else {
      in_contact_[f] = near && normal_force_[f] > config_.force_on;
    }
  }
}

int ContactTracker::num_in_contact() const {
  return static_cast<int>(std::count(in_contact_.begin(), in_contact_.end(), true));
}

}  // namespace dexhand
