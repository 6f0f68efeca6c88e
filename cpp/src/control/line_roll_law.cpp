#include "dexhand/control/line_roll_law.hpp"

#include "dexhand/control/force_distribution_bank.hpp"

namespace dexhand {

void line_roll_forces(const TickContext& ctx, const ControllerConfig& config, unsigned active,
                      const ObjectLawOutput& object,
                      const Eigen::Vector3d& reference_angular_velocity,
                      std::array<Eigen::Vector3d, kNumFingers>& force) noexcept {
  for (Eigen::Vector3d& f : force) f.setZero();
  if (!(config.line_roll_stiffness > 0.0 || config.line_roll_damping > 0.0)) return;
  std::array<int, kNumFingers> finger{};
  int n = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    if (active & (1u << f)) {
      if (n == 3) return;
      finger[n++] = f;
    }
  }
  if (n != 3) return;
  const int lone = opposed_contact(finger, ctx.contact, config.line_contact_thickness);
  if (lone < 0) return;
  const Eigen::Vector3d& a = ctx.tip[finger[(lone + 1) % 3]];
  Eigen::Vector3d l = ctx.tip[finger[(lone + 2) % 3]] - a;
  const double len = l.norm();
  if (!(len > 1e-6)) return;
  l /= len;
  Eigen::Vector3d r = ctx.tip[finger[lone]] - a;
  r -= l * l.dot(r);  // from the lone centre's foot on the two centres' line
  const double e_l = object.rotation_error.dot(l);
  const double w_l = (ctx.object_twist.tail<3>() - reference_angular_velocity).dot(l);
  force[finger[lone]] = -(config.line_roll_stiffness * e_l + config.line_roll_damping * w_l) * l.cross(r);
}

}  // namespace dexhand
