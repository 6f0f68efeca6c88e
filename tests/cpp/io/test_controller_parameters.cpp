// The controller's parameter table (controller_parameters.hpp) is the one place a range
// is written: every row has one range; for every row the values just outside it (and NaN,
// and a fraction for an integer) are refused alike by the table, by
// ControllerConfig::validate() and by the daemon's YAML reader, each naming the key; the
// shipped config/daemon.yaml holds every row that the file sets, at its default. (The
// binding's refusals: tests/python/test_controller_parameters.py.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "dexhand/control/controller_parameters.hpp"
#include "dexhand/io/daemon_config.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel h = HandModel::from_urdf(HandModel::default_urdf_path());
  return h;
}

using Type = ConfigParameter::Type;

// Values the row must refuse: just outside each end, NaN, a fraction for integers.
std::vector<double> outside(const ConfigParameter& p) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> v{std::numeric_limits<double>::quiet_NaN()};
  const bool integer = p.type == Type::kInt || p.type == Type::kUnsigned;
  if (integer) {
    v.push_back(p.lo - 1.0);
    v.push_back(p.hi + 1.0);
    v.push_back(p.lo + 0.5);
  } else {
    v.push_back(p.lo_open ? p.lo : std::nextafter(p.lo, -inf));
    v.push_back(p.hi_open ? p.hi : std::nextafter(p.hi, inf));
  }
  return v;
}

void set_value(const ConfigParameter& p, ControllerConfig& c, double v) {
  void* f = p.field_in(c);
  switch (p.type) {
    case Type::kDouble: *static_cast<double*>(f) = v; break;
    case Type::kInt: *static_cast<int*>(f) = static_cast<int>(v); break;
    case Type::kUnsigned: *static_cast<unsigned*>(f) = static_cast<unsigned>(v); break;
    case Type::kVector3: *static_cast<Eigen::Vector3d*>(f) = Eigen::Vector3d::Constant(v); break;
    case Type::kString: break;
  }
}

std::string yaml_for(const ConfigParameter& p, double v) {
  char num[64];
  if (std::isnan(v)) {
    std::snprintf(num, sizeof num, ".nan");
  } else {
    std::snprintf(num, sizeof num, "%.17g", v);
  }
  std::string value = num;
  if (p.type == Type::kVector3) value = "[" + value + ", " + value + ", " + value + "]";
  const std::string name = p.name();
  const auto dot = name.find('.');
  if (dot == std::string::npos) return "controller:\n  " + name + ": " + value + "\n";
  return "controller:\n  " + name.substr(0, dot) + ":\n    " + name.substr(dot + 1) + ": " + value + "\n";
}

TEST(ControllerParameters, EveryRowHasOneNameOneRangeAUnitAndADoc) {
  std::set<std::string> names;
  for (const ConfigParameter& p : controller_parameters()) {
    EXPECT_TRUE(names.insert(p.name()).second) << p.name() << " twice";
    EXPECT_NE(std::string(p.unit), "") << p.name();
    EXPECT_GT(std::string(p.doc).size(), 10u) << p.name();
    if (p.type != Type::kString) {
      EXPECT_LT(p.lo, p.hi) << p.name();
    }
    EXPECT_EQ(find_controller_parameter(p.name()), &p);
  }
  // 53 fields of ControllerConfig (tendon_rows, tendon_margin, grasp_stiffness_rolling,
  // line_contact_thickness, line_roll_stiffness, line_roll_damping: issue 14; joint_hold_kp,
  // joint_hold_kd, joint_torque_damping: issue 17), 7 of the slip reflex, 3 of the contact tracker, 4 of the
  // estimator (counted in the headers; a field added there without a row fails here or in
  // the Python test, which compares the table with the binding's properties).
  EXPECT_EQ(names.size(), 53u + 7u + 3u + 4u);
}

TEST(ControllerParameters, TheDefaultsAreInsideTheirRanges) {
  const ControllerConfig c;
  EXPECT_NO_THROW(check_controller_ranges(c));
  EXPECT_NO_THROW(c.validate(hand()));
  EXPECT_NO_THROW(parse_daemon_config("", "empty", hand()));
}

TEST(ControllerParameters, TableValidateAndYamlReaderRefuseTheSameValues) {
  int checked = 0;
  for (const ConfigParameter& p : controller_parameters()) {
    if (p.type == Type::kString) {
      ControllerConfig c;
      *static_cast<std::string*>(p.field_in(c)) = "";
      EXPECT_THROW(c.validate(hand()), std::invalid_argument) << p.name();
      continue;
    }
    for (double v : outside(p)) {
      EXPECT_FALSE(p.accepts(v)) << p.name() << " " << v;
      ControllerConfig c;
      set_value(p, c, v);
      bool refused = false;
      try {
        c.validate(hand());
      } catch (const std::invalid_argument& e) {
        refused = true;
        EXPECT_NE(std::string(e.what()).find(p.name()), std::string::npos) << e.what();
      }
      // An int field cannot hold NaN or a fraction: the table and the YAML reader refuse
      // them before they reach the struct.
      const bool representable = !(p.type == Type::kInt || p.type == Type::kUnsigned) ||
                                 (std::isfinite(v) && v == std::floor(v));
      if (representable) {
        EXPECT_TRUE(refused) << p.name() << " = " << v;
      }
      if (!p.in_file) continue;
      const std::string yaml = yaml_for(p, v);
      try {
        parse_daemon_config(yaml, "t.yaml", hand());
        ADD_FAILURE() << "the YAML reader took " << yaml;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("controller." + p.name()), std::string::npos)
            << e.what();
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
  // Just inside a closed end is taken by all three (where no cross-field rule objects).
  const ConfigParameter* ks = find_controller_parameter("hybrid_force_gain");
  ASSERT_NE(ks, nullptr);
  EXPECT_TRUE(ks->accepts(std::nextafter(2.0, 0.0)));
  EXPECT_FALSE(ks->accepts(2.0));
  EXPECT_NO_THROW(parse_daemon_config("controller:\n  hybrid_force_gain: 1.9999\n", "t", hand()));
}

TEST(ControllerParameters, CrossFieldRulesAreCheckedOnceBesideTheTable) {
  ControllerConfig c;
  c.ks_internal = 1000.0;  // in its own range, but ks_internal * dt = 1
  EXPECT_NO_THROW(check_controller_ranges(c));
  EXPECT_THROW(check_controller_rules(c, hand()), std::invalid_argument);
  // The daemon at 500 Hz: dt = 2 ms, so 600 1/s is refused there and taken at 1 kHz.
  EXPECT_NO_THROW(parse_daemon_config("controller:\n  ks_internal: 600\n", "t", hand()));
  EXPECT_THROW(parse_daemon_config("daemon:\n  rate_hz: 500\ncontroller:\n  ks_internal: 600\n", "t",
                                   hand()),
               std::invalid_argument);
  c = ControllerConfig();
  c.ki_position = c.kv_position * c.kp_position;
  EXPECT_THROW(check_controller_rules(c, hand()), std::invalid_argument);
}

TEST(ControllerParameters, ShippedDaemonYamlHoldsEveryRowAtItsDefault) {
  const DaemonConfig file = load_daemon_config("config/daemon.yaml", hand());
  ControllerConfig from_file = file.controller;
  ControllerConfig def;
  def.dt = from_file.dt;
  def.estimator.dt = from_file.estimator.dt;
  for (const ConfigParameter& p : controller_parameters()) {
    void* a = p.field_in(from_file);
    void* b = p.field_in(def);
    bool same = false;
    switch (p.type) {
      case Type::kDouble: same = *static_cast<double*>(a) == *static_cast<double*>(b); break;
      case Type::kInt: same = *static_cast<int*>(a) == *static_cast<int*>(b); break;
      case Type::kUnsigned: same = *static_cast<unsigned*>(a) == *static_cast<unsigned*>(b); break;
      case Type::kString: same = *static_cast<std::string*>(a) == *static_cast<std::string*>(b); break;
      case Type::kVector3:
        same = *static_cast<Eigen::Vector3d*>(a) == *static_cast<Eigen::Vector3d*>(b);
        break;
    }
    EXPECT_TRUE(same) << p.name() << " in config/daemon.yaml differs from the default";
  }
  // And every in-file row is a key of the reader (so also listed by the existing test).
  const std::vector<std::string> keys = daemon_config_keys();
  for (const ConfigParameter& p : controller_parameters()) {
    const bool listed = std::find(keys.begin(), keys.end(), "controller." + p.name()) != keys.end();
    EXPECT_EQ(listed, p.in_file) << p.name();
  }
}

}  // namespace
}  // namespace dexhand
