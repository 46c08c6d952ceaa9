// The comparison view on real data: measured rig files (a synthetic 3-trial
// experiment written here) are previewed with their channels and units, stored, and
// drawn as a mean with the trial spread as a band beside the stored simulations;
// the cursor reads out every curve; 120-240 degrees in one click; residuals; the
// Table-7 statistics copy as text and export to CSV; charts to PNG and SVG; a bad
// file's error is shown as the importer gives it and nothing is stored; a saved
// comparison and the view settings come back when the project is reopened.
// What a project shows on open (ui/comparison_defaults: the experiment, its scheme's run
// and the closed-form ideal; without an experiment the Scheme 2 / 3 pair); a curve
// hidden from the legend no longer sets the value axis; the legend shows every name in full.
#include <QApplication>
#include <QAreaSeries>
#include <QClipboard>
#include <QDir>
#include <QFile>
#include <QLineSeries>
#include <QProcess>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextStream>
#include <QTreeWidget>
#include <QValueAxis>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "image_checks.h"
#include "ui/acceleration_chart.h"
#include "ui/comparison_defaults.h"
#include "ui/comparison_view.h"
#include "ui/gl_format.h"
#include "ui/import_dialog.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/vtk_view.h"

namespace {

// A rig CSV of scheme 2 at 60 r/min: the ideal-joint acceleration plus a deterministic
// "clearance" ripple that differs a little between trials, 4 s at 2 kHz.
QString writeTrial(const QString& dir, int trial) {
  const QString path = QDir(dir).filePath(QStringLiteral("rig_scheme2_trial%1.csv").arg(trial));
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return {};
  QTextStream out(&f);
  out << "# rig: RSSP-1\n# scheme: 2\n# crank_speed_rpm: 60\n# sample_rate_hz: 2000\n# trial: " << trial << "\n";
  out << "time_s,crank_angle_deg,accel_x[m/s^2],disp_x[mm]\n";
  const jw::rssp::RsspGeometry g;
  const double omega = 2.0 * std::numbers::pi;
  for (int k = 0; k < 8000; ++k) {
    const double t = k / 2000.0;
    const double theta = omega * t;
    const auto kin = jw::rssp::sliderKinematics(g, theta, omega);
    const double ripple = 0.35 * std::sin(7.0 * theta + 0.3 * trial) + 0.1 * trial * std::cos(3.0 * theta);
    out << QString::number(t, 'f', 4) << ',' << QString::number(std::fmod(theta * 180.0 / std::numbers::pi, 360.0), 'f', 3)
        << ',' << QString::number(kin.a_mps2 + ripple, 'f', 5) << ',' << QString::number(kin.x_m * 1e3, 'f', 5) << '\n';
  }
  return path;
}

// A curve over 0..360 degrees in steps of 0.5: a cos(2 theta) plus, if spike > 0, that
// value at 330 degrees (Scheme 1's impacts, about ten times the others).
jw::ui::AccelerationCurve testCurve(const QString& name, double amplitude_mps2, double spike_mps2 = 0.0) {
  jw::ui::AccelerationCurve c;
  c.name = name;
  for (int i = 0; i <= 720; ++i) {
    const double deg = 0.5 * i;
    c.crankAngle_deg.push_back(deg);
    c.accel_mps2.push_back(amplitude_mps2 * std::cos(2.0 * deg * std::numbers::pi / 180.0));
  }
  if (spike_mps2 > 0.0) c.accel_mps2[660] = spike_mps2;
  return c;
}

QValueAxis* valueAxis(jw::ui::AccelerationChart& chart) {
  const auto axes = chart.chart()->axes(Qt::Vertical);
  return axes.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(axes.front());
}

// Every legend entry: its curve's full name as text and tooltip, no "…", inside the
// chart, and no two entries on top of each other.
QString legendProblem(jw::ui::AccelerationChart& chart) {
  const QRect inside = chart.viewport()->rect();
  for (int i = 0; i < chart.legendEntryCount(); ++i) {
    const QString name = chart.legendSeries(i) ? chart.legendSeries(i)->name() : QString();
    if (name.isEmpty()) return QStringLiteral("entry %1 has no curve").arg(i);
    if (chart.legendText(i) != name) return QStringLiteral("entry %1 reads \"%2\", not \"%3\"").arg(i).arg(chart.legendText(i), name);
    if (chart.legendText(i).contains(QChar(0x2026))) return QStringLiteral("entry %1 is cut").arg(i);
    if (!chart.legendToolTip(i).startsWith(name)) return QStringLiteral("entry %1's tooltip: %2").arg(i).arg(chart.legendToolTip(i));
    const QRect r = chart.legendEntryRect(i);
    if (r.isEmpty() || !inside.contains(r))
      return QStringLiteral("entry %1 at %2,%3 %4x%5 is not inside the chart").arg(i).arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height());
    for (int j = 0; j < i; ++j)
      if (chart.legendEntryRect(j).intersects(r)) return QStringLiteral("entries %1 and %2 overlap").arg(j).arg(i);
  }
  return {};
}

}  // namespace

class TestComparison : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void defaultRuleChecksTheExperimentsSchemeAndTheIdealReference();
  void hiddenCurveDoesNotSetTheValueAxis();
  void importPreviewShowsChannelsAndUnits();
  void badFileShowsTheImporterErrorAndStoresNothing();
  void projectWithoutExperimentOpensOnTheSchemeTwoThreePair();
  void comparisonShowsMeasuredBandSimulationsAndStatistics();
  void reopeningTheProjectRestoresComparisonAndView();

 private:
  QTemporaryDir dir_;
  QString project_;
  QStringList trials_;
};

void TestComparison::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
  QDir().mkpath("screenshots");
  for (int t = 1; t <= 3; ++t) trials_ << writeTrial(dir_.path(), t);
  // The project: the reference study, its four schemes run once (db, headless, as the CLI does).
  project_ = dir_.filePath("compare.jwdb");
  const qint64 study = jw::db::createDefaultProject(project_);
  auto p = jw::db::Project::open(project_);
  QCOMPARE(jw::db::simulateAllSchemes(*p, study).size(), size_t(4));
}

void TestComparison::defaultRuleChecksTheExperimentsSchemeAndTheIdealReference() {
  using jw::ui::DefaultCandidate;
  // Study 1 with a run of each scheme, a failed later Scheme 2 run, a Scheme 2 run of
  // another study; one experiment, of Scheme 2.
  jw::ui::DefaultCandidates items;
  items.referenceStudyId = 1;
  items.simulations = {{10, "0", 1, true}, {11, "1", 1, true}, {12, "2", 1, true},
                       {13, "3", 1, true}, {14, "2", 1, false}, {15, "2", 2, true}};
  items.experiments = {{20, "2", 0, true}};
  jw::ui::ComparisonSelection s = jw::ui::defaultComparisonSelection(items);
  // The experiment and its scheme's finished run of the reference study; Scheme 0 is not
  // checked, so the reference drawn is core's closed form ("Ideal joints (closed form)").
  QCOMPARE(s.experimentId, qint64(20));
  QCOMPARE(s.simulationIds, std::vector<qint64>{12});
  for (qint64 off : {10, 11, 13, 14, 15})
    QVERIFY2(std::count(s.simulationIds.begin(), s.simulationIds.end(), off) == 0, qPrintable(QString::number(off)));

  // The newest run of the scheme wins; the newest experiment is the one shown.
  items.simulations.push_back({16, "2", 1, true});
  items.experiments = {{21, "3", 0, true}, {22, "2", 0, true}};
  s = jw::ui::defaultComparisonSelection(items);
  QCOMPARE(s.experimentId, qint64(22));
  QCOMPARE(s.simulationIds, std::vector<qint64>{16});
  // An experiment of a scheme never run: it alone beside the ideal joints.
  items.experiments = {{23, "1", 0, true}};
  items.simulations = {{12, "2", 1, true}, {13, "3", 1, true}};
  s = jw::ui::defaultComparisonSelection(items);
  QCOMPARE(s.experimentId, qint64(23));
  QVERIFY(s.simulationIds.empty());

  // No experiment: the paper's pair, Scheme 2 and Scheme 3 (not 0 or 1).
  items.simulations = {{10, "0", 1, true}, {11, "1", 1, true}, {12, "2", 1, true}, {13, "3", 1, true}};
  items.experiments.clear();
  s = jw::ui::defaultComparisonSelection(items);
  QCOMPARE(s.experimentId, qint64(0));
  QCOMPARE(s.simulationIds, (std::vector<qint64>{12, 13}));
  // Without both of the pair: every scheme's latest run.
  items.simulations = {{10, "0", 1, true}, {11, "1", 1, true}, {12, "2", 1, true}};
  s = jw::ui::defaultComparisonSelection(items);
  QCOMPARE(s.simulationIds, (std::vector<qint64>{10, 11, 12}));
  // Nothing run: nothing checked (the closed form alone is drawn).
  QVERIFY(jw::ui::defaultComparisonSelection({}).simulationIds.empty());
}

void TestComparison::hiddenCurveDoesNotSetTheValueAxis() {
  jw::ui::AccelerationChart chart;
  chart.resize(900, 560);
  const auto ideal = testCurve("Ideal joints (closed form)", 2.0);
  const auto scheme2 = testCurve("Scheme 2: 0.25 mm clearance (sim 3)", 3.0);
  const auto scheme1 = testCurve("Scheme 1: 0.01 mm clearance (sim 2)", 2.5, 50.0);
  const std::vector<std::pair<QString, jw::ui::AccelerationCurve>> curves = {
      {"ideal", ideal}, {"scheme 2", scheme2}, {"scheme 1", scheme1}};
  chart.setCurves(curves);
  chart.show();
  QVERIFY(QTest::qWaitForWindowExposed(&chart));
  QValueAxis* y = valueAxis(chart);
  QVERIFY(y);
  QVERIFY2(y->max() >= 50.0, qPrintable(QString::number(y->max())));  // all shown: the spike is inside
  // The range of the curves that stay shown, from the data given (not from the chart).
  double lo = 0.0, hi = 0.0;
  for (const auto* c : {&ideal, &scheme2}) {
    lo = std::min(lo, *std::min_element(c->accel_mps2.begin(), c->accel_mps2.end()));
    hi = std::max(hi, *std::max_element(c->accel_mps2.begin(), c->accel_mps2.end()));
  }
  const double span = hi - lo;
  const QImage before = chart.grab().toImage();

  // A click on Scheme 1's legend entry hides it: the axis fits the other two, with a small margin.
  int entry = -1;
  for (int i = 0; i < chart.legendEntryCount(); ++i)
    if (chart.legendSeries(i)->name() == scheme1.name) entry = i;
  QVERIFY(entry >= 0);
  QTest::mouseClick(chart.viewport(), Qt::LeftButton, Qt::NoModifier, chart.legendEntryRect(entry).center());
  QVERIFY(!chart.legendSeries(entry)->isVisible());
  QVERIFY(!chart.isKeyVisible("scheme 1"));
  auto fitsVisible = [&] {
    return y->max() >= hi && y->max() <= hi + 0.1 * span && y->min() <= lo && y->min() >= lo - 0.1 * span;
  };
  QVERIFY2(fitsVisible(), qPrintable(QString("axis %1..%2, shown data %3..%4").arg(y->min()).arg(y->max()).arg(lo).arg(hi)));
  QCOMPARE(chart.legendEntryCount(), 3);  // the entry stays, one click from showing it again
  QVERIFY(chart.legendToolTip(entry).startsWith(scheme1.name));
  QTest::qWait(50);
  const QImage hidden = chart.grab().toImage();
  QVERIFY(hidden.save("screenshots/chart_hidden_curve.png"));
  const auto st = jw::test::imageStats(hidden);
  QVERIFY2(st.distinctColours > 30 && st.nonBackgroundFraction > 0.01, qPrintable(QString::number(st.distinctColours)));
  const double changed = jw::test::changedFraction(before, hidden);
  QVERIFY2(changed > 0.01, qPrintable(QString("only %1 of the pixels changed").arg(changed)));

  // The same curves again (a refreshed comparison): it stays hidden; the readout leaves it out.
  chart.setCurves(curves);
  QVERIFY(fitsVisible());
  chart.setCursorAngle(90.0);
  QCOMPARE(chart.cursorReadout().size(), 1 + 2);
  // Shown again, the spike sets the scale again.
  QTest::mouseClick(chart.viewport(), Qt::LeftButton, Qt::NoModifier, chart.legendEntryRect(entry).center());
  QVERIFY(chart.legendSeries(entry)->isVisible());
  QVERIFY2(y->max() >= 50.0, qPrintable(QString::number(y->max())));
  QVERIFY(chart.isKeyVisible("scheme 1"));

  // Full names, also when the chart is too narrow for one row: several rows, names wrapped.
  QString problem = legendProblem(chart);
  QVERIFY2(problem.isEmpty(), qPrintable(problem));
  chart.resize(300, 420);
  QTest::qWait(50);
  problem = legendProblem(chart);
  QVERIFY2(problem.isEmpty(), qPrintable(problem));
  QVERIFY(chart.legendEntryRect(0).bottom() < chart.legendEntryRect(2).top());  // one above the other
}

void TestComparison::importPreviewShowsChannelsAndUnits() {
  jw::ui::ImportDialog d(trials_);
  QVERIFY(d.ok());
  QTreeWidget* tree = d.preview();
  QCOMPARE(tree->topLevelItemCount(), 3);
  QStringList seen;
  for (QTreeWidgetItemIterator it(tree); *it; ++it) seen << (*it)->text(0) + " [" + (*it)->text(1) + "]";
  QVERIFY2(seen.contains("accel_x_mps2 [m/s^2]"), qPrintable(seen.join(", ")));
  QVERIFY2(seen.contains("disp_x_m [m]"), qPrintable(seen.join(", ")));
  QVERIFY2(seen.contains("crank_angle_rad [rad]"), qPrintable(seen.join(", ")));
  d.show();
  QVERIFY(QTest::qWaitForWindowExposed(&d));
  QVERIFY(d.grab().save("screenshots/import_preview.png"));
}

void TestComparison::badFileShowsTheImporterErrorAndStoresNothing() {
  const QString bad = dir_.filePath("bad.csv");
  QFile f(bad);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write("# scheme: 2\ntime_s,accel_x[m/s^2]\n0.000,0.1\n0.001,oops\n");
  f.close();
  jw::ui::ImportDialog d({trials_.front(), bad});
  QVERIFY(!d.ok());
  QCOMPARE(d.errors().size(), 1);
  QVERIFY2(d.errors().front().contains("bad.csv:4:7"), qPrintable(d.errors().front()));  // file:line:column
  d.show();
  QVERIFY(QTest::qWaitForWindowExposed(&d));
  QVERIFY(d.grab().save("screenshots/import_error.png"));

  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(project_, false));
  QVERIFY(w.waitForComparison());
  const size_t before = jw::db::listItems(w.session()->project(), jw::db::ItemKind::Experiment).size();
  QString error;
  QVERIFY(!w.importFiles({trials_.front(), bad}, &error));
  QVERIFY(error.contains("bad.csv:4:7"));
  QCOMPARE(jw::db::listItems(w.session()->project(), jw::db::ItemKind::Experiment).size(), before);
}

void TestComparison::projectWithoutExperimentOpensOnTheSchemeTwoThreePair() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(project_, false));
  // A copy of the project opens as a project never shown before (no view settings kept).
  QString error;
  QVERIFY2(w.saveProjectAs(dir_.filePath("pair.jwdb"), &error), qPrintable(error));
  QVERIFY(w.waitForComparison());
  std::map<QString, qint64> runOf;  // scheme -> its run
  for (const auto& s : jw::db::listItems(w.session()->project(), jw::db::ItemKind::Simulation))
    runOf[jw::db::loadSimulation(w.session()->project(), s.id).scheme_key] = s.id;
  QCOMPARE(runOf.size(), size_t(4));
  QCOMPARE(w.selection().experimentId, qint64(0));
  QCOMPARE(w.selection().simulationIds, (std::vector<qint64>{runOf["2"], runOf["3"]}));
  // The tree: those two checked, Schemes 0 and 1 unchecked but one click away.
  QAbstractItemModel* m = w.projectTree()->model();
  int checkable = 0;
  for (int g = 0; g < m->rowCount(); ++g)
    for (int r = 0; r < m->rowCount(m->index(g, 0)); ++r) {
      const QModelIndex it = m->index(r, 0, m->index(g, 0));
      if (it.data(jw::ui::ProjectTreeModel::KindRole).toInt() != jw::ui::ProjectTreeModel::SimulationKind) continue;
      ++checkable;
      const qint64 id = it.data(jw::ui::ProjectTreeModel::IdRole).toLongLong();
      const bool on = id == runOf["2"] || id == runOf["3"];
      QCOMPARE(it.data(Qt::CheckStateRole).toInt(), int(on ? Qt::Checked : Qt::Unchecked));
    }
  QCOMPARE(checkable, 4);
  // The chart: the closed-form ideal (dashed, first), Schemes 2 and 3.
  jw::ui::AccelerationChart* a = w.accelerationChart();
  QCOMPARE(a->curveCount(), 3);
  QCOMPARE(a->curve(0)->name(), QStringLiteral("Ideal joints (closed form)"));
  QCOMPARE(a->curve(0)->pen().style(), Qt::DashLine);
}

void TestComparison::comparisonShowsMeasuredBandSimulationsAndStatistics() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(project_, false));
  QVERIFY(w.waitForComparison());
  QString error;
  QVERIFY2(w.importFiles(trials_, &error), qPrintable(error));
  QVERIFY(w.waitForComparison());
  QVERIFY(w.selection().experimentId > 0);
  // Every scheme beside the rig (a project opens on fewer): the four runs checked.
  jw::ui::ComparisonSelection all = w.selection();
  all.simulationIds.clear();
  for (const auto& s : jw::db::listItems(w.session()->project(), jw::db::ItemKind::Simulation))
    all.simulationIds.push_back(s.id);
  w.setSelection(all);
  QVERIFY(w.waitForComparison());
  QCOMPARE(w.selection().simulationIds.size(), size_t(4));
  w.resize(1600, 980);
  QSignalSpy painted(w.shellView(), &jw::ui::VtkView::frameSwapped);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  if (painted.isEmpty()) QVERIFY(painted.wait(10000));

  jw::ui::ComparisonView* v = w.comparisonView();
  jw::ui::AccelerationChart* a = v->accelerationChart();
  // Scheme 0 (dashed reference), the measured mean, schemes 1-3.
  QCOMPARE(a->curveCount(), 5);
  QCOMPARE(a->curve(0)->pen().style(), Qt::DashLine);
  int bands = 0;
  for (QAbstractSeries* s : a->chart()->series()) bands += qobject_cast<QAreaSeries*>(s) != nullptr;
  QCOMPARE(bands, 1);  // the trial spread
  QLineSeries* measured = nullptr;
  for (int i = 0; i < a->curveCount(); ++i)
    if (a->curve(i)->name().startsWith("Measured")) measured = a->curve(i);
  QVERIFY(measured);
  QCOMPARE(measured->pen().color(), jw::ui::schemeColour("2", true));  // one colour per scheme, measured darker
  // The legend: one entry per curve (the band goes with its mean), every name in full.
  QCOMPARE(a->legendEntryCount(), 5);
  const QString problem = legendProblem(*a);
  QVERIFY2(problem.isEmpty(), qPrintable(problem));

  // The cursor reads out every curve at its angle.
  a->setCursorAngle(180.0);
  QCOMPARE(a->cursorReadout().size(), 1 + 5);
  QVERIFY(a->cursorReadout().front().contains("180.0"));

  // One click: 120-240 degrees on every chart.
  QTest::qWait(100);
  QVERIFY(w.grab().save("screenshots/comparison_full_cycle.png"));
  QAction* zoom = v->findChild<QAction*>("zoomDeadCentre");
  QVERIFY(zoom);
  zoom->trigger();
  QCOMPARE(a->visibleFrom_deg(), 120.0);
  QCOMPARE(a->visibleTo_deg(), 240.0);
  a->setCursorAngle(181.0);
  QTest::qWait(150);
  QVERIFY(w.grab().save("screenshots/comparison.png"));
  // Pan and wheel zoom move the range.
  a->panByAngle(20.0);
  QCOMPARE(a->visibleFrom_deg(), 140.0);
  v->zoomToDeadCentreRange();

  // Displacement (measured and simulated), velocity (simulated), residuals (measured − each
  // simulation); a tab's curves are drawn when it is shown.
  for (int tab : {jw::ui::ComparisonView::DisplacementTab, jw::ui::ComparisonView::VelocityTab,
                  jw::ui::ComparisonView::ResidualTab, jw::ui::ComparisonView::StatisticsTab}) {
    v->tabs()->setCurrentIndex(tab);
    if (tab == jw::ui::ComparisonView::DisplacementTab) QCOMPARE(v->displacementChart()->curveCount(), 5);
    if (tab == jw::ui::ComparisonView::VelocityTab) QCOMPARE(v->velocityChart()->curveCount(), 4);
    if (tab == jw::ui::ComparisonView::ResidualTab) QCOMPARE(v->residualChart()->curveCount(), 3);
    if (tab != jw::ui::ComparisonView::StatisticsTab) QCOMPARE(v->currentChart()->visibleFrom_deg(), 120.0);
    QTest::qWait(120);
    QVERIFY(w.comparisonView()->grab().save(QStringLiteral("screenshots/comparison_tab%1.png").arg(tab)));
  }

  // Table 7: one measured row, four simulated rows, % change rows; copyable as text; CSV.
  QTableWidget* t = v->statisticsTable();
  QVERIFY(t->rowCount() >= 5 + 1);
  QVERIFY(t->item(0, 1)->text().startsWith("experiment"));
  v->copyStatistics();
  const QString text = QApplication::clipboard()->text();
  QVERIFY2(text.contains("rms") && text.contains("simulation") && text.contains("experiment"), qPrintable(text));
  // The coating's change, Scheme 2 -> 3 of the simulations as the paper defines it, never 3 -> 2; the
  // reference study: the paper's figure beside it.
  QVERIFY2(text.contains("coating: 2 -> 3"), qPrintable(text));
  QVERIFY2(!text.contains("3 -> 2") && !text.contains("3->2"), qPrintable(text));
  QVERIFY2(text.contains("paper: MSD -57.89%"), qPrintable(text));
  const auto& data = v->data();
  QVERIFY(data.referenceRig);
  bool coating = false;
  for (const auto& c : data.changes) {
    QVERIFY(data.rows[c.to].scheme != "2" || data.rows[c.from].scheme != "3");
    if (c.kind != jw::signal::StatisticsChange::Kind::Coating) continue;
    coating = true;
    QCOMPARE(data.rows[c.from].scheme, std::string("2"));
    QCOMPARE(data.rows[c.to].scheme, std::string("3"));
    const double s2 = data.rows[c.from].stats.msd_from_ideal_m2ps4, s3 = data.rows[c.to].stats.msd_from_ideal_m2ps4;
    QVERIFY(std::abs(c.percent.msd_from_ideal_m2ps4 - 100.0 * (s3 - s2) / s2) < 1e-9);
    QCOMPARE(c.paper_msd_percent, -57.89);
  }
  QVERIFY(coating);
  bool coatingRowShown = false;
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0)->text() == QStringLiteral("coating: 2 → 3")) coatingRowShown = t->item(r, 1)->text().contains("paper");
  QVERIFY(coatingRowShown);
  const QString csv = dir_.filePath("table.csv");
  QVERIFY(v->exportStatisticsCsv(csv));
  QFile cf(csv);
  QVERIFY(cf.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(cf.readAll()).trimmed().split('\n');
  QVERIFY(lines.front().startsWith("scheme,source,max_mps2"));
  QCOMPARE(lines.size(), 1 + 5 + int(v->data().changes.size()));

  // Exports: PNG and SVG of the chart.
  v->tabs()->setCurrentIndex(jw::ui::ComparisonView::AccelerationTab);
  QVERIFY(v->exportCurrentChart(dir_.filePath("chart.png")));
  QVERIFY(v->exportCurrentChart(dir_.filePath("chart.svg")));
  QVERIFY(QImage(dir_.filePath("chart.png")).width() > 300);
  QFile svg(dir_.filePath("chart.svg"));
  QVERIFY(svg.open(QIODevice::ReadOnly));
  const QByteArray svgText = svg.readAll();
  QVERIFY(svgText.contains("<svg") && svgText.contains("<path"));

  // The wear-map panel shows the placeholder until a run stores a wear map.
  const auto img = w.shellView()->grabFramebuffer();
  QVERIFY(jw::test::imageStats(img).distinctColours > 100);

  // Every residual is the measured mean minus that simulation, on the measured grid (checked
  // here by interpolating the simulation's curve independently of the view's code).
  {
    const auto& d = v->data();
    const jw::ui::SourceCurves* m = nullptr;
    std::vector<const jw::ui::SourceCurves*> simCurves;
    for (const auto& c : d.sources) {
      if (c.kind == "experiment") m = &c;
      if (c.kind == "simulation") simCurves.push_back(&c);
    }
    QVERIFY(m);
    QCOMPARE(d.residuals.size(), simCurves.size());
    for (size_t i = 0; i < simCurves.size(); ++i) {
      const auto& sc = *simCurves[i];
      for (size_t k : {size_t(10), m->angle_deg.size() / 2, m->angle_deg.size() - 7}) {
        const double a = m->angle_deg[k];
        const auto hi = std::lower_bound(sc.angle_deg.begin(), sc.angle_deg.end(), a);
        QVERIFY(hi != sc.angle_deg.begin() && hi != sc.angle_deg.end());
        const size_t j = size_t(hi - sc.angle_deg.begin());
        const double f = (a - sc.angle_deg[j - 1]) / (sc.angle_deg[j] - sc.angle_deg[j - 1]);
        const double simA = sc.accel_mps2[j - 1] + f * (sc.accel_mps2[j] - sc.accel_mps2[j - 1]);
        QVERIFY2(std::abs(d.residuals[i].residual_mps2[k] - (m->accel_mps2[k] - simA)) < 1e-9,
                 qPrintable(QString("residual %1 at %2 deg").arg(i).arg(a)));
      }
    }
  }
  const qint64 saved = w.saveComparison("Scheme 2 and 3 against the rig");
  QVERIFY(saved > 0);
}

void TestComparison::reopeningTheProjectRestoresComparisonAndView() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(project_, false));
  QVERIFY(w.waitForComparison());
  // The view as it was left: experiment and four runs shown, 120-240 degrees.
  QVERIFY(w.selection().experimentId > 0);
  QCOMPARE(w.selection().simulationIds.size(), size_t(4));
  QCOMPARE(w.accelerationChart()->visibleFrom_deg(), 120.0);
  QCOMPARE(w.accelerationChart()->curveCount(), 5);
  const auto comparisons = jw::db::listItems(w.session()->project(), jw::db::ItemKind::Comparison);
  QCOMPARE(comparisons.size(), size_t(1));
  // Opening the stored comparison after changing the view brings its view back.
  w.comparisonView()->resetZoom();
  QVERIFY(w.openComparison(comparisons.front().id));
  QVERIFY(w.waitForComparison());
  QCOMPARE(w.accelerationChart()->visibleFrom_deg(), 120.0);
  QCOMPARE(w.accelerationChart()->curveCount(), 5);

  // File > Export report exports the comparison just opened.
  QCOMPARE(w.currentComparisonId(), comparisons.front().id);
  QVERIFY(w.findChild<QAction*>("exportReportAction"));
  const QString pdf = dir_.filePath("from-gui.pdf");
  QString error;
  QVERIFY2(w.exportReport(w.currentComparisonId(), pdf, {}, &error), qPrintable(error));
  QFile f(pdf);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QVERIFY(f.read(5) == "%PDF-");
  QProcess text;
  text.start("pdftotext", {pdf, "-"});
  QVERIFY(text.waitForFinished(30000));
  QVERIFY2(QString::fromUtf8(text.readAllStandardOutput()).contains("Scheme 2 and 3 against the rig"), "comparison name");
  // An unwritable path: a clear error and no file.
  const QString bad = dir_.filePath("no-such-folder/report.pdf");
  QVERIFY(!w.exportReport(w.currentComparisonId(), bad, {}, &error));
  QVERIFY2(!error.isEmpty(), "an error is given");
  QVERIFY(!QFile::exists(bad));
  // Once the view no longer shows the stored comparison there is nothing to export.
  jw::ui::ComparisonSelection s = w.selection();
  s.simulationIds.pop_back();
  w.setSelection(s);
  QCOMPARE(w.currentComparisonId(), qint64(0));
  QVERIFY(!w.exportReport(w.currentComparisonId(), pdf, {}, &error));
  QVERIFY2(error.contains("comparison"), qPrintable(error));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_comparison");
  QApplication app(argc, argv);
  TestComparison t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_comparison.moc"
