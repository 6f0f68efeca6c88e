#include "dexhand/sim/recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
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
  c.data.resize(reserve_ * static_cast<std::size_t>(c.width));
  channels_.push_back(std::move(c));
  return static_cast<int>(channels_.size()) - 1;
}

int Recorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {
// Room for \p rows rows in \p c: past the reserved rows the storage doubles (amortised,
// as a vector's push_back would).
void make_room(Recorder::Channel& c, std::size_t rows) {
  const std::size_t need = rows * static_cast<std::size_t>(c.width);
  if (c.data.size() < need) c.data.resize(std::max(need, 2 * c.data.size()));
}
}  // namespace

double* Recorder::append(int id) {
  Channel& c = channels_[static_cast<std::size_t>(id)];
  make_room(c, c.num_rows + 1);
  return c.data.data() + (c.num_rows++) * static_cast<std::size_t>(c.width);
}

void Recorder::pad(int id, std::size_t rows) {
  Channel& c = channels_[static_cast<std::size_t>(id)];
  if (c.num_rows < rows) {
    make_room(c, rows);
    const auto w = static_cast<std::size_t>(c.width);
    std::fill(c.data.begin() + static_cast<std::ptrdiff_t>(c.num_rows * w),
              c.data.begin() + static_cast<std::ptrdiff_t>(rows * w), std::numeric_limits<double>::quiet_NaN());
    c.num_rows = rows;
  }
}

void Recorder::reserve(std::size_t rows) {
  reserve_ = rows;
  for (Channel& c : channels_) {
    const std::size_t need = rows * static_cast<std::size_t>(c.width);
    if (c.data.size() < need) c.data.resize(need);
  }
}

void Recorder::open_stream(const std::string& path, const std::string& meta_json) {
  close_stream();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    throw std::runtime_error("Recorder: cannot write '" + path + "': " + std::strerror(errno));
  }
  stream_.reset(f);
  // 64 KiB, not 1 MiB: the write comes in the simulator's tick (`dexhand sim --lcm
  // --record`), and on this machine one 1 MiB write() took 11 ms p50 (16 ms max) against
  // 0.014 ms p50 for 64 KiB (16 of them: 0.2 ms); every 347 ticks (1 MiB of rows) the
  // tick stalled past the daemon's 20 ms watchdog, 16 trips per 6 s twiddle, which moved the
  // roles twiddle's + extreme by 1.3-1.7 deg against the in-process run (measured).
  stream_buffer_.resize(64 << 10);
  std::setvbuf(f, stream_buffer_.data(), _IOFBF, stream_buffer_.size());
  std::string header = "DEXHAND-RECORDING-STREAM 2\n{\"fields\": {";
  std::size_t widest = 0;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = channels_[i];
    header += (i ? ", \"" : "\"") + c.name + "\": [";
    for (std::size_t k = 0; k < c.shape.size(); ++k) header += (k ? ", " : "") + std::to_string(c.shape[k]);
    header += "]";
    widest = std::max(widest, static_cast<std::size_t>(c.width));
  }
  header += "}, \"meta\": " + (meta_json.empty() ? std::string("{}") : meta_json) + "}\n";
  nan_row_.assign(widest, std::numeric_limits<double>::quiet_NaN());
  std::fwrite(header.data(), 1, header.size(), f);
  streamed_ = 0;
}

void Recorder::stream_row(std::size_t index) {
  if (!stream_) return;
  for (const Channel& c : channels_) {
    const auto w = static_cast<std::size_t>(c.width);
    const double* row = c.rows() > index ? c.data.data() + index * w : nan_row_.data();
    std::fwrite(row, sizeof(double), w, stream_.get());  // x86-64 and aarch64: little-endian
  }
  ++streamed_;
}

void Recorder::close_stream() {
  if (!stream_) return;
  const bool ok = std::fflush(stream_.get()) == 0 && !std::ferror(stream_.get());
  stream_.reset();
  if (!ok) throw std::runtime_error("Recorder: writing the stream failed");
}

void Recorder::clear() {
  for (Channel& c : channels_) c.num_rows = 0;
}

}  // namespace dexhand::sim
