#pragma once
/// \file
/// Recorder: named channels of fixed-size rows, one row per tick, kept in memory for the
/// Recording of a simulated run (python/dexhand/sim/recording.py names the fields).

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace dexhand::sim {

class Recorder {
 public:
  struct Channel {
    std::string name;
    std::vector<int> shape;  ///< of one row ({} for a scalar)
    int width = 1;           ///< numbers per row
    /// rows() rows, then room for more: sized (and so written once, its pages faulted in)
    /// by reserve() before the loop, so a tick's append writes its row and nothing else.
    std::vector<double> data;
    std::size_t num_rows = 0;
    std::size_t rows() const { return num_rows; }
  };

  /// A new channel; returns its id. \throws std::invalid_argument if the name is taken.
  int add(const std::string& name, std::vector<int> shape);
  /// The id of a channel, or -1.
  int find(const std::string& name) const;
  /// Append one row to channel \p id and return it to be filled (width() numbers).
  double* append(int id);
  /// Row \p index of channel \p id (it must exist), to be overwritten.
  double* row(int id, std::size_t index) {
    Channel& c = channels_[static_cast<std::size_t>(id)];
    return c.data.data() + index * static_cast<std::size_t>(c.width);
  }
  /// Append rows of NaN to channel \p id until it has \p rows rows.
  void pad(int id, std::size_t rows);
  /// Expected number of rows: every channel's memory for them is allocated and written
  /// now (zeros), so the ticks that fill it take no page faults and no reallocation
  /// (measured: the first touch of a fresh page costs ~2 us on this VM, 1.3 pages a tick).
  void reserve(std::size_t rows);
  /// Drop every row, keeping the memory (a long run drains its rows in chunks, so the
  /// recording stays bounded and never reallocates: see SimulatedHand::clear_recording).
  void clear();

  /// Stream rows to \p path from now on (recording.py reads it: Recording.load). File:
  /// "DEXHAND-RECORDING-STREAM 2\n", one JSON line {"fields": {name: [row shape]}, "meta":
  /// \p meta_json}, then one record per tick: every channel's row in channel order,
  /// little-endian float64 (NaN where a channel has no row). Written through a 64 KiB stdio
  /// buffer: one write call per ~21 ticks of `dexhand sim --lcm`'s channels (each short:
  /// a 1 MiB write stalled the tick past the daemon's watchdog, recorder.cpp).
  /// \throws std::runtime_error naming the path if it cannot be opened.
  void open_stream(const std::string& path, const std::string& meta_json);
  /// Append row \p index of every channel to the stream (no-op without one).
  void stream_row(std::size_t index);
  bool streaming() const { return stream_ != nullptr; }
  std::size_t streamed_rows() const { return streamed_; }
  /// Flush and close the stream. \throws std::runtime_error if the data could not be written.
  void close_stream();

  const std::vector<Channel>& channels() const { return channels_; }
  const Channel& channel(int id) const { return channels_[static_cast<std::size_t>(id)]; }

 private:
  std::vector<Channel> channels_;
  std::size_t reserve_ = 0;
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> stream_;
  std::vector<char> stream_buffer_;
  std::vector<double> nan_row_;
  std::size_t streamed_ = 0;
};

}  // namespace dexhand::sim
