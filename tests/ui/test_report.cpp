// Reports from a project built here: a synthetic rig experiment (two trials and
// a quadrant wear measurement, imported through the import API), simulations
// run by the engine and stored (one with a wear map), and comparisons stored
// with comparison_store. Checks the PDF (pages, page size, text, embedded
// fonts, vector charts: the only raster image is the wear map), the CSV numbers
// against the database, the HTML's inlined images, that an unwritable path or
// a cancel leaves no file at all, and the CLI without a display. The PDF pages
// are rendered into build/tests/screenshots/report-*.png to look at.
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

#include "core/sim/driven_run.h"
#include "core/sim/result_channels.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/experiment_statistics.h"
#include "db/measured_import.h"
#include "db/project_items.h"
#include "db/simulation_store.h"
#include "image_checks.h"
#include "ui/comparison_data.h"
#include "ui/report/report.h"
#include "ui/report/report_data.h"
#include "ui/report/wear_render.h"

using namespace jw;

namespace {

// 5 revolutions at 60 r/min, 720 samples per second: ideal-joint curve + offset + a ripple.
QString writeTrial(const QString& dir, int trial, double offset) {
  const QString path = QDir(dir).filePath(QStringLiteral("rig_trial%1.csv").arg(trial));
  std::ofstream f(path.toStdString());
  f << "# rig: RSSP-1\n# scheme: 2\n# trial: " << trial << "\n# operator: test\n# date: 2026-12-01\n";
  f << "time_s,crank_angle_deg,accel_x[m/s^2]\n";
  f.precision(17);
  for (int i = 0; i <= 5 * 720; ++i) {
    const double theta = 2 * std::numbers::pi * i / 720.0;
    const double a = db::idealJointAcceleration(rssp::RsspGeometry{}, {theta}, 2 * std::numbers::pi)[0] + offset + 0.3 * std::sin(7 * theta);
    f << i / 720.0 << "," << std::fmod(i * 0.5, 360.0) << "," << a << "\n";
  }
  return path;
}

// A wear map with one worn patch centred at quadrant 0 (azimuth 45 deg about x), 5 um deep.
results::WearMap syntheticWearMap() {
  results::WearMap m;
  m.name = "socket_wear_depth_m";
  m.surface = "socket";
  m.rows = 37;
  m.columns = 72;
  const double c = std::cos(std::numbers::pi / 4);
  for (int r = 0; r < m.rows; ++r) {
    const double th = std::numbers::pi * r / (m.rows - 1);
    for (int k = 0; k < m.columns; ++k) {
      const double ph = 2 * std::numbers::pi * k / m.columns;
      const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
      const double cosAng = 0.0 * x + c * y + c * z;
      const double ang = std::acos(std::clamp(cosAng, -1.0, 1.0));
      m.depth_m.push_back(5e-6 * std::exp(-(ang * ang) / (0.35 * 0.35)));
    }
  }
  return m;
}

QJsonObject statsJson(const signal::CurveStatistics& s, const QString& scheme, const QString& source) {
  return {{"scheme", scheme},
          {"source", source},
          {"max_mps2", s.max_mps2},
          {"min_mps2", s.min_mps2},
          {"mean_abs_mps2", s.mean_abs_mps2},
          {"rms_mps2", s.rms_mps2},
          {"msd_from_ideal_m2ps4", std::isfinite(s.msd_from_ideal_m2ps4) ? QJsonValue(s.msd_from_ideal_m2ps4) : QJsonValue()}};
}

QString runTool(const QString& tool, const QStringList& args, int* exitCode = nullptr) {
  QProcess p;
  p.start(tool, args);
  if (!p.waitForFinished(60000)) return {};
  if (exitCode) *exitCode = p.exitCode();
  return QString::fromUtf8(p.readAllStandardOutput());
}

std::vector<QStringList> readCsv(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  std::vector<QStringList> rows;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (!line.isEmpty()) rows.push_back(QString::fromUtf8(line).split(QLatin1Char(',')));
  return rows;
}

}  // namespace

class TestReport : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void pdfHasTheExpectedPagesTextFontsAndVectorCharts();
  void letterPagesAreLetterSized();
  void csvNumbersEqualTheDatabase();
  void htmlIsSelfContained();
  void loopClosureAndWearMapsOnlyWhenPresent();
  void unwritablePathFailsWithNoPartialFile();
  void cancelledExportWritesNothing();
  void cliWritesTheReportWithoutADisplay();

 private:
  QTemporaryDir dir_;
  QString projectPath_;
  std::unique_ptr<db::Project> project_;
  qint64 experiment_ = 0, sim0_ = 0, sim2_ = 0, sim3_ = 0;
  qint64 full_ = 0, bare_ = 0;  // comparisons: with stats + loop closure, and with "{}"
  QString out(const QString& name) const { return dir_.filePath(name); }
};

void TestReport::initTestCase() {
  QVERIFY(dir_.isValid());
  QDir().mkpath(QStringLiteral("screenshots"));
  projectPath_ = dir_.filePath(QStringLiteral("report test.jwdb"));
  const qint64 study = db::createDefaultProject(projectPath_);
  project_ = db::Project::open(projectPath_);
  auto& p = *project_;

  // Measured: two trials of scheme 2 and the quadrant wear depths.
  const QString wear = dir_.filePath(QStringLiteral("rig_wear.csv"));
  std::ofstream(wear.toStdString()) << "# rig: RSSP-1\n# scheme: 2\nregion_deg_from,region_deg_to,max_depth[mm]\n"
                                       "0,90,0.0073\n90,180,0.0068\n180,270,0.0011\n270,360,0.0009\n";
  const auto rep = db::importMeasuredFiles(p, {writeTrial(dir_.path(), 1, 0.4), writeTrial(dir_.path(), 2, 0.6), wear});
  QCOMPARE(rep.experiment_ids.size(), std::size_t(1));
  experiment_ = rep.experiment_ids[0];

  // Simulated: schemes 0 and 3 through the project API; scheme 2 by runStudy here, stored with a wear map.
  const db::RunOverrides quick{1, 1};
  sim0_ = db::queueScheme(p, study, QStringLiteral("0"), quick);
  QVERIFY(db::executeSimulation(p, sim0_).status == db::SimulationStatus::Done);
  sim3_ = db::queueScheme(p, study, QStringLiteral("3"), quick);
  QVERIFY(db::executeSimulation(p, sim3_).status == db::SimulationStatus::Done);
  sim2_ = db::queueScheme(p, study, QStringLiteral("2"), quick);
  {
    const db::SimulationInfo info = db::loadSimulation(p, sim2_);
    const study::Study st = study::buildStudy(study::parseStudyJson(info.study_json.toStdString()), std::nullopt);
    sim::RunOptions opt;
    opt.cycles = 1;
    opt.settling_cycles = 1;
    db::setSimulationStatus(p, sim2_, db::SimulationStatus::Running);
    results::SimulationResult r = sim::toSimulationResult(sim::runStudy(st, opt), st.outputs.sample_rate_hz);
    r.wear_maps.push_back(syntheticWearMap());
    db::saveFinishedSimulation(p, sim2_, r);
  }

  // The comparison as the GUI stores it: Table-7 rows, plus a loop-closure block.
  QJsonArray rows;
  const auto ec = db::experimentCurve(p, experiment_);
  rows.append(statsJson(ec.stats, "2", QStringLiteral("experiment %1").arg(experiment_)));
  for (qint64 id : {sim0_, sim2_, sim3_}) {
    const auto cyc = sim::lastCrankCycle(db::loadSimulationChannels(p, id));
    std::vector<double> rad;
    for (double d : cyc.angle_deg) rad.push_back(d * std::numbers::pi / 180.0);
    const auto ideal = db::idealJointAcceleration(rssp::RsspGeometry{}, rad, 2 * std::numbers::pi);  // the default study's rig
    rows.append(statsJson(signal::computeCurveStatistics(cyc.accel_mps2, &ideal), db::loadSimulation(p, id).scheme_key,
                          QStringLiteral("simulation %1").arg(id)));
  }
  const QJsonObject loop{{"rms_before_mps2", 0.52},
                         {"rms_after_mps2", 0.21},
                         {"noise_floor_mps2", 0.18},
                         {"model_form_floor_mps2", 0.05},
                         {"cycle_averaged", QJsonObject{{"rms_before_mps2", 0.47}, {"rms_after_mps2", 0.12},
                                                        {"chi2_before", 812.0}, {"chi2_after", 95.0}}},
                         {"effects", QJsonArray{QJsonObject{{"id", "guide_friction"}, {"variant", "coulomb"},
                                                            {"explained_fraction", 0.71}, {"delta_chi2", 540.0},
                                                            {"delta_bic", 520.0}, {"p_value", 1e-12}}}},
                         {"candidates", QJsonArray{QJsonObject{{"id", "sensor_resonance"}, {"variant", "single"},
                                                               {"score", -3.2}, {"delta_chi2", 4.1}, {"p_value", 0.2},
                                                               {"significant", false}}}}};
  const QJsonObject doc{{"rows", rows}, {"table_text", "..."}, {"loop_closure", loop}};
  full_ = db::addComparison(p, QStringLiteral("Scheme 2 rig vs simulations"), experiment_, {sim0_, sim2_, sim3_},
                            QJsonDocument(doc).toJson(QJsonDocument::Compact));
  bare_ = db::addComparison(p, QStringLiteral("simulations only"), 0, {sim0_, sim3_}, "{}");
}

void TestReport::pdfHasTheExpectedPagesTextFontsAndVectorCharts() {
  QVERIFY2(report::wearRenderingUnavailable().isEmpty(), "the ui tests run under Xvfb");
  report::ReportOptions o;
  o.pdfPath = out("report.pdf");
  o.htmlPath = out("report.html");
  o.csvDir = out("csv");
  o.storeInProject = true;
  const auto r = report::exportReport(*project_, full_, o);
  QVERIFY2(r.ok, qPrintable(r.error));
  QCOMPARE(r.written.size(), qsizetype(2) + QDir(out("csv")).entryList(QDir::Files).size());
  QVERIFY(r.reportId > 0);

  int code = -1;
  const QString info = runTool("pdfinfo", {o.pdfPath}, &code);
  QCOMPARE(code, 0);
  const QRegularExpression pagesRe(QStringLiteral("Pages:\\s+(\\d+)"));
  const int pages = pagesRe.match(info).captured(1).toInt();
  QCOMPARE(pages, r.pdfPages);
  QVERIFY2(pages >= 4 && pages <= 12, qPrintable(info));
  QVERIFY2(info.contains(QRegularExpression("Page size:\\s+595(\\.\\d+)? x 84[12](\\.\\d+)? pts \\(A4\\)")), qPrintable(info));

  // Look at the pages (kept next to them: screenshots/report-a4.pdf).
  QFile::remove("screenshots/report-a4.pdf");
  QFile::copy(o.pdfPath, "screenshots/report-a4.pdf");
  for (const QString& f : QDir("screenshots").entryList({"report-a4-*.png"})) QFile::remove("screenshots/" + f);
  runTool("pdftoppm", {"-png", "-r", "70", o.pdfPath, "screenshots/report-a4"}, &code);
  QCOMPARE(code, 0);
  const QStringList shots = QDir("screenshots").entryList({"report-a4-*.png"});
  QCOMPARE(shots.size(), pages);
  for (const QString& s : shots) {
    const auto st = test::imageStats(QImage("screenshots/" + s));
    QVERIFY2(st.nonBackgroundFraction > 0.01, qPrintable(s));
  }

  const QString text = runTool("pdftotext", {"-layout", o.pdfPath, "-"});
  for (const QString& s :
       {QStringLiteral("JointWear report: Scheme 2 rig vs simulations"), QStringLiteral("report test.jwdb"),
        QStringLiteral("Simulations: engine and solver settings"), QStringLiteral("Study parameters used"),
        QStringLiteral("joints.C.radial_clearance_m"), QStringLiteral("Pa"), QStringLiteral("Measured data"),
        QStringLiteral("rig_trial1.csv"), QStringLiteral("rig_trial2.csv"), QStringLiteral("Trimming and averaging"),
        QStringLiteral("Slider acceleration over one crank cycle"), QStringLiteral("crank angle [deg]"),
        QStringLiteral("Acceleration statistics (Table 7)"), QStringLiteral("change,"), QStringLiteral("coating:"),
        QStringLiteral("57.89"),
        QStringLiteral("Maximum wear depth per quadrant"), QStringLiteral("7.3"), QStringLiteral("Loop closure"),
        QStringLiteral("guide_friction"), QStringLiteral("sensor_resonance"), QStringLiteral("page 1 of"),
        QStringLiteral("no wear map")})
    QVERIFY2(text.contains(s), qPrintable("PDF text lacks: " + s));
  // Page footers count every page.
  QCOMPARE(text.count(QRegularExpression(QStringLiteral("page \\d+ of %1").arg(pages))), pages);

  // Every font embedded.
  const QString fonts = runTool("pdffonts", {o.pdfPath});
  const QStringList fontLines = fonts.split('\n', Qt::SkipEmptyParts).mid(2);
  QVERIFY(!fontLines.isEmpty());
  for (const QString& l : fontLines) QVERIFY2(l.contains(QRegularExpression("\\byes\\s+(yes|no)\\s+(yes|no)\\s+\\d+")), qPrintable(fonts));
  // Charts are vector: the one raster image in the PDF is the wear map.
  const QString images = runTool("pdfimages", {"-list", o.pdfPath});
  const int imageCount = images.split('\n', Qt::SkipEmptyParts).size() - 2;
  QCOMPARE(imageCount, 1);

}

void TestReport::letterPagesAreLetterSized() {
  report::ReportOptions o;
  o.pdfPath = out("letter.pdf");
  o.pageSize = report::PageSize::Letter;
  const auto r = report::exportReport(*project_, full_, o);
  QVERIFY2(r.ok, qPrintable(r.error));
  const QString info = runTool("pdfinfo", {o.pdfPath});
  QVERIFY2(info.contains(QRegularExpression("Page size:\\s+612 x 792 pts \\(letter\\)")), qPrintable(info));
  int code = -1;
  runTool("pdftoppm", {"-png", "-r", "50", "-f", "3", "-l", "3", o.pdfPath, "screenshots/report-letter"}, &code);
  QCOMPARE(code, 0);
}

void TestReport::csvNumbersEqualTheDatabase() {
  report::ReportOptions o;
  o.csvDir = out("csv-check");
  const auto r = report::exportReport(*project_, full_, o);
  QVERIFY2(r.ok, qPrintable(r.error));
  const QDir d(o.csvDir);

  // Table 7: exactly the rows stored with the comparison.
  const auto stats = readCsv(d.filePath("statistics.csv"));
  QCOMPARE(stats.front(), (QStringList{"scheme", "source", "max[m/s^2]", "min[m/s^2]", "mean_abs[m/s^2]", "rms[m/s^2]",
                                       "msd_from_ideal[m^2/s^4]"}));
  QSqlQuery q(project_->db());
  q.prepare("SELECT statistics_json FROM comparisons WHERE id = ?");
  q.addBindValue(full_);
  QVERIFY(q.exec() && q.next());
  const QJsonArray rows = QJsonDocument::fromJson(q.value(0).toString().toUtf8()).object()["rows"].toArray();
  QCOMPARE(stats.size(), std::size_t(rows.size() + 1));
  const char* keys[] = {"max_mps2", "min_mps2", "mean_abs_mps2", "rms_mps2", "msd_from_ideal_m2ps4"};
  for (int i = 0; i < rows.size(); ++i) {
    const QJsonObject o2 = rows[i].toObject();
    QCOMPARE(stats[i + 1][0], o2["scheme"].toString());
    QCOMPARE(stats[i + 1][1], o2["source"].toString());
    for (int k = 0; k < 5; ++k) QCOMPARE(stats[i + 1][2 + k].toDouble(), o2[keys[k]].toDouble());
  }
  // % changes: the coating, Scheme 2 -> 3 of the simulations (S3 - S2) / S2 with the paper's figure
  // (the default study is the paper's rig), then measured -> simulated scheme 2.
  const auto changes = readCsv(d.filePath("statistics_changes.csv"));
  QCOMPARE(changes.size(), std::size_t(3));
  QCOMPARE(changes[0], (QStringList{"change", "from_scheme", "from_source", "to_scheme", "to_source", "max_change[%]",
                                    "min_change[%]", "mean_abs_change[%]", "rms_change[%]", "msd_from_ideal_change[%]",
                                    "paper_msd_from_ideal_change[%]"}));
  QCOMPARE(changes[1][0], QStringLiteral("coating: 2 -> 3"));
  QCOMPARE(changes[1][1], QStringLiteral("2"));
  QCOMPARE(changes[1][3], QStringLiteral("3"));
  auto storedMsd = [&](const QString& source) -> double {
    for (const QJsonValue& v : rows)
      if (v.toObject()["source"].toString() == source) return v.toObject()["msd_from_ideal_m2ps4"].toDouble();
    return NAN;
  };
  const double s2 = storedMsd(changes[1][2]), s3 = storedMsd(changes[1][4]);
  QVERIFY(std::abs(changes[1][9].toDouble() - 100.0 * (s3 - s2) / s2) < 1e-9 * std::max(1.0, std::abs(changes[1][9].toDouble())));
  QCOMPARE(changes[1][10].toDouble(), -57.89);
  QCOMPARE(changes[2][0], QStringLiteral("measured -> simulation: 2"));
  QVERIFY(changes[2][2].startsWith("experiment") && changes[2][4].startsWith("simulation"));
  QVERIFY(changes[2][10].isEmpty());

  // Plotted series: the scheme 2 curve is the stored channel's last revolution, value for value.
  const auto channels = db::loadSimulationChannels(*project_, sim2_);
  const auto cycle = sim::lastCrankCycle(channels);
  const auto series = readCsv(d.filePath(QStringLiteral("accel_simulation_%1.csv").arg(sim2_)));
  QCOMPARE(series.front(), (QStringList{"crank_angle[deg]", "accel_x[m/s^2]"}));
  QCOMPARE(series.size(), cycle.accel_mps2.size() + 1);
  const auto* accel = sim::findChannel(channels, "accel_x_mps2");
  QVERIFY(accel);
  const std::set<double> stored(accel->values.begin(), accel->values.end());
  for (size_t k = 1; k < series.size(); ++k) {
    QCOMPARE(series[k][1].toDouble(), cycle.accel_mps2[k - 1]);
    QVERIFY(stored.count(series[k][1].toDouble()));
  }
  // The measured mean and spread are the experiment's phase average.
  const auto ec = db::experimentCurve(*project_, experiment_);
  const auto measured = readCsv(d.filePath(QStringLiteral("accel_experiment_%1.csv").arg(experiment_)));
  QCOMPARE(measured.front(), (QStringList{"crank_angle[deg]", "accel_x[m/s^2]", "spread[m/s^2]"}));
  QCOMPARE(measured.size(), ec.average.mean.size() + 1);
  for (size_t k = 1; k < measured.size(); ++k) {
    QCOMPARE(measured[k][1].toDouble(), ec.average.mean[k - 1]);
    QCOMPARE(measured[k][2].toDouble(), ec.average.stddev[k - 1]);
  }
  // Wear: measured quadrant depths as imported, predicted as the stored map's maxima.
  const auto quad = readCsv(d.filePath("wear_quadrants.csv"));
  QCOMPARE(quad.front(), (QStringList{"quadrant", "from[deg]", "to[deg]", "measured_max_depth[m]",
                                      QStringLiteral("simulation_%1_max_depth[m]").arg(sim2_)}));
  const auto maps = db::loadWearMaps(*project_, sim2_);
  QCOMPARE(maps.size(), std::size_t(1));
  const auto predicted = ui::quadrantMaxDepth_m(maps[0]);
  const double measuredDepth[] = {7.3e-6, 6.8e-6, 1.1e-6, 0.9e-6};
  for (int k = 0; k < 4; ++k) {
    QVERIFY(std::abs(quad[k + 1][3].toDouble() - measuredDepth[k]) < 1e-18);
    QCOMPARE(quad[k + 1][4].toDouble(), predicted[k]);
  }
  // The patch sits in quadrant 0.
  QVERIFY(predicted[0] > 4.5e-6 && predicted[0] > 2 * predicted[2]);
  const auto grid = readCsv(d.filePath(QStringLiteral("wear_map_simulation_%1_0.csv").arg(sim2_)));
  QCOMPARE(grid.front(), (QStringList{"polar[deg]", "azimuth[deg]", "depth[m]"}));
  QCOMPARE(grid.size(), maps[0].depth_m.size() + 1);
  for (size_t k = 1; k < grid.size(); ++k) QCOMPARE(grid[k][2].toDouble(), maps[0].depth_m[k - 1]);
  // Parameters carry units.
  const auto params = readCsv(d.filePath("parameters.csv"));
  bool clearance = false;
  for (const auto& row : params)
    if (row.size() >= 4 && row[1] == "joints.C.radial_clearance_m" && row[0] == QString::number(sim3_))
      clearance = row[2] == "m" && row[3].toDouble() == 0.00025;
  QVERIFY(clearance);
  const auto loop = readCsv(d.filePath("loop_closure.csv"));
  QCOMPARE(loop[1], (QStringList{"rms_residual_all_samples", "0.52", "0.21", "m/s^2"}));
}

void TestReport::htmlIsSelfContained() {
  QFile f(out("report.html"));
  if (!f.exists()) QSKIP("needs the PDF test's HTML");
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(f.readAll());
  QVERIFY(html.contains("data:image/svg+xml;base64,"));
  QVERIFY(html.contains("data:image/png;base64,"));
  const QRegularExpression refs(QStringLiteral("(?:src|href)\\s*=\\s*\"([^\"]*)\""));
  int count = 0;
  for (auto it = refs.globalMatch(html); it.hasNext();) {
    const QString ref = it.next().captured(1);
    QVERIFY2(ref.startsWith("data:"), qPrintable(ref.left(80)));
    ++count;
  }
  QVERIFY(count >= 3);  // two charts, one wear map
  QVERIFY(!html.contains("http://") && !html.contains("https://") && !html.contains("<link") && !html.contains("url("));
  QVERIFY(html.contains("Study parameters used") && html.contains("Loop closure"));
}

void TestReport::loopClosureAndWearMapsOnlyWhenPresent() {
  report::ReportOptions o;
  o.pdfPath = out("bare.pdf");
  const auto r = report::exportReport(*project_, bare_, o);
  QVERIFY2(r.ok, qPrintable(r.error));
  const QString text = runTool("pdftotext", {o.pdfPath, "-"});
  QVERIFY(!text.contains("Loop closure"));
  QVERIFY(text.contains("no wear map"));
  QVERIFY(text.contains("has no experiment"));
  QVERIFY(text.contains("Computed from the stored curves"));
  QVERIFY(!text.contains("Maximum wear depth per quadrant"));
  // No comparison: an error, no file.
  o.pdfPath = out("none.pdf");
  const auto missing = report::exportReport(*project_, 9999, o);
  QVERIFY(!missing.ok);
  QVERIFY(missing.error.contains("no comparison 9999"));
  QVERIFY(!QFile::exists(o.pdfPath));
}

void TestReport::unwritablePathFailsWithNoPartialFile() {
  report::ReportOptions o;
  o.htmlPath = out("atomic.html");
  o.csvDir = out("atomic-csv");
  o.pdfPath = QStringLiteral("/nonexistent-folder-%1/report.pdf").arg(QCoreApplication::applicationPid());
  const auto r = report::exportReport(*project_, full_, o);
  QVERIFY(!r.ok);
  QVERIFY2(r.error.startsWith("Cannot write /nonexistent-folder"), qPrintable(r.error));
  QVERIFY(!QFile::exists(o.htmlPath));
  QVERIFY(!QFileInfo::exists(o.csvDir));
  // The failure is the last output: the PDF and HTML already in hand are discarded too.
  o.pdfPath = out("atomic.pdf");
  QFile blocker(out("blocker"));
  QVERIFY(blocker.open(QIODevice::WriteOnly));
  blocker.close();
  o.csvDir = out("blocker");  // a file, not a folder
  const auto r2 = report::exportReport(*project_, full_, o);
  QVERIFY(!r2.ok);
  QVERIFY2(r2.error.contains("blocker"), qPrintable(r2.error));
  QVERIFY(!QFile::exists(o.pdfPath));
  QVERIFY(!QFile::exists(o.htmlPath));
  const QStringList left = QDir(dir_.path()).entryList({"atomic*"});
  QVERIFY2(left.isEmpty(), qPrintable(left.join(", ")));
}

void TestReport::cancelledExportWritesNothing() {
  report::ReportOptions o;
  o.pdfPath = out("cancel.pdf");
  o.htmlPath = out("cancel.html");
  o.progress = [](double f, const QString&) { return f < 0.6; };  // cancels before the HTML
  const auto r = report::exportReport(*project_, full_, o);
  QVERIFY(!r.ok);
  QVERIFY(r.cancelled);
  QVERIFY(!QFile::exists(o.pdfPath));
  QVERIFY(!QFile::exists(o.htmlPath));
  QVERIFY(QDir(dir_.path()).entryList({"cancel*"}).isEmpty());
}

void TestReport::cliWritesTheReportWithoutADisplay() {
  const QString cli = QStringLiteral(JW_BIN_DIR "/jointwear-cli");
  if (!QFileInfo::exists(cli)) QSKIP("jointwear-cli not built");
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.remove("DISPLAY");
  env.remove("QT_QPA_PLATFORM");
  p.setProcessEnvironment(env);
  project_.reset();  // the CLI opens the file itself
  p.start(cli, {"report", projectPath_, "--comparison", QString::number(full_), "--pdf", out("cli.pdf"), "--csv",
                out("cli-csv"), "--quiet"});
  QVERIFY(p.waitForFinished(120000));
  const QString err = QString::fromUtf8(p.readAllStandardError());
  project_ = db::Project::open(projectPath_);
  QVERIFY2(p.exitCode() == 0, qPrintable(err));
  QVERIFY2(err.contains("wear map rendering needs a display"), qPrintable(err));
  QVERIFY(QFile::exists(out("cli.pdf")));
  QVERIFY(QFile::exists(out("cli-csv/statistics.csv")));
  const QString text = runTool("pdftotext", {out("cli.pdf"), "-"});
  QVERIFY(text.contains("wear map rendering needs a display"));
  QVERIFY(text.contains("Maximum wear depth per quadrant"));
  // A bad destination: exit code 1 and the reason.
  QProcess bad;
  bad.setProcessEnvironment(env);
  bad.start(cli, {"report", projectPath_, "--comparison", QString::number(full_), "--pdf", "/nonexistent-folder/x.pdf"});
  QVERIFY(bad.waitForFinished(120000));
  QCOMPARE(bad.exitCode(), 1);
  QVERIFY(QString::fromUtf8(bad.readAllStandardError()).contains("Cannot write /nonexistent-folder/x.pdf"));
}

QTEST_MAIN(TestReport)
#include "test_report.moc"
