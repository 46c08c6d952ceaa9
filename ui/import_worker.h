#pragma once
// The import dialog's work off the GUI thread: the preview (each file read as
// the import will read it, with the known column mappings) and the import
// itself, on a Project of its own (db/project.h: a connection belongs to the
// thread that opened it).
#include <QString>
#include <QStringList>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/io/column_mapping.h"
#include "core/io/rig_recording.h"
#include "core/io/wear_measurement.h"
#include "db/measured_import.h"

namespace jw::ui {

using ColumnMappings = std::map<std::string, io::ColumnMapping>;  // by the exact header text

struct FilePreview {
  QString path;
  QString error;  // the reader's error as it is ("" if read)
  std::optional<io::RigRecording> recording;
  std::optional<io::WearMeasurement> wear;
  bool mapped = false;         // read through one of the mappings given
  bool needs_mapping = false;  // the reader's error points at the header: the user can map it
  io::HeaderLine header;       // with the first rows, when needs_mapping or mapped
};

inline constexpr std::size_t kMappingPreviewRows = 5;

std::vector<FilePreview> previewFiles(const QStringList& files, const ColumnMappings& mappings);

// ReadOptions whose rewrite_text renames the header of a file whose exact
// header text has a mapping (other files are left as they are).
io::ReadOptions mappingReadOptions(const ColumnMappings& mappings);

struct ImportOutcome {
  bool ok = false;
  bool cancelled = false;  // nothing stored
  QString error;
  db::ImportReport report;
};

// Imports files into the project at projectPath with the mappings applied.
// Setting *cancel while files are read stops it before anything is written
// (db::importMeasuredFiles parses all files before its one transaction).
// progress gets the fraction of all files read, from the worker thread.
ImportOutcome importWithMappings(const QString& projectPath, const QStringList& files, const ColumnMappings& mappings,
                                 std::shared_ptr<std::atomic<bool>> cancel, std::function<void(double)> progress);

}  // namespace jw::ui
