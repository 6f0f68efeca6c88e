#pragma once
/// \file
/// The tilt of a thin plate about the line of the two fingers that oppose one (the card:
/// thumb against index and middle, issue 14), held by the tips' rolling.
///
/// Why: round tips on a thin plate push along its normal through their centres, so the
/// squeeze's twist F d about the index-middle line turns the plate until the thumb's
/// contact is on that line (d = 0; force_distribution_bank.hpp, line_contact_thickness).
/// The plate's normal then passes through the thumb's centre and the fingers' centre line,
/// and its tilt about that line is where the tips' rolling put their centres: the thumb's
/// centre r from its foot on the line, |r| = 2 R + t, and a turn by dtheta about the line's
/// direction l moves it by dtheta (l x r). The contact forces cannot hold that tilt
/// (friction carries a twist about the line only at the lever t, 0.76 mm), but each finger's
/// redundant joint can: its null space (N = I - J^+ Jc, finger_law.hpp) is the motion that
/// keeps the tip's material point at the contact still, the tip rolling about it, which
/// moves the centre along the plate and changes no contact force.
///
/// The task: the lone contact's centre is pulled toward where the reference's tilt puts it,
///   f = -(K e_l + D w_l) (l x r),   e_l = e_r . l,  w_l = (w - w_ref) . l
/// with e_r the object's rotation error (object_law.hpp), a force at the tip's centre that
/// finger_law adds as N^T Jv^T f (Jv the centre's linear Jacobian). Measured on the card's
/// stepped pinch (tests/python/test_tasks_card.py): see ControllerConfig::line_roll_stiffness.

#include <array>

#include <Eigen/Core>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/object_law.hpp"
#include "dexhand/control/tick_context.hpp"

namespace dexhand {

/// \brief The force at each grasp finger's tip centre (palm frame, N) that turns a thin plate
/// held across one contact against two back to the reference's tilt about the two's line
/// (the equation in the file comment). Zero for every finger unless exactly three grasp
/// fingers in \p active touch, one of them opposes the other two across less than
/// config.line_contact_thickness (opposed_contact()), and line_roll_stiffness or
/// line_roll_damping is > 0.
/// \param[in] active   bit f: grasp finger f in contact
/// \param[in] object   this tick's object law (its rotation_error, e_r = log(R R_ref^T))
/// \param[in] reference_angular_velocity w_ref (palm frame, rad/s)
/// @note Real-time safe: no allocation, no locks, no I/O.
void line_roll_forces(const TickContext& ctx, const ControllerConfig& config, unsigned active,
                      const ObjectLawOutput& object,
                      const Eigen::Vector3d& reference_angular_velocity,
                      std::array<Eigen::Vector3d, kNumFingers>& force) noexcept;

}  // namespace dexhand
