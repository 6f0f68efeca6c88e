// config/daemon.yaml is generated (io/daemon_config_text.hpp): the committed file equals
// the text the parameter table makes, and that text reads back to every default.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "dexhand/control/controller_parameters.hpp"
#include "dexhand/io/daemon_config.hpp"
#include "dexhand/io/daemon_config_text.hpp"

namespace dexhand {
namespace {

TEST(DaemonConfigText, CommittedFileIsTheGeneratedOne) {
  std::ifstream in("config/daemon.yaml");
  ASSERT_TRUE(in) << "run from the repository root";
  std::stringstream s;
  s << in.rdbuf();
  const std::string file = s.str(), generated = default_daemon_config_yaml();
  if (file == generated) return;
  // Name the first line that differs.
  std::istringstream a(file), b(generated);
  std::string la, lb;
  int line = 0;
  while (true) {
    ++line;
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) break;
    if (ga != gb || la != lb) break;
  }
  FAIL() << "config/daemon.yaml differs from the generated text at line " << line << ":\n  file:      "
         << la << "\n  generated: " << lb
         << "\nregenerate it: build/cpp/apps/dexhand-generate-config > config/daemon.yaml";
}

TEST(DaemonConfigText, GeneratedTextReadsBackToEveryDefault) {
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  DaemonConfig read = parse_daemon_config(default_daemon_config_yaml(), "generated", hand);
  ControllerConfig def;
  def.dt = read.controller.dt;  // 1 / daemon.rate_hz, not a key of the file
  def.estimator.dt = read.controller.estimator.dt;
  int rows = 0;
  for (const ConfigParameter& p : controller_parameters()) {
    void* x = p.field_in(read.controller);
    void* y = p.field_in(def);
    using T = ConfigParameter::Type;
    bool same = false;
    switch (p.type) {
      case T::kDouble: same = *static_cast<double*>(x) == *static_cast<double*>(y); break;
      case T::kInt: same = *static_cast<int*>(x) == *static_cast<int*>(y); break;
      case T::kUnsigned: same = *static_cast<unsigned*>(x) == *static_cast<unsigned*>(y); break;
      case T::kString: same = *static_cast<std::string*>(x) == *static_cast<std::string*>(y); break;
      case T::kVector3: same = *static_cast<Eigen::Vector3d*>(x) == *static_cast<Eigen::Vector3d*>(y); break;
    }
    EXPECT_TRUE(same) << p.name();
    rows += p.in_file ? 1 : 0;
  }
  EXPECT_GE(rows, 50);
  const DaemonSettings d;
  EXPECT_EQ(read.daemon.lcm_url, d.lcm_url);
  EXPECT_EQ(read.daemon.rate_hz, d.rate_hz);
  EXPECT_EQ(read.daemon.realtime_priority, d.realtime_priority);
  EXPECT_EQ(read.daemon.state_wait_fraction, d.state_wait_fraction);
  EXPECT_EQ(read.daemon.receive_buffer_bytes, d.receive_buffer_bytes);
  EXPECT_EQ(read.daemon.queue_capacity, d.queue_capacity);
  EXPECT_EQ(read.daemon.hold_after_close, d.hold_after_close);
  EXPECT_EQ(read.daemon.status_rate_hz, d.status_rate_hz);
  EXPECT_EQ(read.daemon.stats_rate_hz, d.stats_rate_hz);
  EXPECT_EQ(read.daemon.watchdog.timeout, d.watchdog.timeout);
  EXPECT_EQ(read.daemon.watchdog.resume_within, d.watchdog.resume_within);
  EXPECT_EQ(read.daemon.watchdog.ride_through, d.watchdog.ride_through);
  EXPECT_EQ(read.daemon.inputs.hand_state, d.inputs.hand_state);
  EXPECT_EQ(read.daemon.inputs.object_state, d.inputs.object_state);
  EXPECT_EQ(read.daemon.inputs.task_command, d.inputs.task_command);
  EXPECT_EQ(read.daemon.outputs.hand_command, d.outputs.hand_command);
  EXPECT_EQ(read.daemon.outputs.grasp_status, d.outputs.grasp_status);
  EXPECT_EQ(read.daemon.outputs.slip_event, d.outputs.slip_event);
  EXPECT_EQ(read.daemon.outputs.controller_stats, d.outputs.controller_stats);
}

}  // namespace
}  // namespace dexhand
