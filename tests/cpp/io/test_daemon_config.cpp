// The daemon's YAML config: config/daemon.yaml holds every key at its default; bad files,
// keys and values are refused naming the key (and line) and the allowed range.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "dexhand/io/daemon_config.hpp"
#include "dexhand/model/data_dir.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel h = HandModel::from_urdf(HandModel::default_urdf_path());
  return h;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_daemon_config(yaml, "test.yaml", hand());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& yaml, std::initializer_list<const char*> parts) {
  const std::string e = error_of(yaml);
  ASSERT_FALSE(e.empty()) << "accepted:\n" << yaml;
  for (const char* p : parts) EXPECT_NE(e.find(p), std::string::npos) << e << "\n(wanted: " << p << ")";
}

TEST(DaemonConfig, ShippedFileHoldsEveryKeyAtTheDefaults) {
  std::ifstream in("config/daemon.yaml");
  ASSERT_TRUE(in) << "run from the repository root";
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  for (const std::string& key : daemon_config_keys()) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    EXPECT_NE(text.find("\n" + std::string(2 * static_cast<std::size_t>(
                                                  std::count(key.begin(), key.end(), '.')),
                                              ' ') +
                        leaf + ":"),
              std::string::npos)
        << key << " missing from config/daemon.yaml";
  }
  const DaemonConfig file = load_daemon_config("config/daemon.yaml", hand());
  const DaemonConfig def = parse_daemon_config("", "empty", hand());
  const ControllerConfig cc;
  EXPECT_EQ(file.controller.kp_position, cc.kp_position);
  EXPECT_EQ(file.controller.grasp_fingers, cc.grasp_fingers);
  EXPECT_EQ(file.controller.slip.threshold, cc.slip.threshold);
  EXPECT_EQ(file.controller.estimator.filter_hz, cc.estimator.filter_hz);
  EXPECT_EQ(file.controller.contact.max_gap, cc.contact.max_gap);
  EXPECT_EQ(file.controller.close_threshold, cc.close_threshold);
  EXPECT_EQ(file.controller.object, cc.object);
  EXPECT_EQ(file.controller.gravity, cc.gravity);
  EXPECT_EQ(file.daemon.lcm_url, def.daemon.lcm_url);
  EXPECT_EQ(file.daemon.watchdog.timeout, 0.02);
  EXPECT_EQ(file.daemon.watchdog.resume_within, 0.2);
  EXPECT_EQ(file.daemon.watchdog.ride_through, 0.15);
  EXPECT_EQ(file.daemon.outputs.controller_stats, "CONTROLLER_STATS");
  EXPECT_EQ(file.controller.dt, 1e-3);
}

TEST(DaemonConfig, ValuesAreRead) {
  const DaemonConfig c = parse_daemon_config(
      "daemon:\n  rate_hz: 500\n  watchdog: {timeout: 0.05, resume_within: 0.5}\n"
      "  channels: {hand_state: HS2}\ncontroller:\n  kp_position: 50\n  slip:\n    threshold: 0.4\n",
      "t", hand());
  EXPECT_EQ(c.daemon.rate_hz, 500.0);
  EXPECT_EQ(c.controller.dt, 0.002);
  EXPECT_EQ(c.controller.estimator.dt, 0.002);
  EXPECT_EQ(c.daemon.watchdog.timeout, 0.05);
  EXPECT_EQ(c.daemon.inputs.hand_state, "HS2");
  EXPECT_EQ(c.controller.kp_position, 50.0);
  EXPECT_EQ(c.controller.slip.threshold, 0.4);
}

TEST(DaemonConfig, RefusesUnknownKeys) {
  expect_error("controller:\n  kp_postion: 1\n", {"test.yaml:2", "unknown key 'controller.kp_postion'", "kp_position"});
  expect_error("deamon:\n  rate_hz: 1\n", {"unknown key 'deamon'"});
  expect_error("controller:\n  slip:\n    treshold: 0.3\n", {"controller.slip.treshold"});
}

TEST(DaemonConfig, RefusesOutOfRangeNamingKeyAndRange) {
  expect_error("controller:\n  kp_position: -1\n", {"test.yaml:2", "controller.kp_position", "allowed"});
  expect_error("daemon:\n  rate_hz: 50000\n", {"daemon.rate_hz", "[100, 5000]"});
  expect_error("controller:\n  cone_sides: 2.5\n", {"controller.cone_sides", "integer"});
  expect_error("controller:\n  grasp_fingers: 16\n", {"controller.grasp_fingers", "[1, 15]"});
  expect_error("daemon:\n  watchdog:\n    timeout: .nan\n", {"daemon.watchdog.timeout"});
}

TEST(DaemonConfig, RefusesWrongTypes) {
  expect_error("controller:\n  mu: slippery\n", {"controller.mu = 'slippery' is not a number"});
  expect_error("controller:\n  mu: [1, 2]\n", {"controller.mu", "expected"});
  expect_error("controller: 3\n", {"controller", "section"});
  expect_error("- a\n- b\n", {"expected a map"});
  expect_error("controller: {mu: 0.3\n", {"not valid YAML"});
}

TEST(DaemonConfig, RefusesCrossKeyViolationsFromTheControllerCheck) {
  expect_error("controller:\n  f_min: 5\n  f_max: 4\n", {"test.yaml", "f_max"});
  expect_error("controller:\n  grip: 20\n", {"grip", "[f_min, f_max]"});
  expect_error("daemon:\n  lcm_url: \"udpm://239.255.76.67:7667\"\n", {"ttl=0"});
  expect_error("daemon:\n  watchdog: {timeout: 0.3, resume_within: 0.2}\n",
               {"watchdog.resume_within", "allowed"});
  // The ride-through ends before the resume window: 0.05 + 0.2 > 0.2.
  expect_error("daemon:\n  watchdog: {timeout: 0.05, ride_through: 0.2}\n",
               {"test.yaml", "watchdog.ride_through", "resume_within"});
  expect_error("daemon:\n  watchdog: {ride_through: -0.1}\n", {"daemon.watchdog.ride_through", "allowed"});
  // config/daemon.yaml: "mu: ... (< slip.threshold)"; the default threshold is 0.35.
  expect_error("controller:\n  mu: 0.5\n", {"mu", "below slip.threshold"});
  expect_error("controller:\n  mu: 0.3\n  slip: {threshold: 0.3}\n", {"mu", "below slip.threshold"});
  EXPECT_EQ(error_of("controller:\n  mu: 0.34\n"), "");
}

TEST(DaemonConfig, MissingFileIsNamed) {
  try {
    load_daemon_config("no/such/daemon.yaml", hand());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/daemon.yaml"), std::string::npos);
  }
}

TEST(DaemonConfig, ADirectoryIsNotAConfigFile) {
  // Before: an ifstream on a directory "opens" and reads nothing: all defaults, default port.
  try {
    load_daemon_config(dexhand::bundled_data_dir(), hand());
    FAIL() << "a directory was accepted as the config";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("regular file"), std::string::npos) << e.what();
  }
}

TEST(DaemonConfig, RefusesADuplicateKey) {
  // Before: the later value won silently.
  expect_error("controller:\n  kp_position: 50\n  kp_position: 60\n",
               {"test.yaml:3", "controller.kp_position", "twice"});
  expect_error("daemon:\n  rate_hz: 500\ndaemon:\n  rate_hz: 600\n", {"'daemon' appears twice"});
}

TEST(DaemonConfig, TheUrlCheckIsLcmsParse) {
  // LCM keeps the last of a repeated option: the file's ttl=0&ttl=1 would send with TTL 1.
  expect_error("daemon:\n  lcm_url: \"udpm://239.255.76.67:7667?ttl=0&ttl=1\"\n", {"given twice"});
}

TEST(DaemonConfig, GravityIsAThreeVectorInThePalmFrame) {
  // A wrist mounted palm-sideways: gravity along the palm's +y (urdf/README.md frames).
  const DaemonConfig c = parse_daemon_config("controller:\n  gravity: [0, 9.81, 0]\n", "test.yaml", hand());
  EXPECT_EQ(c.controller.gravity, Eigen::Vector3d(0.0, 9.81, 0.0));
  EXPECT_EQ(parse_daemon_config("", "empty", hand()).controller.gravity, ControllerConfig().gravity);
  expect_error("controller:\n  gravity: [0, 9.81]\n", {"test.yaml:2", "controller.gravity", "three numbers"});
  expect_error("controller:\n  gravity: 9.81\n", {"controller.gravity", "three numbers"});
  expect_error("controller:\n  gravity: [0, down, 0]\n", {"controller.gravity", "'down' is not a number"});
  expect_error("controller:\n  gravity: [0, 0, -1000]\n", {"controller.gravity", "out of range"});
}

}  // namespace
}  // namespace dexhand
