#include "dexhand/sim/recorder.hpp"

#include <limits>
#include <stdexcept>

namespace dexhand::sim {

int Recorder::add(const std::string& name, std::vector<int> shape) {
  if (find(name) >= 0) throw std::invalid_argument("Recorder: channel '" + name + "' exists");
  Channel c;
  c.name = name;
  c.width = 1;
  for (int n : shape) c.width *= n;
  c.shape = std::move(shape);
  c.data.reserve(reserve_ * static_cast<std::size_t>(c.width));
  channels_.push_back(std::move(c));
  return static_cast<int>(channels_.size()) - 1;
}

int Recorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double* Recorder::append(int id) {
  Channel& c = channels_[static_cast<std::size_t>(id)];
  const std::size_t n = c.data.size();
  c.data.resize(n + static_cast<std::size_t>(c.width));
  return c.data.data() + n;
}

void Recorder::pad(int id, std::size_t rows) {
  Channel& c = channels_[static_cast<std::size_t>(id)];
  if (c.rows() < rows) {
    c.data.resize(rows * static_cast<std::size_t>(c.width), std::numeric_limits<double>::quiet_NaN());
  }
}

void Recorder::reserve(std::size_t rows) {
  reserve_ = rows;
  for (Channel& c : channels_) c.data.reserve(rows * static_cast<std::size_t>(c.width));
}

void Recorder::clear() {
  for (Channel& c : channels_) c.data.clear();
}

}  // namespace dexhand::sim
