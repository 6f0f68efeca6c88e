#pragma once
// A TickContext filled as GraspController::measure() fills it, for the per-law tests:
// the real hand model at a three-finger grasp posture (thumb, index, middle) of a sphere
// that touches the three fingertips (rigid_grasp_plant.hpp), with M, C qd, g, the
// fingertips, the contact points and their Jacobians from the model.
#include <vector>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/grasp/fingertip_contact.hpp"
#include "dexhand/model/hand_data.hpp"
#include "rigid_grasp_plant.hpp"

namespace dexhand::testing {

inline const HandModel& utah_hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

struct TickFixture {
  JointVector q0;
  ObjectModel sphere;
  Eigen::Isometry3d pose0 = Eigen::Isometry3d::Identity();
  HandData data;
  TickContext ctx;
  ControllerConfig config;

  explicit TickFixture(const JointVector& qd = JointVector::Zero())
      : data(utah_hand()), ctx(data) {
    q0 << -0.224, 0.104, 1.104, 1.254, 0.023, 0.183, 1.342, 0.926, -0.121, 0.09, 1.541, 0.942,
        0.0, 0.5, 0.5, 0.5;
    sphere = sphere_through_fingertips(utah_hand(), q0, {0, 1, 2}, pose0);
    ctx.q = q0;
    ctx.qd = qd;
    compute_all_terms(utah_hand(), data, ctx.q, ctx.qd);
    ctx.update_finger_mass_inverses();
    ctx.object_pose = pose0;
    for (int f = 0; f < kNumFingers; ++f) {
      const double radius = utah_hand().fingertip_radius(f);
      ctx.tip[f] = data.tip_pose[f].block<3, 1>(0, 3);
      ctx.contact[f] = fingertip_contact(sphere, pose0, ctx.tip[f], radius);
      ctx.Jc[f] = contact_point_jacobian(data.tip_jacobian[f], ctx.contact[f].normal, radius);
      ctx.Jc_prev[f] = ctx.Jc[f];
      ctx.in_contact[f] = f < 3;
    }
    ctx.grip = config.grip;
  }
};

}  // namespace dexhand::testing
