#pragma once
// Import of measured data into a project: rig CSV and MATLAB .mat time series
// and wear-measurement tables/height maps (docs/measured-data.md).
// All files of one call are parsed first; if any is bad, nothing is stored
// and the ParseError (file, line, column, reason) is thrown. Otherwise every
// file is written in one transaction. A cancel (read.progress returning false,
// or `cancelled` true) throws io::Cancelled with nothing stored, also when it
// comes after the last file is parsed: it is checked again right before the commit.
//
// Grouping: time-series files with the same "rig" and "scheme" metadata become
// one experiment, each file's trials its trials. A wear file joins the
// experiment of its scheme from the same call, or gets an experiment of its own.
#include <QString>
#include <QStringList>

#include <functional>
#include <vector>

#include "core/io/read_options.h"
#include "db/project.h"

namespace jw::db {

struct ImportOptions {
  io::ReadOptions read;      // memory limit and progress/cancel (progress is per file)
  QString experiment_name;   // "" = "<rig> scheme <scheme>" or the first file's name
  // Polled between files and right before the commit (reading progress comes only every
  // 65536 rows); true: cancel. May be empty.
  std::function<bool()> cancelled;
};

struct ImportReport {
  std::vector<qint64> experiment_ids;
  int trials = 0;
  int wear_measurements = 0;
  QStringList notes;  // one line per file: format, trials, angle source, unknown metadata
};

ImportReport importMeasuredFiles(Project& project, const QStringList& files, const ImportOptions& options = {});

}  // namespace jw::db
