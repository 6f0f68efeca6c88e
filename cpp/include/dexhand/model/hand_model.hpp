#pragma once
/// \file
/// HandModel: the immutable description of a tendon-driven hand, built from a URDF
/// (parsed by urdfdom, converted to KDL by urdf_to_kdl.hpp) and its tendon-routing
/// sidecar file. Scratch memory for the algorithms lives in HandData (hand_data.hpp),
/// the Model/Data split of Pinocchio (STYLE.md).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <kdl/tree.hpp>

namespace dexhand {

/// Utah-MIT hand: 4 fingers of 4 revolute joints, a flexor and an extensor per joint.
constexpr int kNumFingers = 4;
constexpr int kJointsPerFinger = 4;
constexpr int kNumJoints = kNumFingers * kJointsPerFinger;
constexpr int kNumTendons = 2 * kNumJoints;

using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
using TendonVector = Eigen::Matrix<double, kNumTendons, 1>;
using TendonMatrix = Eigen::Matrix<double, kNumJoints, kNumTendons>;
using FingerJacobian = Eigen::Matrix<double, 6, kJointsPerFinger>;
using Pose = Eigen::Matrix4d;

/// Finger names in model order; finger f owns joints [4f, 4f + 4).
inline const std::array<std::string, kNumFingers>& finger_names() {
  static const std::array<std::string, kNumFingers> names{"thumb", "index", "middle", "ring"};
  return names;
}

/// Joint suffixes in chain order: abduction, then three flexion joints.
inline const std::array<std::string, kJointsPerFinger>& joint_suffixes() {
  static const std::array<std::string, kJointsPerFinger> s{"abd", "mcp", "pip", "dip"};
  return s;
}

/// One tendon of the routing file: where it ends and the pulleys it runs over.
struct Tendon {
  std::string name;   ///< e.g. "index_pip_flexor"
  int joint = -1;     ///< index of the joint on whose child link it ends
  bool flexor = true; ///< flexor (pulls toward positive angle at its own joint) or extensor
  double tension_min = 0.0;  ///< N
  double tension_max = 0.0;  ///< N
};

class HandModel {
 public:
  /// \brief Load the hand from a URDF and its tendon file.
  /// \param[in] urdf_path   URDF with links palm and F_{knuckle,proximal,middle,distal,tip}
  ///                        and joints F_{abd,mcp,pip,dip} for F in finger_names().
  /// \param[in] tendon_path tendon routing (YAML); empty = the URDF's path with
  ///                        ".urdf" replaced by ".tendons.yaml".
  /// \throws std::runtime_error naming the file and what is wrong in it.
  static HandModel from_urdf(const std::string& urdf_path, const std::string& tendon_path = "");

  /// Path of the bundled Utah-MIT hand URDF, found at run time (bundled_data_dir()).
  /// \throws std::runtime_error if the bundled files are not found.
  static std::string default_urdf_path();

  int num_joints() const { return kNumJoints; }
  int num_tendons() const { return kNumTendons; }
  int num_fingers() const { return kNumFingers; }

  /// Finger index of a name in finger_names(). \throws std::invalid_argument if unknown.
  int finger_index(const std::string& name) const;

  /// Joint names in q order: thumb_abd, thumb_mcp, ..., ring_dip (dim 16).
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// Tendon names in T order: for each joint its flexor, then its extensor (dim 32).
  const std::vector<std::string>& tendon_names() const { return tendon_names_; }
  const std::vector<Tendon>& tendons() const { return tendons_; }

  /// Joint position limits (rad), velocity limits (rad/s), effort limits (N m), dim 16.
  const JointVector& lower_limits() const { return lower_; }
  const JointVector& upper_limits() const { return upper_; }
  const JointVector& velocity_limits() const { return velocity_; }
  const JointVector& effort_limits() const { return effort_; }

  /// Tendon routing matrix R (16 x 32): tau = R T, T >= 0 (N -> N m).
  const TendonMatrix& tendon_matrix() const { return R_; }
  /// Tendon tension limits (N), dim 32.
  const TendonVector& tension_min() const { return tension_min_; }
  const TendonVector& tension_max() const { return tension_max_; }

  /// Radius of finger f's fingertip sphere (m), centred at the F_tip frame origin.
  double fingertip_radius(int finger) const { return tip_radius_[finger]; }

  /// The whole hand as a KDL tree rooted at the palm, and one chain palm -> F_tip per finger.
  const KDL::Tree& tree() const { return tree_; }
  const KDL::Chain& chain(int finger) const { return chains_[finger]; }

  const std::string& urdf_path() const { return urdf_path_; }

 private:
  HandModel() = default;

  std::string urdf_path_;
  KDL::Tree tree_;
  std::array<KDL::Chain, kNumFingers> chains_;
  std::array<double, kNumFingers> tip_radius_{};
  std::vector<std::string> joint_names_;
  std::vector<std::string> tendon_names_;
  std::vector<Tendon> tendons_;
  JointVector lower_, upper_, velocity_, effort_;
  TendonMatrix R_ = TendonMatrix::Zero();
  TendonVector tension_min_, tension_max_;
};

/// \brief Check a joint-space vector at an API boundary (not in the loop).
/// \throws std::invalid_argument naming \p what if it has not 16 entries or a non-finite one.
void check_joint_vector(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what);

}  // namespace dexhand
