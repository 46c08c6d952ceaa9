// jointwear-cli report PROJECT.jwdb --comparison ID --pdf OUT.pdf [--html OUT.html] [--csv DIR]:
// a stored comparison as a PDF / HTML / CSV report (ui/report). Compiled in only
// with the GUI libraries (JW_BUILD_GUI). Without a display Qt runs on the
// offscreen platform; the wear maps are drawn in software, so the report is the
// same with or without one.
#include <QApplication>
#include <QFileInfo>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli_command.h"
#include "db/project.h"
#include "ui/report/report.h"

namespace {

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one PROJECT.jwdb");
  args.require("comparison");
  const qint64 comparisonId = args.idValue("comparison");
  jw::report::ReportOptions opt;
  opt.pdfPath = QString::fromStdString(args.value("pdf").value_or(""));
  opt.htmlPath = QString::fromStdString(args.value("html").value_or(""));
  opt.csvDir = QString::fromStdString(args.value("csv").value_or(""));
  if (opt.pdfPath.isEmpty() && opt.htmlPath.isEmpty() && opt.csvDir.isEmpty())
    throw jw::cli::UsageError("give --pdf OUT.pdf, --html OUT.html or --csv DIR");
  const std::string page = args.value("page").value_or("a4");
  if (page == "a4" || page == "A4")
    opt.pageSize = jw::report::PageSize::A4;
  else if (page == "letter" || page == "Letter")
    opt.pageSize = jw::report::PageSize::Letter;
  else
    throw jw::cli::UsageError("--page is a4 or letter");
  opt.title = QString::fromStdString(args.value("title").value_or(""));
  opt.renderWearMaps = !args.has("no-wear-images");
  opt.storeInProject = args.has("store");
  const bool quiet = args.has("quiet");

  const QString path = QString::fromStdString(args.positional()[0]);
  if (!QFileInfo::exists(path)) throw std::runtime_error("no project file " + args.positional()[0]);
  // The destinations are checked before the report is built.
  jw::cli::checkInputFile(args.positional()[0], "project file");
  if (opt.storeInProject) jw::cli::checkOutputFile(args.positional()[0]);
  if (!opt.pdfPath.isEmpty()) jw::cli::checkOutputFile(opt.pdfPath.toStdString());
  if (!opt.htmlPath.isEmpty()) jw::cli::checkOutputFile(opt.htmlPath.toStdString());
  if (!opt.csvDir.isEmpty()) jw::cli::checkOutputDir(opt.csvDir.toStdString());

  // Qt Charts needs a QApplication; with no display, Qt's offscreen platform.
  const char* display = std::getenv("DISPLAY");
  if ((!display || !*display) && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  static int qargc = 1;
  static char name[] = "jointwear-cli";
  static char* qargv[] = {name, nullptr};
  std::unique_ptr<QApplication> app;
  if (!QCoreApplication::instance()) app = std::make_unique<QApplication>(qargc, qargv);

  auto project = jw::db::Project::open(path);
  jw::cli::Progress progress("report", quiet);
  opt.progress = [&progress](double f, const QString& status) {
    progress.update(f, status.toStdString());
    return true;
  };
  const jw::report::ReportOutcome r = jw::report::exportReport(*project, comparisonId, opt);
  progress.done();
  for (const QString& n : r.notes) std::cerr << "note: " << n.toStdString() << "\n";
  if (!r.ok) throw std::runtime_error(r.error.toStdString());
  for (const QString& w : r.written) std::cout << "wrote " << w.toStdString() << "\n";
  if (r.pdfPages > 0) std::cout << "PDF: " << r.pdfPages << " pages\n";
  if (r.reportId > 0) std::cout << "stored as report " << r.reportId << " in the project\n";
  return 0;
}

const jw::cli::CliRegistration reg(
    {"report",
     "report PROJECT.jwdb --comparison ID [--pdf OUT.pdf] [--html OUT.html] [--csv DIR] [--page a4|letter] "
     "[--title TEXT] [--no-wear-images] [--store] [--quiet]",
     "Export a stored comparison as a PDF / self-contained HTML report and CSV tables. Page 1 summarises it "
     "(what was compared, the key figures, a one-sentence verdict); the figures, Table 7 and the parameters that "
     "differ follow, each study's full parameter list in an appendix. No display is needed.",
     {{"PROJECT.jwdb", "The project file."}},
     {{"comparison", "ID", "The stored comparison to report (required)", ""},
      {"pdf", "OUT.pdf", "Write the PDF report", ""},
      {"html", "OUT.html", "Write the self-contained HTML report", ""},
      {"csv", "DIR", "Write the report's tables as CSV files into DIR (created if missing)", ""},
      {"page", "SIZE", "Page size of the PDF: a4 or letter", "a4"},
      {"title", "TEXT", "Title of the report", "JointWear report: <comparison name>"},
      {"no-wear-images", "", "Leave the wear map images out", ""},
      {"store", "", "Also store the report in the project", ""},
      {"quiet", "", "No progress on stderr", ""}},
     run});

}  // namespace
