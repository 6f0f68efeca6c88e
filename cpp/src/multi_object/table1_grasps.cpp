#include "dexhand/multi_object/table1_grasps.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace dexhand {
namespace {

constexpr double kMm = 1e-3;
constexpr double kMu = 0.5;

GraspObject disc(double x_mm, double y_mm, double r_mm) {
  GraspObject o;
  o.center = Eigen::Vector3d(x_mm, y_mm, 0) * kMm;
  o.mass = 1.0;
  const double R = r_mm * kMm;
  o.inertia = Eigen::Matrix3d::Identity() * (0.5 * o.mass * R * R);
  return o;
}

// A finger on object i at centre + (dx, dy) mm, pushing toward the centre.
FingerObjectContact finger(const std::vector<GraspObject>& objs, int i, double dx_mm,
                           double dy_mm) {
  FingerObjectContact c;
  c.object = i;
  c.point = objs[static_cast<size_t>(i)].center + Eigen::Vector3d(dx_mm, dy_mm, 0) * kMm;
  c.normal = -Eigen::Vector3d(dx_mm, dy_mm, 0).normalized();
  c.mu = kMu;
  return c;
}

// Contact between discs i < l at point (x, y) mm; normal into i.
ObjectObjectContact touch(const std::vector<GraspObject>& objs, int i, int l, double x_mm,
                          double y_mm) {
  ObjectObjectContact c;
  c.object_i = i;
  c.object_l = l;
  c.point = Eigen::Vector3d(x_mm, y_mm, 0) * kMm;
  c.normal = (objs[static_cast<size_t>(i)].center - c.point).normalized();
  c.mu = kMu;
  return c;
}

}  // namespace

MultiObjectGrasp table1_grasp(char which) {
  std::vector<GraspObject> objs;
  std::vector<FingerObjectContact> fingers;
  std::vector<ObjectObjectContact> contacts;
  switch (which) {
    case 'a':
    case 'b':
    case 'c': {
      objs = {disc(-25, 0, 25), disc(25, 0, 25)};
      contacts = {touch(objs, 0, 1, 0, 0)};
      if (which == 'b') {
        fingers = {finger(objs, 0, -25, 0), finger(objs, 1, 25, 0)};
      } else {
        fingers = {finger(objs, 0, -15, -20), finger(objs, 1, 15, -20)};
      }
      if (which == 'c') {
        fingers.push_back(finger(objs, 0, -15, 20));
        fingers.push_back(finger(objs, 1, 15, 20));
      }
      break;
    }
    case 'd': {
      objs = {disc(0, 0, 25), disc(100, 0, 75), disc(0, 75, 50), disc(72, 96, 25)};
      contacts = {touch(objs, 0, 1, 25, 0), touch(objs, 0, 2, 0, 25), touch(objs, 1, 2, 40, 45),
                  touch(objs, 1, 3, 79, 72), touch(objs, 2, 3, 48, 89)};
      fingers = {finger(objs, 0, -25, 0), finger(objs, 1, 45, -60), finger(objs, 2, -50, 0),
                 finger(objs, 3, 15, 20)};
      break;
    }
    default:
      throw std::invalid_argument(std::string("table1_grasp: no grasp '") + which +
                                  "' (table 1 has a, b, c, d)");
  }
  return MultiObjectGrasp(GraspSpace::kPlanar, std::move(objs), std::move(fingers),
                          std::move(contacts));
}

}  // namespace dexhand
