#pragma once
// MATLAB .mat import (v4, v5, v7.3 via libmatio) of the same channels as the
// rig CSV: each numeric vector variable is one column, named as a CSV header
// without brackets (time_s, crank_angle_deg, accel_x_mps2, tach, trial); char
// variables, or the char fields of a struct named "metadata", are metadata.
#include <string>

#include "core/io/read_options.h"
#include "core/io/rig_recording.h"

namespace jw::io {

// Errors name the element (as "line") and the variable number (as "column").
RigRecording readMatFile(const std::string& path, const ReadOptions& options = {});

// True if the file starts like a MATLAB file (v5/v7.3 text header or HDF5).
bool looksLikeMatFile(const std::string& path);

}  // namespace jw::io
