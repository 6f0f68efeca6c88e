#include "dexhand/model/hand_model.hpp"

#include "dexhand/model/data_dir.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "dexhand/model/urdf_to_kdl.hpp"

namespace dexhand {

namespace {

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + std::string(what) + " '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string default_tendon_path(const std::string& urdf_path) {
  const std::string ext = ".urdf";
  if (urdf_path.size() > ext.size() &&
      urdf_path.compare(urdf_path.size() - ext.size(), ext.size(), ext) == 0) {
    return urdf_path.substr(0, urdf_path.size() - ext.size()) + ".tendons.yaml";
  }
  return urdf_path + ".tendons.yaml";
}

}  // namespace

std::string HandModel::default_urdf_path() {
  return bundled_data_dir() + "/utah_mit_hand.urdf";
}

int HandModel::finger_index(const std::string& name) const {
  for (int f = 0; f < kNumFingers; ++f) {
    if (finger_names()[f] == name) return f;
  }
  throw std::invalid_argument("unknown finger '" + name +
                              "' (fingers: thumb, index, middle, ring)");
}

HandModel HandModel::from_urdf(const std::string& urdf_path, const std::string& tendon_path_in) {
  const std::string xml = read_file(urdf_path, "URDF");
  check_joint_limits_name_both_bounds(xml, urdf_path);
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) {
    throw std::runtime_error("URDF '" + urdf_path +
                             "' is not valid URDF (urdfdom could not parse it; run "
                             "check_urdf on it for details)");
  }
  HandModel m;
  m.urdf_path_ = urdf_path;
  m.tree_ = urdf_to_kdl_tree(*urdf_model, urdf_path);
  const std::string root = m.tree_.getRootSegment()->first;

  for (int f = 0; f < kNumFingers; ++f) {
    const std::string& finger = finger_names()[f];
    const std::string tip = finger + "_tip";
    const auto tip_link = urdf_model->getLink(tip);
    if (!tip_link) {
      throw std::runtime_error("URDF '" + urdf_path + "' has no link '" + tip +
                               "': expected fingers thumb, index, middle, ring, each ending "
                               "in a link F_tip");
    }
    if (!m.tree_.getChain(root, tip, m.chains_[f])) {
      throw std::runtime_error("URDF '" + urdf_path + "': no chain from '" + root + "' to '" +
                               tip + "'");
    }
    // The chain's movable joints must be exactly F_abd, F_mcp, F_pip, F_dip, in order.
    std::vector<std::string> movable;
    for (const auto& seg : m.chains_[f].segments) {
      if (seg.getJoint().getType() != KDL::Joint::Fixed) movable.push_back(seg.getJoint().getName());
    }
    for (int j = 0; j < kJointsPerFinger; ++j) {
      const std::string expected = finger + "_" + joint_suffixes()[j];
      if (static_cast<int>(movable.size()) != kJointsPerFinger || movable[j] != expected) {
        std::string got;
        for (const auto& n : movable) got += (got.empty() ? "" : ", ") + n;
        throw std::runtime_error("URDF '" + urdf_path + "': finger '" + finger +
                                 "' must have the revolute joints " + finger + "_abd, " + finger +
                                 "_mcp, " + finger + "_pip, " + finger + "_dip in order; found [" +
                                 got + "]");
      }
      const auto joint = urdf_model->getJoint(expected);
      if (joint->type != urdf::Joint::REVOLUTE || !joint->limits) {
        throw std::runtime_error("URDF '" + urdf_path + "': joint '" + expected +
                                 "' must be revolute with <limit>");
      }
      const int i = f * kJointsPerFinger + j;
      m.joint_names_.push_back(expected);
      m.lower_[i] = joint->limits->lower;
      m.upper_[i] = joint->limits->upper;
      m.velocity_[i] = joint->limits->velocity;
      m.effort_[i] = joint->limits->effort;
      if (!(m.lower_[i] < m.upper_[i])) {
        throw std::runtime_error("URDF '" + urdf_path + "': joint '" + expected +
                                 "' has lower limit >= upper limit");
      }
    }
    const auto sphere = tip_link->collision && tip_link->collision->geometry
                            ? std::dynamic_pointer_cast<urdf::Sphere>(tip_link->collision->geometry)
                            : nullptr;
    if (!sphere || !(sphere->radius > 0.0)) {
      throw std::runtime_error("URDF '" + urdf_path + "': link '" + tip +
                               "' needs a <sphere> collision geometry (the fingertip)");
    }
    m.tip_radius_[f] = sphere->radius;
  }

  // Tendon routing (the sidecar file; format in urdf/README.md).
  const std::string tendon_path =
      tendon_path_in.empty() ? default_tendon_path(urdf_path) : tendon_path_in;
  const std::string tendon_text = read_file(tendon_path, "tendon file");
  auto fail = [&](const std::string& msg) {
    throw std::runtime_error("tendon file '" + tendon_path + "': " + msg);
  };
  YAML::Node doc;
  try {
    doc = YAML::Load(tendon_text);
  } catch (const YAML::Exception& e) {
    fail(std::string("not valid YAML: ") + e.what());
  }
  std::map<std::string, int> joint_index;
  for (int i = 0; i < kNumJoints; ++i) joint_index[m.joint_names_[i]] = i;
  try {
    double default_min = doc["tension_limits"]["min"].as<double>();
    double default_max = doc["tension_limits"]["max"].as<double>();
    if (!(default_min >= 0.0 && default_max > default_min)) {
      fail("tension_limits must satisfy 0 <= min < max");
    }
    const YAML::Node list = doc["tendons"];
    if (!list || !list.IsSequence() || list.size() != static_cast<size_t>(kNumTendons)) {
      fail("'tendons' must be a list of 32 tendons (a flexor and an extensor per joint)");
    }
    for (int k = 0; k < kNumTendons; ++k) {
      const YAML::Node t = list[k];
      Tendon tendon;
      tendon.name = t["name"].as<std::string>();
      const std::string joint = t["joint"].as<std::string>();
      const std::string kind = t["kind"].as<std::string>();
      // Order: for each joint, its flexor then its extensor.
      const int expected_joint = k / 2;
      const bool expected_flexor = (k % 2) == 0;
      if (joint != m.joint_names_[expected_joint] || kind != (expected_flexor ? "flexor" : "extensor")) {
        fail("tendon " + std::to_string(k) + " ('" + tendon.name + "') must be the " +
             (expected_flexor ? "flexor" : "extensor") + " of " + m.joint_names_[expected_joint]);
      }
      tendon.joint = expected_joint;
      tendon.flexor = expected_flexor;
      tendon.tension_min = t["tension_min"] ? t["tension_min"].as<double>() : default_min;
      tendon.tension_max = t["tension_max"] ? t["tension_max"].as<double>() : default_max;
      if (!(tendon.tension_min >= 0.0 && tendon.tension_max > tendon.tension_min)) {
        fail("tendon '" + tendon.name + "': tension limits must satisfy 0 <= min < max");
      }
      const int finger = expected_joint / kJointsPerFinger;
      for (const auto& p : t["pulleys"]) {
        const std::string pj = p.first.as<std::string>();
        const double arm = p.second.as<double>();
        const auto it = joint_index.find(pj);
        if (it == joint_index.end()) fail("tendon '" + tendon.name + "': unknown joint '" + pj + "'");
        const int i = it->second;
        // A tendon runs over its own joint and the proximal joints of its finger only.
        if (i / kJointsPerFinger != finger || i > expected_joint) {
          fail("tendon '" + tendon.name + "' cannot cross joint '" + pj +
               "': a tendon crosses only its own joint and the proximal joints of its finger");
        }
        if (!std::isfinite(arm) || std::abs(arm) > 0.1) {
          fail("tendon '" + tendon.name + "': moment arm at '" + pj + "' must be finite, |r| <= 0.1 m");
        }
        m.R_(i, k) = arm;
      }
      const double own = m.R_(expected_joint, k);
      if (expected_flexor ? !(own > 0.0) : !(own < 0.0)) {
        fail("tendon '" + tendon.name + "' needs a " + (expected_flexor ? "positive" : "negative") +
             " moment arm at its own joint " + joint);
      }
      m.tension_min_[k] = tendon.tension_min;
      m.tension_max_[k] = tendon.tension_max;
      m.tendon_names_.push_back(tendon.name);
      m.tendons_.push_back(tendon);
    }
  } catch (const YAML::Exception& e) {
    fail(std::string("missing or malformed entry: ") + e.what());
  }
  return m;
}

void check_joint_vector(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) {
  if (v.size() != kNumJoints) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(kNumJoints) +
                                " (one per joint, in joint_names order)");
  }
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) +
                                  "] is not finite");
    }
  }
}

}  // namespace dexhand
