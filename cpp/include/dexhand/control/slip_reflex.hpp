#pragma once
/// \file
/// SlipReflex: raise the grip when a contact's force nears the friction cone's wall
/// (seed 004 sec. 6.1: |f_t / f_n| above 0.35 -> raise the normal force).

#include <array>
#include <cstdint>

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct SlipReflexConfig {
  /// Ratio |f_t| / f_n above which the reflex fires (seed 004: 0.35).
  double threshold = 0.35;
  /// A firing finger releases when its ratio is below threshold * (1 - hysteresis).
  double hysteresis = 0.2;
  /// Ticks a crossing must persist before it counts (debounce), either way.
  int debounce_ticks = 5;
  /// Grip rise while any finger fires (N/s), and decay toward the nominal grip after (N/s).
  double raise_rate = 20.0;
  double decay_rate = 2.0;
  /// The grip never exceeds this (N).
  double max_grip = 10.0;
  /// Contacts with a normal force below this (N) are not judged: the ratio is noise.
  double min_normal_force = 0.2;
};

/// One firing or release, for SLIP_EVENT.
struct SlipEvent {
  enum Action : std::int8_t { kRaiseGrip = 1, kRelease = 2 };
  int finger = -1;
  double ratio = 0.0;
  double threshold = 0.0;
  Action action = kRaiseGrip;
  double grip_before = 0.0;
  double grip_after = 0.0;
  double time = 0.0;
};

class SlipReflex {
 public:
  explicit SlipReflex(const SlipReflexConfig& config = {});

  /// \brief Advance by \p dt with the current per-finger contact forces.
  /// \param[in] force      estimated fingertip force per finger (palm frame, N)
  /// \param[in] normal     inward contact normal per finger (unit, palm frame)
  /// \param[in] in_contact which fingers are in contact
  /// \param[in] nominal    the grip the task asks for (N)
  /// \return the grip to command (N), >= nominal.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  double update(const std::array<Eigen::Vector3d, kNumFingers>& force,
                const std::array<Eigen::Vector3d, kNumFingers>& normal,
                const std::array<bool, kNumFingers>& in_contact, double nominal, double dt,
                double time) noexcept;

  void reset(double grip) noexcept;
  /// \brief Change the firing threshold (|f_t| / f_n, > 0) and the release level with
  /// it; the grip, the firing fingers and the debounce counts are kept (a TASK_COMMAND
  /// that repeats or changes the threshold mid-grasp does not drop a raised grip).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void set_threshold(double threshold) noexcept { config_.threshold = threshold; }
  const SlipReflexConfig& config() const noexcept { return config_; }

  double grip() const { return grip_; }
  double ratio(int finger) const { return ratio_[finger]; }
  bool firing(int finger) const { return firing_[finger]; }
  bool any_firing() const noexcept;

  /// Events since the last clear_events(); at most 16 kept (later ones dropped, counted).
  int num_events() const { return num_events_; }
  const SlipEvent& event(int i) const { return events_[i]; }
  void clear_events() noexcept { num_events_ = 0; }
  std::int64_t dropped_events() const { return dropped_events_; }
  std::int64_t total_firings() const { return total_firings_; }

  /// |f_t| / f_n of a force against an inward normal; 0 if f_n <= 0.
  static double slip_ratio(const Eigen::Vector3d& force, const Eigen::Vector3d& normal) noexcept;

 private:
  void push(const SlipEvent& e) noexcept;

  SlipReflexConfig config_;
  double grip_ = 0.0;
  std::array<double, kNumFingers> ratio_{};
  std::array<bool, kNumFingers> firing_{};
  std::array<int, kNumFingers> count_{};
  static constexpr int kMaxEvents = 16;
  std::array<SlipEvent, kMaxEvents> events_{};
  int num_events_ = 0;
  std::int64_t dropped_events_ = 0;
  std::int64_t total_firings_ = 0;
};

}  // namespace dexhand
