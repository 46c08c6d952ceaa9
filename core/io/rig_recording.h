#pragma once
// A rig measurement after import: SI channels per trial, the metadata as
// written, and how the crank angle was obtained. Built from named columns by
// buildRigRecording, which the CSV and .mat readers share.
#include <string>
#include <utility>
#include <vector>

#include "core/io/read_options.h"
#include "core/results/simulation_result.h"

namespace jw::io {

struct RigTrial {
  int number = 1;                 // from the "trial" column or "# trial:" metadata
  std::string angle_source;       // "crank_angle column", "tach pulse (12 revolutions)", "nominal crank speed ..."
  // SI channels, all the same length: always "time_s" and "crank_angle_rad"
  // (unwrapped only if the source was a pulse or the nominal speed), then the
  // file's own channels ("accel_x_mps2", "disp_x_m", "tach", ...).
  std::vector<results::Channel> channels;
  const results::Channel* find(const std::string& name) const;
};

struct RigRecording {
  std::string file;
  std::string format;  // "rig CSV" or "MATLAB .mat"
  std::vector<std::pair<std::string, std::string>> metadata;  // unknown keys kept too
  std::vector<RigTrial> trials;
  std::string meta(const std::string& key) const;  // "" if absent
};

// One named column as read, with a locator for error messages.
struct RawColumn {
  std::string header;  // e.g. "accel_x[m/s^2]", "time_s", "tach"
  std::size_t header_line = 0, header_column = 0;
  std::vector<double> values;
};

// Where sample `row` of column `col` came from, for errors (line, column).
struct CellLocator {
  virtual ~CellLocator() = default;
  virtual std::pair<std::size_t, std::size_t> locate(std::size_t row, std::size_t col) const = 0;
};

// Interprets column names and units, converts to SI, splits trials, checks time
// and derives the crank angle (column, tach pulse, or nominal speed).
RigRecording buildRigRecording(const std::string& file, std::vector<std::pair<std::string, std::string>> metadata,
                               std::vector<RawColumn> columns, const CellLocator& where);

// The reader for the "rig CSV" layout of docs/measured-data.md.
RigRecording readRigCsv(const std::string& path, const ReadOptions& options = {});
RigRecording parseRigCsv(std::string_view text, const std::string& file, const ReadOptions& options = {});

}  // namespace jw::io
