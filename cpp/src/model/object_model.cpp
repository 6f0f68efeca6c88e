#include "dexhand/model/object_model.hpp"

#include "dexhand/model/data_dir.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

namespace dexhand {

ObjectModel ObjectModel::bundled(const std::string& name) {
  return from_urdf(bundled_data_dir() + "/objects/" + name + ".urdf");
}

ObjectModel ObjectModel::from_urdf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open object URDF '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto model = urdf::parseURDF(ss.str());
  if (!model || !model->getRoot()) {
    throw std::runtime_error("object URDF '" + path + "' is not valid URDF");
  }
  const auto link = model->getRoot();
  auto fail = [&](const std::string& msg) {
    throw std::runtime_error("object URDF '" + path + "', link '" + link->name + "': " + msg);
  };
  if (!link->inertial || !(link->inertial->mass > 0.0)) fail("needs an <inertial> with mass > 0");
  if (!link->collision || !link->collision->geometry) fail("needs a <collision> geometry");
  const auto& co = link->collision->origin.position;
  const auto& io = link->inertial->origin.position;
  if (std::abs(co.x) + std::abs(co.y) + std::abs(co.z) > 1e-9 ||
      std::abs(io.x) + std::abs(io.y) + std::abs(io.z) > 1e-9) {
    fail("the collision and inertial origins must be the link origin (the centre of mass)");
  }
  double cx, cy, cz, cw;
  link->collision->origin.rotation.getQuaternion(cx, cy, cz, cw);
  if (std::abs(std::abs(cw) - 1.0) > 1e-9) fail("the collision geometry must not be rotated");
  ObjectModel m;
  m.name = model->getName();
  m.mass = link->inertial->mass;
  const auto& i = *link->inertial;
  Eigen::Matrix3d I;
  I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  double qx, qy, qz, qw;
  i.origin.rotation.getQuaternion(qx, qy, qz, qw);
  const Eigen::Matrix3d Rot = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  m.inertia = Rot * I * Rot.transpose();
  const auto& g = link->collision->geometry;
  if (const auto box = std::dynamic_pointer_cast<urdf::Box>(g)) {
    m.shape = Shape::kBox;
    m.half_extents = 0.5 * Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
  } else if (const auto s = std::dynamic_pointer_cast<urdf::Sphere>(g)) {
    m.shape = Shape::kSphere;
    m.half_extents = Eigen::Vector3d(s->radius, s->radius, s->radius);
  } else if (const auto c = std::dynamic_pointer_cast<urdf::Cylinder>(g)) {
    m.shape = Shape::kCylinder;
    m.half_extents = Eigen::Vector3d(c->radius, c->radius, 0.5 * c->length);
  } else {
    fail("the collision geometry must be a box, sphere or cylinder");
  }
  if (!(m.half_extents.minCoeff() > 0.0)) fail("the collision geometry has a zero dimension");
  return m;
}

}  // namespace dexhand
