#pragma once
// Reports: a comparison stored in a project exported as PDF (Qt's QPdfWriter,
// paginated, A4 or Letter, fonts embedded, charts as vector graphics), HTML
// (one self-contained file, images inlined as data: URIs) and CSV (one file per
// table and per plotted series, units in the headers).
//
// The PDF and the HTML are one document, in this order: page 1 the summary (the
// verdict in one sentence, what was compared, the key figures: report_summary.h),
// then the figures (acceleration, residual, loop closure before/after, the wear
// maps on one scale), Table 7, the parameters that differ between the
// simulations, the provenance (engine, solver, measured data), and an appendix
// with each study's full parameter list.
//
// Every output is written through QSaveFile and committed only when all of
// them are complete: a failed or cancelled export leaves no partial file.
//
// Needs a QApplication (Qt Charts draws through QGraphicsScene); the CLI uses
// QT_QPA_PLATFORM=offscreen when there is no display. The wear maps are drawn in
// software (wear_render.h): no display is needed for any of it.
#include <QString>
#include <QStringList>

#include <functional>

#include "db/project.h"

namespace jw::report {

enum class PageSize { A4, Letter };

struct ReportOptions {
  QString pdfPath;   // "" = no PDF
  QString htmlPath;  // "" = no HTML
  QString csvDir;    // "" = no CSV; created if missing
  PageSize pageSize = PageSize::A4;
  QString title;     // "" = "JointWear report: <comparison name>"
  bool renderWearMaps = true;    // false: the wear maps are left out with a note
  bool storeInProject = false;   // also store the PDF (else the HTML) in the project's reports table
  // Progress in [0, 1] with a status line; return false to cancel (nothing is written).
  std::function<bool(double fraction, const QString& status)> progress;
};

struct ReportOutcome {
  bool ok = false;
  bool cancelled = false;
  QString error;        // a sentence for the user when !ok
  QStringList written;  // every file written
  QStringList notes;    // what was left out and why (e.g. wear images not requested, a map that could not be drawn)
  int pdfPages = 0;
  qint64 reportId = 0;  // with storeInProject
};

// Never throws: failures come back in ReportOutcome::error.
ReportOutcome exportReport(db::Project& project, qint64 comparisonId, const ReportOptions& options);

}  // namespace jw::report
