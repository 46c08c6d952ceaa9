// Reports from a project built here: a synthetic rig experiment (two trials and
// a quadrant wear measurement, imported through the import API), simulations
// run by the engine and stored (one with a wear map), and comparisons stored
// with comparison_store. Checks page 1 (the summary: its numbers are the stored
// comparison's, recomputed here by hand), the verdict sentence, the PDF (pages,
// page size, text, embedded fonts, vector charts: the only raster image is the
// wear figure), that the body's parameter table holds only what differs, that
// the HTML has the PDF's sections in the PDF's order, the CSV numbers against
// the database, that an unwritable path or a cancel leaves no file at all, and
// the CLI without a display. Runs on Qt's offscreen platform with no X display
// (tests/CMakeLists.txt). The PDF pages are rendered into
// build/tests/screenshots/report-*.png to look at.
#include <QApplication>
#include <QDate>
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

#include "core/analysis/explain.h"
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
#include "ui/report/report_summary.h"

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
  // pdftotext keeps the font's ligatures ("Key \uFB01gures"): undo them so words compare as typed.
  return QString::fromUtf8(p.readAllStandardOutput())
      .replace(QChar(0xFB00), QLatin1String("ff"))
      .replace(QChar(0xFB01), QLatin1String("fi"))
      .replace(QChar(0xFB02), QLatin1String("fl"))
      .replace(QChar(0xFB03), QLatin1String("ffi"))
      .replace(QChar(0xFB04), QLatin1String("ffl"));
}

// pdftotext's words with every run of white space as one space (table cells and wrapped lines alike).
QString flat(const QString& text) { return text.simplified(); }

// The text of <h2> headings of an HTML document, in order (entities of the few characters esc() writes undone).
QStringList htmlHeadings(const QString& html) {
  QStringList out;
  const QRegularExpression re(QStringLiteral("<h2[^>]*>(.*?)</h2>"));
  for (auto it = re.globalMatch(html); it.hasNext();)
    out << it.next().captured(1).replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&");
  return out;
}

// The HTML between the heading with id `anchor` and the next <h2>.
QString htmlSection(const QString& html, const QString& anchor) {
  const qsizetype from = html.indexOf(QStringLiteral("id=\"%1\"").arg(anchor));
  if (from < 0) return {};
  const qsizetype to = html.indexOf(QStringLiteral("<h2"), from);
  return html.mid(from, to < 0 ? -1 : to - from);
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
  void verdictSentenceFromTheFigures();
  void parameterTableKeepsOnlyWhatDiffers();
  void pdfHasTheExpectedPagesTextFontsAndVectorCharts();
  void summaryPageCarriesTheStoredNumbers();
  void bodyShowsOnlyTheDifferingParameter();
  void htmlHasThePdfSectionsInOrder();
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
  qint64 pair_ = 0;              // two runs of one study differing only in the slider's mass
  QByteArray pairStudyA_, pairStudyB_;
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
  // Before/after curves as the analysis stores them (core's LoopClosureCurves::toJson): a residual
  // at 7 crank harmonics the fit removes.
  analysis::LoopClosureCurves curves;
  for (int k = 0; k < 360; k += 2) {
    const double th = k * std::numbers::pi / 180.0;
    curves.angle_deg.push_back(k);
    curves.nominal_mps2.push_back(std::cos(th));
    curves.measured_mean_mps2.push_back(std::cos(th) + 0.3 * std::sin(7 * th));
    curves.measured_spread_mps2.push_back(0.05);
    curves.refitted_mps2.push_back(std::cos(th) + 0.28 * std::sin(7 * th));
  }
  for (int k = 1; k <= 60; ++k) {
    curves.frequency_hz.push_back(0.5 * k);
    curves.spectrum_before_mps2.push_back(k == 14 ? 0.3 : 0.01);
    curves.spectrum_after_mps2.push_back(k == 14 ? 0.02 : 0.01);
  }
  curves.lines.push_back({7.0, "guide friction", true});
  curves.lines.push_back({23.5, "tone at 23.5 Hz", false});
  const QJsonObject curvesJson = QJsonDocument::fromJson(QByteArray::fromStdString(curves.toJson().dump())).object();
  const QJsonObject loop{{"rms_before_mps2", 0.52},
                         {"rms_after_mps2", 0.21},
                         {"noise_floor_mps2", 0.18},
                         {"model_form_floor_mps2", 0.05},
                         {"cycle_averaged", QJsonObject{{"rms_before_mps2", 0.47}, {"rms_after_mps2", 0.12},
                                                        {"chi2_before", 812.0}, {"chi2_after", 95.0}}},
                         {"effects", QJsonArray{QJsonObject{{"id", "guide_friction"}, {"variant", "coulomb"},
                                                            {"explained_fraction", 0.71}, {"delta_chi2", 540.0},
                                                            {"delta_bic", 520.0}, {"p_value", 1e-12}}}},
                         {"unexplained", QJsonArray{QJsonObject{{"description", "a tone at 23.5 Hz (0.04 m/s^2)"},
                                                                {"frequency_hz", 23.5}, {"amplitude_mps2", 0.04}}}},
                         {"candidates", QJsonArray{QJsonObject{{"id", "sensor_resonance"}, {"variant", "single"},
                                                               {"score", -3.2}, {"delta_chi2", 4.1}, {"p_value", 0.2},
                                                               {"significant", false}}}},
                         {"input", QJsonObject{{"scheme", "2"}, {"simulation_id", sim2_}, {"experiment_id", experiment_}}},
                         {"curves", curvesJson}};
  const QJsonObject doc{{"rows", rows}, {"table_text", "..."}, {"loop_closure", loop}};
  full_ = db::addComparison(p, QStringLiteral("Scheme 2 rig vs simulations"), experiment_, {sim0_, sim2_, sim3_},
                            QJsonDocument(doc).toJson(QJsonDocument::Compact));
  bare_ = db::addComparison(p, QStringLiteral("simulations only"), 0, {sim0_, sim3_}, "{}");

  // Two runs of the ideal-joint scheme whose studies differ in one field: the slider's mass, 2 -> 2.5 kg.
  pairStudyA_ = db::loadSimulation(p, sim0_).study_json;
  QJsonObject st = QJsonDocument::fromJson(pairStudyA_).object();
  QJsonObject bodies = st["bodies"].toObject(), slider = bodies["slider"].toObject();
  QCOMPARE(slider["mass_kg"].toDouble(), 2.0);
  slider["mass_kg"] = 2.5;
  bodies["slider"] = slider;
  st["bodies"] = bodies;
  pairStudyB_ = QJsonDocument(st).toJson(QJsonDocument::Compact);
  std::vector<qint64> pair;
  for (const QByteArray& json : {pairStudyA_, pairStudyB_}) {
    db::SimulationRequest req;
    req.study_id = study;
    req.scheme_key = QStringLiteral("0");
    req.name = QStringLiteral("Scheme 0, slider mass from the study");
    req.study_json = json.toStdString();
    req.engine_version = QStringLiteral("test");
    req.solver_settings_json = quick.toJson();
    pair.push_back(db::queueSimulation(p, req));
    QVERIFY(db::executeSimulation(p, pair.back()).status == db::SimulationStatus::Done);
  }
  pair_ = db::addComparison(p, QStringLiteral("slider mass"), 0, pair, "{}");
}

// The verdict from figures given by hand: each clause and its numbers.
void TestReport::verdictSentenceFromTheFigures() {
  report::ReportSummary s;
  QCOMPARE(report::verdictSentence(s), QStringLiteral("The comparison holds no result to judge."));

  s.measured = true;
  s.measuredScheme = "2";
  report::SummaryLoopClosure l;
  l.schemeKey = "2";
  l.rmsBefore_mps2 = 0.9;
  l.rmsAfter_mps2 = 0.26;
  l.noiseFloor_mps2 = 0.2;  // 0.26 / 0.2 = 1.3 noise floors
  l.effects.push_back({"drive_speed_ripple", "", 0.8});
  s.loopClosure = l;
  report::SummaryChange c;
  c.coating = true;
  c.sourceKind = "simulation";
  c.msd_percent = -57.5;
  c.paperMsd_percent = -57.89;
  s.changes.push_back(c);
  QCOMPARE(report::verdictSentence(s),
           QStringLiteral("Scheme 2 simulation matches the rig within 1.3 x the noise floor after adding a drive speed "
                          "ripple; the coating cuts the simulated MSD by 57.5 % (paper 57.89 %)."));

  // Two effects, still 2.5 noise floors away; a measured coating change without the paper's figure; wear.
  s.loopClosure->rmsAfter_mps2 = 0.5;
  s.loopClosure->effects.push_back({"guide_friction", "coulomb", 0.1});
  s.changes.front().sourceKind = "experiment";
  s.changes.front().msd_percent = 12.26;
  s.changes.front().paperMsd_percent = NAN;
  s.wear.push_back({"sim 4 (scheme 3)", "3", 9e-6, {}});
  s.wear.push_back({"sim 3 (scheme 2)", "2", 5e-6, {}});
  s.measuredMax_m = 7.3e-6;
  QCOMPARE(report::verdictSentence(s),
           QStringLiteral("Scheme 2 simulation is still 2.5 x the noise floor from the rig after adding a drive speed "
                          "ripple and guide friction; the coating raises the measured MSD by 12.3 %; the predicted "
                          "maximum wear depth (scheme 2) is 5 µm against 7.3 µm measured."));

  // No loop closure: the residual of the measured scheme's simulation, not the smallest one.
  s.loopClosure.reset();
  s.changes.clear();
  s.wear.clear();
  s.residuals = {{"sim 1 (scheme 0)", "0", 0.1}, {"sim 3 (scheme 2)", "2", 0.42}, {"sim 4 (scheme 3)", "3", 0.3}};
  QCOMPARE(report::verdictSentence(s), QStringLiteral("Scheme 2 simulation differs from the rig by 0.42 m/s² RMS."));
  s.measuredScheme = "1";  // no simulation of it: the closest
  QCOMPARE(report::verdictSentence(s), QStringLiteral("Scheme 0 simulation differs from the rig by 0.1 m/s² RMS."));
  QCOMPARE(report::effectInWords("sensor_resonance"), QStringLiteral("a sensor resonance"));
  QCOMPARE(report::effectInWords("new_effect"), QStringLiteral("new effect"));
}

// Two studies that differ in exactly one field give exactly that row.
void TestReport::parameterTableKeepsOnlyWhatDiffers() {
  const auto a = report::flattenStudy(pairStudyA_), b = report::flattenStudy(pairStudyB_);
  QVERIFY(a.size() > 20);
  const auto rows = report::parameterTable({a, b}, true);
  QCOMPARE(rows.size(), std::size_t(1));
  QCOMPARE(rows[0].path, QStringLiteral("bodies.slider.mass_kg"));
  QCOMPARE(rows[0].unit, QStringLiteral("kg"));
  QCOMPARE(rows[0].values, (std::vector<QString>{"2", "2.5"}));
  QVERIFY(rows[0].differs);
  const auto all = report::parameterTable({a, b}, false);
  QCOMPARE(all.size(), a.size());
  QCOMPARE(std::count_if(all.begin(), all.end(), [](const report::ParameterRow& r) { return r.differs; }), 1);
  // A parameter only one study has differs from the empty value of the other.
  const auto withExtra = report::parameterTable({a, {{"extra.depth_m", "m", "1"}}}, true);
  QVERIFY(std::any_of(withExtra.begin(), withExtra.end(), [](const report::ParameterRow& r) {
    return r.path == "extra.depth_m" && r.values == std::vector<QString>{"", "1"};
  }));
}

void TestReport::pdfHasTheExpectedPagesTextFontsAndVectorCharts() {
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
    QVERIFY2(st.nonBackgroundFraction > 0.01 && st.distinctColours > 2, qPrintable(s));
  }
  // The summary page is not the figures' page.
  QVERIFY(test::changedFraction(QImage("screenshots/" + shots[0]), QImage("screenshots/" + shots[1])) > 0.05);

  const QString text = runTool("pdftotext", {"-layout", o.pdfPath, "-"});
  for (const QString& s :
       {QStringLiteral("JointWear report: Scheme 2 rig vs simulations"), QStringLiteral("report test.jwdb"),
        QStringLiteral("What was compared"), QStringLiteral("Key figures"),
        QStringLiteral("Simulations: engine and solver settings"), QStringLiteral("Parameters that differ"),
        QStringLiteral("Appendix A. Study parameters"), QStringLiteral("joints.C.radial_clearance_m"),
        QStringLiteral("Pa"), QStringLiteral("Measured data"), QStringLiteral("rig_trial1.csv"),
        QStringLiteral("rig_trial2.csv"), QStringLiteral("Trimming and averaging"),
        QStringLiteral("Slider acceleration over one crank cycle"), QStringLiteral("crank angle [deg]"),
        QStringLiteral("Acceleration statistics (Table 7)"), QStringLiteral("change,"), QStringLiteral("coating:"),
        QStringLiteral("57.89"), QStringLiteral("Maximum wear depth per quadrant"), QStringLiteral("7.3"),
        QStringLiteral("Loop closure"), QStringLiteral("guide_friction"), QStringLiteral("sensor_resonance"),
        QStringLiteral("page 1 of"), QStringLiteral("no wear map")})
    QVERIFY2(text.contains(s), qPrintable("PDF text lacks: " + s));
  // Figures: acceleration, residual, the loop closure's three, the wear maps; the display fallback is gone.
  for (int f = 1; f <= 6; ++f) QVERIFY2(text.contains(QStringLiteral("Figure %1.").arg(f)), qPrintable(QString::number(f)));
  QVERIFY(!text.contains("Figure 7."));
  QVERIFY(!text.contains("needs a display"));
  // Page footers count every page.
  QCOMPARE(text.count(QRegularExpression(QStringLiteral("page \\d+ of %1").arg(pages))), pages);

  // Every font embedded.
  const QString fonts = runTool("pdffonts", {o.pdfPath});
  const QStringList fontLines = fonts.split('\n', Qt::SkipEmptyParts).mid(2);
  QVERIFY(!fontLines.isEmpty());
  for (const QString& l : fontLines) QVERIFY2(l.contains(QRegularExpression("\\byes\\s+(yes|no)\\s+(yes|no)\\s+\\d+")), qPrintable(fonts));
  // Charts are vector: the one raster image in the PDF is the wear figure (shells side by side).
  const QString images = runTool("pdfimages", {"-list", o.pdfPath});
  const int imageCount = images.split('\n', Qt::SkipEmptyParts).size() - 2;
  QCOMPARE(imageCount, 1);
}

// Page 1: what was compared and the key figures, each the stored comparison's (recomputed here from the
// stored rows, the comparison's curves and the stored loop-closure block), and the verdict.
void TestReport::summaryPageCarriesTheStoredNumbers() {
  const QString pdf = out("report.pdf");
  if (!QFile::exists(pdf)) QSKIP("needs the PDF test's report");
  int code = -1;
  // -layout: a table row stays on one line (cells left to right), wrapped text joins up again in flat().
  const QString page1 = flat(runTool("pdftotext", {"-layout", "-f", "1", "-l", "1", pdf, "-"}, &code));
  QCOMPARE(code, 0);
  QVERIFY2(page1.contains("What was compared") && page1.contains("Key figures"), qPrintable(page1));
  QVERIFY2(!page1.contains("Figure 1.") && !page1.contains("Appendix"), qPrintable(page1));  // a summary, not the body

  // What was compared: the rig's study, the runs, the experiment with its trials, the dates.
  QVERIFY(page1.contains("RSSP reference platform"));
  for (qint64 id : {sim0_, sim2_, sim3_})
    QVERIFY2(page1.contains(QStringLiteral("sim %1: %2").arg(id).arg(db::loadSimulation(*project_, id).name)), qPrintable(page1));
  QVERIFY(page1.contains("rig_trial1.csv") && page1.contains("rig_trial2.csv") && page1.contains("Trials (2)"));
  QSqlQuery q(project_->db());
  q.prepare("SELECT created_at, statistics_json FROM comparisons WHERE id = ?");
  q.addBindValue(full_);
  QVERIFY(q.exec() && q.next());
  QVERIFY2(page1.contains(q.value(0).toString()), qPrintable(q.value(0).toString()));
  QVERIFY(page1.contains("generated " + QDate::currentDate().toString(Qt::ISODate)));

  // Residual RMS per simulation: sqrt(mean (measured - simulated)^2) over the comparison's residual curves.
  ui::ComparisonSelection sel;
  sel.experimentId = experiment_;
  sel.simulationIds = {sim0_, sim2_, sim3_};
  const ui::ComparisonData shown = ui::buildComparison(*project_, sel);
  QCOMPARE(shown.residuals.size(), std::size_t(2));  // scheme 0 is the reference, not a residual
  for (const auto& r : shown.residuals) {
    double sum = 0;
    for (double v : r.residual_mps2) sum += v * v;
    const QString rms = QString::number(std::sqrt(sum / r.residual_mps2.size()), 'g', 4);
    QVERIFY2(page1.contains(rms), qPrintable(rms + " not in: " + page1));
  }
  QVERIFY(page1.contains("Residual RMS (measured − simulation)"));

  // Table 7 highlight: the coating's MSD change from the stored rows, with the paper's figure.
  double s2 = NAN, s3 = NAN;
  for (const QJsonValue& v : QJsonDocument::fromJson(q.value(1).toString().toUtf8()).object()["rows"].toArray()) {
    const QJsonObject r = v.toObject();
    if (r["source"].toString() == QStringLiteral("simulation %1").arg(sim2_)) s2 = r["msd_from_ideal_m2ps4"].toDouble();
    if (r["source"].toString() == QStringLiteral("simulation %1").arg(sim3_)) s3 = r["msd_from_ideal_m2ps4"].toDouble();
  }
  const double coating = 100.0 * (s3 - s2) / std::abs(s2);
  QVERIFY2(page1.contains(QStringLiteral("MSD %1 %").arg(QString::asprintf("%+.2f", coating))), qPrintable(page1));
  QVERIFY(page1.contains("(paper: -57.89 %)"));

  // Loop closure: 0.52 -> 0.21 m/s^2 over a 0.18 m/s^2 noise floor = 2.89 -> 1.17 noise floors.
  QVERIFY(page1.contains("Loop closure (scheme 2)"));
  for (const char* v : {"0.52", "0.21", "0.18", "2.89", "1.17", "guide_friction (coulomb), explains 71 %",
                        "a tone at 23.5 Hz"})
    QVERIFY2(page1.contains(QString::fromUtf8(v)), v);

  // Wear: the deepest node of the stored map and of each measured quadrant, against the imported depths.
  const auto maps = db::loadWearMaps(*project_, sim2_);
  const double deepest = *std::max_element(maps[0].depth_m.begin(), maps[0].depth_m.end());
  QVERIFY2(page1.contains(QString::number(deepest * 1e6, 'g', 4)), qPrintable(page1));
  const auto predicted = ui::quadrantMaxDepth_m(maps[0]);
  for (int k = 0; k < 4; ++k) {
    const double measured[] = {7.3, 6.8, 1.1, 0.9};
    const QString row = QStringLiteral("quadrant %1–%2° %3 %4").arg(90 * k).arg(90 * (k + 1))
                            .arg(QString::number(measured[k], 'g', 4), QString::number(predicted[k] * 1e6, 'g', 4));
    QVERIFY2(page1.contains(row), qPrintable(row + " not in: " + page1));
  }

  // The verdict: the figures above in one sentence.
  const report::ReportSummary summary = report::summarise(report::gatherReport(*project_, full_));
  const QString verdict = report::verdictSentence(summary);
  QVERIFY2(verdict.startsWith("Scheme 2 simulation matches the rig within 1.2 x the noise floor after adding guide friction; "
                              "the coating cuts the simulated MSD by " + QString::number(-coating, 'f', 1) + " % (paper 57.89 %)"),
           qPrintable(verdict));
  QVERIFY2(page1.contains(flat(verdict)), qPrintable(verdict + " not in: " + page1));
}

// The body's parameter table of a pair that differs in one field: that row only (the appendix has them all).
void TestReport::bodyShowsOnlyTheDifferingParameter() {
  report::ReportOptions o;
  o.htmlPath = out("pair.html");
  o.pdfPath = out("pair.pdf");
  const auto r = report::exportReport(*project_, pair_, o);
  QVERIFY2(r.ok, qPrintable(r.error));
  QFile f(o.htmlPath);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(f.readAll());
  const QString body = htmlSection(html, "parameters");
  QVERIFY2(!body.isEmpty(), "no parameters section");
  QCOMPARE(body.count("<tr>"), 2);  // the header and one parameter
  QVERIFY2(body.contains("<td>bodies.slider.mass_kg</td><td>kg</td><td>2</td><td>2.5</td>"), qPrintable(body));
  const QString appendix = htmlSection(html, "appendix-parameters");
  QCOMPARE(appendix.count("<tr>"), 1 + int(report::flattenStudy(pairStudyA_).size()));
  QVERIFY(appendix.contains("<td>bodies.crank.mass_kg</td>"));
  const QString text = flat(runTool("pdftotext", {o.pdfPath, "-"}));
  QVERIFY(text.contains("bodies.slider.mass_kg") && text.contains("Appendix A. Study parameters"));
}

// The HTML is the PDF's document: the same <h2> sections, in the same order (pdftotext reads them in page order).
void TestReport::htmlHasThePdfSectionsInOrder() {
  QFile f(out("report.html"));
  if (!f.exists()) QSKIP("needs the PDF test's HTML");
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(f.readAll());
  const QStringList headings = htmlHeadings(html);
  QVERIFY2(headings.size() >= 9, qPrintable(headings.join(" | ")));
  QCOMPARE(headings.front(), QStringLiteral("What was compared"));
  QCOMPARE(headings.back(), QStringLiteral("Appendix A. Study parameters"));
  const QString text = flat(runTool("pdftotext", {"-layout", out("report.pdf"), "-"}));
  qsizetype at = 0;
  for (const QString& h : headings) {
    const qsizetype found = text.indexOf(flat(h), at);
    QVERIFY2(found >= 0, qPrintable("PDF lacks, or has out of order: " + h));
    at = found + h.size();
  }
  // The summary's verdict and the figures are the same in both.
  const QString verdict = report::verdictSentence(report::summarise(report::gatherReport(*project_, full_)));
  QVERIFY(html.contains(verdict.toHtmlEscaped()));
  QCOMPARE(html.count("data:image/svg+xml;base64,"), 5);  // acceleration, residual, three loop-closure charts
  QCOMPARE(html.count("data:image/png;base64,"), 1);      // the wear figure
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
  QVERIFY(count >= 6);  // five charts, one wear figure
  QVERIFY(!html.contains("http://") && !html.contains("https://") && !html.contains("<link") && !html.contains("url("));
  QVERIFY(html.contains("Appendix A. Study parameters") && html.contains("Loop closure"));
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
  QVERIFY(QFile::exists(out("cli.pdf")));
  QVERIFY(QFile::exists(out("cli-csv/statistics.csv")));
  const QString text = runTool("pdftotext", {out("cli.pdf"), "-"});
  QVERIFY(text.contains("Maximum wear depth per quadrant") && text.contains("What was compared"));
  // The wear figure is drawn without a display: the PDF holds its one raster image and no fallback text.
  QVERIFY(!text.contains("needs a display") && !err.contains("needs a display"));
  const QString images = runTool("pdfimages", {"-list", out("cli.pdf")});
  QCOMPARE(images.split('\n', Qt::SkipEmptyParts).size() - 2, 1);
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
