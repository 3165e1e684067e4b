#pragma once
// The per-process run records the launcher joins into one ehs-sim trace:
// ehs-plant writes what it knows of each sample (true state, sensor sample,
// applied command), ehs-controller what it computed (filtered state,
// reference, law output). CSV, every number with 17 significant digits, so
// reading back gives the same doubles bit for bit.

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "services/app/background_row_writer.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/plant_node.h"

namespace ehs::services {

class CsvOut;

// Streams rows to a trace file as they come (ehs-plant, ehs-controller):
// the constructor opens the file and writes the header (throws naming the
// file); append() only formats into a buffer and never throws; close()
// flushes and throws naming the file if any write failed.
class PlantTraceWriter {
 public:
  explicit PlantTraceWriter(const std::string& path);
  ~PlantTraceWriter();
  void append(const PlantTraceRow& row);
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<CsvOut> out_;
};

class ControllerTraceWriter {
 public:
  explicit ControllerTraceWriter(const std::string& path);
  ~ControllerTraceWriter();
  void append(const ControllerTraceRow& row);
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<CsvOut> out_;
};

// What the loop services use: a trace file fed through a BackgroundRowWriter,
// so the loop thread only copies a row. The queue holds 8 s of rows at 1 kHz
// (1.6 s at lockstep's ~5000 samples/s); the writer drains it every 10 ms.
inline constexpr std::size_t kTraceQueueRows = 8192;
inline constexpr std::chrono::milliseconds kTraceDrainPeriod{10};

template <class File, class Row>
class QueuedTraceFile {
 public:
  // Opens the file (throws naming it) and starts the writer thread.
  explicit QueuedTraceFile(const std::string& path)
      : file_(path), queue_(kTraceQueueRows, kTraceDrainPeriod, [this](const Row& r) { file_.append(r); }) {}
  // Loop thread; never blocks, never throws.
  void append(const Row& row) { queue_.push(row); }
  // Writes what is queued and flushes; throws naming the file on a failed
  // write, or saying how many rows a full queue dropped.
  void close() {
    try {
      queue_.finish();
    } catch (const std::runtime_error& e) {
      file_.close();
      throw std::runtime_error(file_.path() + ": " + e.what());
    }
    file_.close();
  }

 private:
  File file_;  // declared first: outlives the writer thread that feeds it
  BackgroundRowWriter<Row> queue_;
};

using QueuedPlantTrace = QueuedTraceFile<PlantTraceWriter, PlantTraceRow>;
using QueuedControllerTrace = QueuedTraceFile<ControllerTraceWriter, ControllerTraceRow>;

// Throw std::runtime_error naming the file on I/O or format errors.
std::vector<PlantTraceRow> read_plant_trace(const std::string& path);
std::vector<ControllerTraceRow> read_controller_trace(const std::string& path);

}  // namespace ehs::services
