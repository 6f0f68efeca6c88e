// link_point_jacobian: Jacobians of points on inner links (seed 001's enveloping
// contacts), checked against central finite differences of the point's own position
// and, at the fingertip, against HandData's KDL-based fingertip Jacobian.
#include <gtest/gtest.h>

#include "dexhand/model/hand_data.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/model/link_point_jacobian.hpp"

using namespace dexhand;

namespace {
const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}
}  // namespace

TEST(LinkPointJacobian, MatchesFiniteDifferencesOnEveryInnerLink) {
  const HandModel& m = hand();
  JointVector q = 0.3 * m.lower_limits() + 0.7 * m.upper_limits();
  const Eigen::Vector3d local(0.004, -0.003, 0.01);
  const double h = 1e-6;
  for (const std::string& f : finger_names()) {
    for (const char* link : {"_knuckle", "_proximal", "_middle", "_distal", "_tip"}) {
      const std::string name = f + link;
      const LinkPointJacobian J = link_point_jacobian(m, q, name, local);
      EXPECT_EQ(J.finger, m.finger_index(f));
      for (int j = 0; j < kJointsPerFinger; ++j) {
        JointVector qp = q, qm = q;
        qp[J.finger * 4 + j] += h;
        qm[J.finger * 4 + j] -= h;
        const Eigen::Vector3d v = (link_point_jacobian(m, qp, name, local).point -
                                   link_point_jacobian(m, qm, name, local).point) /
                                  (2 * h);
        EXPECT_LT((v - J.jacobian.col(j)).norm(), 1e-7) << name << " joint " << j;
      }
      // A joint after the link does not move the point.
      if (std::string(link) == "_proximal") {
        EXPECT_EQ(J.jacobian.col(2).norm(), 0.0);
        EXPECT_EQ(J.jacobian.col(3).norm(), 0.0);
        EXPECT_GT(J.jacobian.col(1).norm(), 1e-3);
      }
    }
  }
}

TEST(LinkPointJacobian, TipOriginEqualsFingertipJacobian) {
  const HandModel& m = hand();
  HandData d(m);
  const JointVector q = 0.5 * (m.lower_limits() + m.upper_limits());
  fingertip_jacobians(m, d, q);
  for (int f = 0; f < kNumFingers; ++f) {
    const LinkPointJacobian J =
        link_point_jacobian(m, q, finger_names()[f] + "_tip", Eigen::Vector3d::Zero());
    EXPECT_LT((J.point - d.tip_pose[f].block<3, 1>(0, 3)).norm(), 1e-12);
    EXPECT_LT((J.jacobian - d.tip_jacobian[f].topRows<3>()).norm(), 1e-12);
  }
}

TEST(LinkPointJacobian, BadInputIsNamed) {
  const HandModel& m = hand();
  const JointVector q = JointVector::Zero();
  try {
    link_point_jacobian(m, q, "palm_of_the_hand", Eigen::Vector3d::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("palm_of_the_hand"), std::string::npos);
  }
  JointVector bad = q;
  bad[3] = std::nan("");
  EXPECT_THROW(link_point_jacobian(m, bad, "index_tip", Eigen::Vector3d::Zero()),
               std::invalid_argument);
}
