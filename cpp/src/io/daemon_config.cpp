#include "dexhand/io/daemon_config.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "dexhand/control/controller_parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dexhand {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One key of the file: where it goes and what it may hold.
struct Key {
  std::string name;
  enum Type { kDouble, kInt, kUnsigned, kString, kBool, kVector3 } type;
  double lo, hi;  // allowed closed range for numbers (each component of a vector)
  std::function<void*(DaemonConfig&)> field;
  // controller.*: the row of the controller's parameter table that holds the range.
  const ConfigParameter* param = nullptr;
};

std::string range_text(const Key& k) {
  if (k.param != nullptr) return k.param->range_text();
  std::ostringstream s;
  if (k.type == Key::kString) return "a string";
  if (k.type == Key::kBool) return "true or false";
  if (k.type == Key::kVector3) {
    s << "three numbers [x, y, z], each in [" << k.lo << ", " << k.hi << "]";
    return s.str();
  }
  if (k.hi == kInf) {
    s << (k.type == Key::kDouble ? "a number" : "an integer") << " >= " << k.lo;
  } else {
    s << (k.type == Key::kDouble ? "a number" : "an integer") << " in [" << k.lo << ", " << k.hi
      << "]";
  }
  return s.str();
}

#define D(name, expr, lo, hi) \
  Key{name, Key::kDouble, lo, hi, [](DaemonConfig& c) -> void* { return &(expr); }}
#define I(name, expr, lo, hi) \
  Key{name, Key::kInt, lo, hi, [](DaemonConfig& c) -> void* { return &(expr); }}
#define U(name, expr, lo, hi) \
  Key{name, Key::kUnsigned, lo, hi, [](DaemonConfig& c) -> void* { return &(expr); }}
#define B(name, expr) \
  Key{name, Key::kBool, 0, 0, [](DaemonConfig& c) -> void* { return &(expr); }}
#define S(name, expr) \
  Key{name, Key::kString, 0, 0, [](DaemonConfig& c) -> void* { return &(expr); }}
#define V(name, expr, lo, hi) \
  Key{name, Key::kVector3, lo, hi, [](DaemonConfig& c) -> void* { return &(expr); }}

const std::vector<Key>& daemon_keys() {
  static const std::vector<Key> k = {
      S("daemon.lcm_url", c.daemon.lcm_url),
      D("daemon.rate_hz", c.daemon.rate_hz, 100.0, 5000.0),
      I("daemon.realtime_priority", c.daemon.realtime_priority, 0, 99),
      D("daemon.state_wait_fraction", c.daemon.state_wait_fraction, 0.0, 0.9),
      B("daemon.direct_io", c.daemon.direct_io),
      D("daemon.state_lead_us", c.daemon.state_lead_us, 0.0, 500.0),
      D("daemon.state_spin_us", c.daemon.state_spin_us, 0.0, 900.0),
      B("daemon.warm_step", c.daemon.warm_step),
      I("daemon.cpu_dma_latency_us", c.daemon.cpu_dma_latency_us, -1, 10000),
      I("daemon.loop_cpu", c.daemon.loop_cpu, -2, 1023),
      I("daemon.io_cpu", c.daemon.io_cpu, -2, 1023),
      I("daemon.receive_buffer_bytes", c.daemon.receive_buffer_bytes, 0, 256.0 * 1024 * 1024),
      I("daemon.queue_capacity", c.daemon.queue_capacity, 1, 1000000),
      B("daemon.hold_after_close", c.daemon.hold_after_close),
      D("daemon.status_rate_hz", c.daemon.status_rate_hz, 0.1, 1000.0),
      D("daemon.stats_rate_hz", c.daemon.stats_rate_hz, 0.1, 1000.0),
      D("daemon.watchdog.timeout", c.daemon.watchdog.timeout, 0.002, 1.0),
      D("daemon.watchdog.resume_within", c.daemon.watchdog.resume_within, 0.002, 60.0),
      D("daemon.watchdog.ride_through", c.daemon.watchdog.ride_through, 0.0, 0.5),
      B("daemon.constraint_state.enable", c.daemon.constraint_state.enable),
      D("daemon.constraint_state.rate_hz", c.daemon.constraint_state.rate_hz, 0.1, 100.0),
      S("daemon.constraint_state.channel", c.daemon.constraint_state.channel),
      D("daemon.constraint_state.mu", c.daemon.constraint_state.analysis.mu, 1e-3, 10.0),
      D("daemon.constraint_state.twisting_coefficient",
        c.daemon.constraint_state.analysis.twisting_coefficient, 0.0, 0.1),
      D("daemon.constraint_state.tangential_stiffness",
        c.daemon.constraint_state.analysis.tangential_stiffness, 1e-3, 1e9),
      D("daemon.constraint_state.normal_stiffness",
        c.daemon.constraint_state.analysis.normal_stiffness, 1e-3, 1e9),
      D("daemon.constraint_state.twist_stiffness",
        c.daemon.constraint_state.analysis.twist_stiffness, 1e-6, 1e6),
      D("daemon.constraint_state.line_band_deg", c.daemon.constraint_state.analysis.line_band_deg,
        0.0, 45.0),
      S("daemon.channels.hand_state", c.daemon.inputs.hand_state),
      S("daemon.channels.object_state", c.daemon.inputs.object_state),
      S("daemon.channels.task_command", c.daemon.inputs.task_command),
      S("daemon.channels.hand_command", c.daemon.outputs.hand_command),
      S("daemon.channels.grasp_status", c.daemon.outputs.grasp_status),
      S("daemon.channels.slip_event", c.daemon.outputs.slip_event),
      S("daemon.channels.controller_stats", c.daemon.outputs.controller_stats),
  };
  return k;
}

// The daemon's own keys, then every controller.* key from the controller's parameter
// table (controller_parameters.hpp), which holds their types and ranges.
const std::vector<Key>& keys() {
  static const std::vector<Key> k = [] {
    std::vector<Key> all = daemon_keys();
    for (const ConfigParameter& p : controller_parameters()) {
      if (!p.in_file) continue;
      Key key{"controller." + p.name(), Key::kDouble, p.lo, p.hi,
              [q = &p](DaemonConfig& c) -> void* { return q->field_in(c.controller); }, &p};
      switch (p.type) {
        case ConfigParameter::Type::kDouble: key.type = Key::kDouble; break;
        case ConfigParameter::Type::kInt: key.type = Key::kInt; break;
        case ConfigParameter::Type::kUnsigned: key.type = Key::kUnsigned; break;
        case ConfigParameter::Type::kString: key.type = Key::kString; break;
        case ConfigParameter::Type::kVector3: key.type = Key::kVector3; break;
      }
      all.push_back(std::move(key));
    }
    return all;
  }();
  return k;
}

#undef D
#undef I
#undef U
#undef S
#undef B
#undef V

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& what) {
  std::ostringstream s;
  s << source;
  if (node.IsDefined() && node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
  s << ": " << what;
  throw std::invalid_argument(s.str());
}

double number(const Key& k, const YAML::Node& node, const std::string& source) {
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, node, k.name + " = '" + (node.IsScalar() ? node.Scalar() : std::string("...")) +
                           "' is not a number (allowed: " + range_text(k) + ")");
  }
  return v;
}

// Within [lo, hi], and a whole number for the integer keys.
bool in_range(const Key& k, double v) {
  if (k.param != nullptr) return k.param->accepts(v);
  const bool integer = k.type == Key::kInt || k.type == Key::kUnsigned;
  return std::isfinite(v) && v >= k.lo && v <= k.hi && (!integer || v == std::floor(v));
}

void set_key(const Key& k, const YAML::Node& node, const std::string& source, DaemonConfig& c) {
  if (k.type == Key::kVector3) {
    // The gravity of a wrist mounted other than palm up (palm frame, m/s^2), e.g. [0, 9.81, 0].
    if (!node.IsSequence() || node.size() != 3) fail(source, node, k.name + ": expected " + range_text(k));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      v[i] = number(k, node[static_cast<std::size_t>(i)], source);
      if (!in_range(k, v[i])) fail(source, node, k.name + " is out of range (allowed: " + range_text(k) + ")");
    }
    *static_cast<Eigen::Vector3d*>(k.field(c)) = v;
    return;
  }
  if (!node.IsScalar()) fail(source, node, k.name + ": expected " + range_text(k));
  const std::string text = node.Scalar();
  void* field = k.field(c);
  if (k.type == Key::kString) {
    if (text.empty()) fail(source, node, k.name + ": must not be empty");
    *static_cast<std::string*>(field) = text;
    return;
  }
  if (k.type == Key::kBool) {
    bool b = false;
    if (!YAML::convert<bool>::decode(node, b)) {
      fail(source, node, k.name + " = '" + text + "' is not true or false");
    }
    *static_cast<bool*>(field) = b;
    return;
  }
  const double v = number(k, node, source);
  if (!in_range(k, v)) {
    fail(source, node, k.name + " = " + text + " is out of range (allowed: " + range_text(k) + ")");
  }
  switch (k.type) {
    case Key::kDouble: *static_cast<double*>(field) = v; break;
    case Key::kInt: *static_cast<int*>(field) = static_cast<int>(v); break;
    case Key::kUnsigned: *static_cast<unsigned*>(field) = static_cast<unsigned>(v); break;
    case Key::kString:
    case Key::kBool:
    case Key::kVector3: break;
  }
}

void walk(const YAML::Node& map, const std::string& prefix, const std::string& source,
          const std::set<std::string>& sections, DaemonConfig& c) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string name = kv.first.as<std::string>();
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    // yaml-cpp keeps both entries of a repeated key; the later would silently win.
    if (!seen.insert(name).second) fail(source, kv.first, "key '" + path + "' appears twice");
    const Key* key = nullptr;
    for (const auto& k : keys()) {
      if (k.name == path) key = &k;
    }
    if (key != nullptr) {
      set_key(*key, kv.second, source, c);
    } else if (sections.count(path)) {
      if (!kv.second.IsMap()) fail(source, kv.second, path + ": expected a section (a map of keys)");
      walk(kv.second, path, source, sections, c);
    } else {
      std::string known;
      for (const auto& k : keys()) {
        if (k.name.rfind(prefix.empty() ? "" : prefix + ".", 0) == 0) {
          const std::string rest = prefix.empty() ? k.name : k.name.substr(prefix.size() + 1);
          const std::string first = rest.substr(0, rest.find('.'));
          if (known.find(" " + first + ",") == std::string::npos) known += " " + first + ",";
        }
      }
      if (!known.empty()) known.pop_back();
      fail(source, kv.first,
           "unknown key '" + path + "' (known in " + (prefix.empty() ? "the top level" : prefix) +
               ":" + known + ")");
    }
  }
}

void validate_all(DaemonConfig& c, const std::string& source, const HandModel& hand) {
  c.controller.dt = 1.0 / c.daemon.rate_hz;
  c.controller.estimator.dt = c.controller.dt;
  try {
    check_lcm_url(c.daemon.lcm_url);
    c.daemon.watchdog.validate();
    if (c.daemon.status_rate_hz > c.daemon.rate_hz || c.daemon.stats_rate_hz > c.daemon.rate_hz) {
      throw std::invalid_argument("daemon.status_rate_hz and daemon.stats_rate_hz must not exceed "
                                  "daemon.rate_hz");
    }
    if (c.daemon.watchdog.timeout < 2.0 / c.daemon.rate_hz) {
      throw std::invalid_argument("daemon.watchdog.timeout must be at least two periods");
    }
    c.controller.validate(hand);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

}  // namespace

std::vector<std::string> daemon_config_keys() {
  std::vector<std::string> out;
  for (const auto& k : keys()) out.push_back(k.name);
  return out;
}

DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source,
                                 const HandModel& hand) {
  DaemonConfig c;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) +
                                ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) {
    validate_all(c, source, hand);
    return c;
  }
  if (!root.IsMap()) {
    throw std::invalid_argument(source + ": expected a map with the sections daemon and controller");
  }
  const std::set<std::string> sections = {"daemon",      "daemon.watchdog",   "daemon.channels", "daemon.constraint_state",
                                          "controller",  "controller.slip",   "controller.contact",
                                          "controller.estimator"};
  walk(root, "", source, sections, c);
  validate_all(c, source, hand);
  return c;
}

DaemonConfig load_daemon_config(const std::string& path, const HandModel& hand) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    throw std::invalid_argument(path + ": cannot read the config file (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::invalid_argument(path + ": the config must be a regular file (this is " +
                                (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file") + ")");
  }
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot read the config file");
  std::stringstream s;
  s << in.rdbuf();
  return parse_daemon_config(s.str(), path, hand);
}

void set_daemon_rate(DaemonConfig& config, double rate_hz, const HandModel& hand) {
  if (!(std::isfinite(rate_hz) && rate_hz >= 100.0 && rate_hz <= 5000.0)) {
    std::ostringstream s;
    s << "--rate " << rate_hz << " is out of range (allowed: 100 .. 5000 Hz)";
    throw std::invalid_argument(s.str());
  }
  config.daemon.rate_hz = rate_hz;
  validate_all(config, "--rate", hand);
}

}  // namespace dexhand
