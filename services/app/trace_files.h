#pragma once
// The per-process run records the launcher joins into one ehs-sim trace:
// ehs-plant writes what it knows of each sample (true state, sensor sample,
// applied command), ehs-controller what it computed (filtered state,
// reference, law output). CSV, every number with 17 significant digits, so
// reading back gives the same doubles bit for bit.

#include <memory>
#include <string>
#include <vector>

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

 private:
  std::unique_ptr<CsvOut> out_;
};

class ControllerTraceWriter {
 public:
  explicit ControllerTraceWriter(const std::string& path);
  ~ControllerTraceWriter();
  void append(const ControllerTraceRow& row);
  void close();

 private:
  std::unique_ptr<CsvOut> out_;
};

// Throw std::runtime_error naming the file on I/O or format errors.
void write_plant_trace(const std::string& path, const std::vector<PlantTraceRow>& rows);
std::vector<PlantTraceRow> read_plant_trace(const std::string& path);

void write_controller_trace(const std::string& path, const std::vector<ControllerTraceRow>& rows);
std::vector<ControllerTraceRow> read_controller_trace(const std::string& path);

}  // namespace ehs::services
