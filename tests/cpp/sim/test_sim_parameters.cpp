// The simulator's parameter tables (sim_parameters.hpp): every field of ActuatorParams and
// SensorParams has exactly one row, and check() refuses exactly the values the row's range
// refuses. Expected values: the structs' layout (all fields are doubles, so the struct's
// size is the number of fields times sizeof(double), and each row's member is a distinct
// offset), and the rules check() applied before the tables (actuators: v >= 0, inf allowed
// as "none", NaN refused; sensors: finite and >= 0), spelled out again here.
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dexhand/sim/sim_parameters.hpp"

namespace dexhand::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kProbes[] = {-kInf, -1.0, -1e-300, -0.0, 0.0, 1e-300, 0.005, 1.0, 5000.0, 1e300, kInf, kNaN};

template <class Params>
void expect_one_row_per_field(const std::vector<SimParameter<Params>>& rows) {
  static_assert(std::is_standard_layout_v<Params>);
  EXPECT_EQ(rows.size() * sizeof(double), sizeof(Params)) << "a field without a row (or a row too many)";
  Params p{};
  std::set<const void*> fields;
  std::set<std::string> names;
  for (const auto& row : rows) {
    fields.insert(&(p.*row.field));
    names.insert(row.member);
    EXPECT_TRUE(row.accepts(Params{}.*row.field)) << row.member << ": its default is out of its range";
    EXPECT_FALSE(row.accepts(kNaN)) << row.member;
    EXPECT_GT(std::string(row.doc).size(), 0u) << row.member;
    EXPECT_GT(std::string(row.unit).size(), 0u) << row.member;
  }
  EXPECT_EQ(fields.size(), rows.size()) << "two rows name the same field";
  EXPECT_EQ(names.size(), rows.size()) << "two rows have the same name";
}

TEST(SimParameters, EveryFieldHasOneRow) {
  expect_one_row_per_field(actuator_parameters());
  expect_one_row_per_field(sensor_parameters());
}

template <class Params, class Rule>
void expect_check_refuses_what_the_rule_refuses(const std::vector<SimParameter<Params>>& rows,
                                                const char* struct_name, Rule old_rule) {
  for (const auto& row : rows) {
    for (double v : kProbes) {
      Params p;
      p.*row.field = v;
      EXPECT_EQ(row.accepts(v), old_rule(v)) << row.member << " = " << v;
      if (old_rule(v)) {
        EXPECT_NO_THROW(p.check()) << row.member << " = " << v;
      } else {
        try {
          p.check();
          ADD_FAILURE() << row.member << " = " << v << " accepted";
        } catch (const std::invalid_argument& e) {
          const std::string want = std::string(struct_name) + "." + row.member + " must be in ";
          EXPECT_EQ(std::string(e.what()).rfind(want, 0), 0u) << e.what();
        }
      }
    }
  }
}

TEST(SimParameters, CheckRefusesWhatTheRangeRefuses) {
  expect_check_refuses_what_the_rule_refuses(actuator_parameters(), "ActuatorParams",
                                             [](double v) { return v >= 0.0; });
  expect_check_refuses_what_the_rule_refuses(sensor_parameters(), "SensorParams",
                                             [](double v) { return v >= 0.0 && std::isfinite(v); });
}

TEST(SimParameters, RangeTextSaysTheBounds) {
  EXPECT_EQ(actuator_parameters()[1].range_text(), "[0, inf] N/s");   // max_rate: inf = no limit
  EXPECT_EQ(sensor_parameters()[0].range_text(), "[0, inf) rad");     // joint_noise_std: finite
}

}  // namespace
}  // namespace dexhand::sim
