#include "dexhand/control/internal_force_law.hpp"

namespace dexhand {

void internal_force_law(const TickContext& ctx, const ControllerConfig& config, unsigned active,
                        const std::array<Eigen::Vector3d, kNumFingers>& desired, bool saturated,
                        InternalForceState& state, InternalForceOutput& out) noexcept {
  std::array<Eigen::Vector3d, kNumFingers> points;
  FingerForces df = FingerForces::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    points[f] = ctx.contact[f].point;
    if (active & (1u << f)) df.segment<3>(3 * f) = ctx.force[f] - desired[f];
  }
  const InternalForceProjector internal(
      palm_grasp_matrix(points, active, ctx.object_pose.translation()));
  out.error = internal(df);
  state.integral = internal(state.integral + (saturated ? 0.0 : config.dt) * out.error);
  const double cmax = config.max_internal_correction;
  const double cnorm = config.ks_internal * state.integral.norm();
  if (cnorm > cmax) state.integral *= cmax / cnorm;
  out.correction = config.ks_internal * state.integral;
}

}  // namespace dexhand
