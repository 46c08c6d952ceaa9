// The comparison view on real data: measured rig files (a synthetic 3-trial
// experiment written here) are previewed with their channels and units, stored, and
// drawn as a mean with the trial spread as a band beside the stored simulations;
// the cursor reads out every curve; 120-240 degrees in one click; residuals; the
// Table-7 statistics copy as text and export to CSV; charts to PNG and SVG; a bad
// file's error is shown as the importer gives it and nothing is stored; a saved
// comparison and the view settings come back when the project is reopened.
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
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "image_checks.h"
#include "ui/acceleration_chart.h"
#include "ui/comparison_view.h"
#include "ui/gl_format.h"
#include "ui/import_dialog.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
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

}  // namespace

class TestComparison : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void importPreviewShowsChannelsAndUnits();
  void badFileShowsTheImporterErrorAndStoresNothing();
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

void TestComparison::comparisonShowsMeasuredBandSimulationsAndStatistics() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(project_, false));
  QVERIFY(w.waitForComparison());
  QString error;
  QVERIFY2(w.importFiles(trials_, &error), qPrintable(error));
  QVERIFY(w.waitForComparison());
  QVERIFY(w.selection().experimentId > 0);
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
