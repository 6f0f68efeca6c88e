#include "dexhand/slip/contact_type.hpp"

#include <cmath>
#include <stdexcept>

namespace dexhand::slip {
namespace {

Wrench unit(int index, double sign) {
  Wrench w = Wrench::Zero();
  w(index) = sign;
  return w;
}

void add_pair(std::vector<Wrench>& out, int index) {
  out.push_back(unit(index, 1.0));
  out.push_back(unit(index, -1.0));
}

}  // namespace

std::vector<ContactType> fingertip_contact_types() {
  return {ContactType::kSoftFinger, ContactType::kPointWithFriction,
          ContactType::kPointWithoutFriction, ContactType::kNoContact};
}

ContactType contact_type_from_number(int number) {
  if (number < 1 || number > 8) {
    throw std::invalid_argument("contact type number " + std::to_string(number) +
                                " is not one of 1..8 (seed 000 sec. 2.3: 1 soft finger, 2 point "
                                "with friction, 3 point without friction, 4 no contact)");
  }
  return static_cast<ContactType>(number);
}

std::string contact_type_name(ContactType type) {
  switch (type) {
    case ContactType::kSoftFinger: return "soft finger";
    case ContactType::kPointWithFriction: return "point with friction";
    case ContactType::kPointWithoutFriction: return "point without friction";
    case ContactType::kNoContact: return "no contact";
    case ContactType::kPlaneWithFriction: return "plane with friction";
    case ContactType::kLineWithFriction: return "line with friction";
    case ContactType::kPlaneWithoutFriction: return "plane without friction";
    case ContactType::kLineWithoutFriction: return "line without friction";
  }
  return "unknown";
}

std::vector<Wrench> basis_wrenches(ContactType type) {
  // Indices in [f; m]: 0 fx, 1 fy, 2 fz, 3 mx, 4 my, 5 mz. The normal force only pushes
  // (-z); every other component of fig. 2.2-2.3 is listed with both signs.
  std::vector<Wrench> out;
  const auto normal = [&] { out.push_back(unit(2, -1.0)); };
  switch (type) {
    case ContactType::kPlaneWithFriction:
      add_pair(out, 0); add_pair(out, 1); normal();
      add_pair(out, 3); add_pair(out, 4); add_pair(out, 5);
      break;
    case ContactType::kLineWithFriction:
      add_pair(out, 0); add_pair(out, 1); normal(); add_pair(out, 3); add_pair(out, 5);
      break;
    case ContactType::kSoftFinger:
      add_pair(out, 0); add_pair(out, 1); normal(); add_pair(out, 5);
      break;
    case ContactType::kPlaneWithoutFriction:
      normal(); add_pair(out, 3); add_pair(out, 4);
      break;
    case ContactType::kPointWithFriction:
      add_pair(out, 0); add_pair(out, 1); normal();
      break;
    case ContactType::kLineWithoutFriction:
      normal(); add_pair(out, 3);
      break;
    case ContactType::kPointWithoutFriction:
      normal();
      break;
    case ContactType::kNoContact:
      break;
  }
  return out;
}

SpatialTransform contact_frame(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  if (!point.allFinite()) throw std::invalid_argument("contact_frame: point is not finite");
  if (!normal.allFinite() || normal.norm() == 0.0) {
    throw std::invalid_argument("contact_frame: normal is not finite or is zero");
  }
  const Eigen::Vector3d z = normal.normalized();
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(z(i)) < std::abs(z(axis))) axis = i;
  }
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  const Eigen::Vector3d x = (e - e.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return SpatialTransform(R, point);
}

}  // namespace dexhand::slip
