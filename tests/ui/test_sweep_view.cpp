// The sweep view: a small sweep (Scheme 2, one short cycle per run, half of the
// runs with a bad clearance that fails) is run into a project here through the
// same core/db calls the sweep command makes; the project tree lists it with
// its counts; the view's table holds what the database holds (read back
// separately, and checked against the stored rows by SQL); the scatter's points
// are the table's columns for the X/Y/colour picked (numeric and category
// axes); the CSV export is the table; a double-click opens a run's simulation.
#include <QApplication>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QHeaderView>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QSplitter>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTableView>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTreeView>
#include <QtTest>

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_run.h"
#include "db/default_project.h"
#include "db/project.h"
#include "db/sweep_store.h"
#include "ui/acceleration_chart.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_tree_model.h"
#include "ui/sweep_view.h"

using json = nlohmann::json;
using jw::ui::ProjectTreeModel;

class TestSweepView : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void treeListsTheSweepWithItsCounts();
  void tableHoldsWhatTheDatabaseHolds();
  void chartPointsAreTheTableColumns();
  void csvExportIsTheTable();
  void doubleClickOpensTheRun();

 private:
  QTemporaryDir dir_;
  QString project_;
  qint64 sweepId_ = 0;
  jw::sweep::SweepTable stored_;  // read back from the project by the test, not through the view
  std::unique_ptr<jw::ui::MainWindow> w_;
  jw::ui::SweepView* view() { return w_->sweepView(); }
  QModelIndex sweepItem() const;
  static std::set<std::pair<double, double>> points(const std::vector<QScatterSeries*>& series);
};

void TestSweepView::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
  QDir().mkpath("screenshots");
  project_ = dir_.filePath("sweep.jwdb");
  jw::db::createDefaultProject(project_);

  // 2 speeds x 2 contact laws x 2 clearances, one a negative clearance that fails: 4 done, 4 failed.
  const json s{{"format", "jointwear-sweep"},
               {"name", "view test"},
               {"study", JW_SOURCE_DIR "/resources/studies/rssp-reference.json"},
               {"scheme", 2},
               {"base_patch", {{"solver", {{"settling_cycles", 0}}}}},
               {"parameters",
                {{{"name", "rpm"}, {"pointer", "/driver/speed_rpm"}, {"values", {100, 140}}},
                 {{"name", "elastic_model"}, {"pointer", "/joints/C/contact/elastic_model"}, {"values", {"hertz", "elastic_foundation"}}},
                 {{"name", "clearance_m"}, {"pointer", "/joints/C/radial_clearance_m"}, {"values", {0.00025, -1.0}}}}},
               {"outputs", {{"statistics", true}, {"series", true}}},
               {"run", {{"cycles", 1}, {"sample_rate_hz", 2000}}}};
  const auto def = jw::sweep::parseSweep(s.dump(), ".");
  const auto runs = jw::sweep::expandDesign(def);
  QCOMPARE(int(runs.size()), 8);
  {
    auto p = jw::db::Project::open(project_);
    sweepId_ = jw::db::openSweep(*p, def, runs).sweep_id;
    for (const auto& r : runs) {  // as the sweep command's coordinator does, one run at a time
      jw::sweep::SweepTask t;
      t.run_index = r.index;
      t.study = jw::sweep::runStudyJson(def, r);
      t.outputs = def.outputs;
      t.run = def.run;
      jw::db::markRunIssued(*p, sweepId_, r.index, "test");
      const auto outcome = jw::sweep::executeSweepTask(t);
      QVERIFY(jw::db::saveSweepOutcome(*p, sweepId_, t, outcome, QStringLiteral("view test #%1").arg(r.index)) > 0);
    }
    stored_ = jw::db::loadSweepTable(*p, sweepId_);
  }
  QCOMPARE(int(stored_.rows.size()), 8);

  w_ = std::make_unique<jw::ui::MainWindow>();
  w_->setAutoRunNewProjects(false);
  QVERIFY(w_->openProject(project_, false));
  QVERIFY(w_->waitForComparison());
  w_->show();
  QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
}

QModelIndex TestSweepView::sweepItem() const {
  QAbstractItemModel* m = w_->projectTree()->model();
  for (int g = 0; g < m->rowCount(); ++g) {
    const QModelIndex group = m->index(g, 0);
    if (!group.data().toString().startsWith("Sweeps")) continue;
    for (int r = 0; r < m->rowCount(group); ++r) {
      const QModelIndex it = m->index(r, 0, group);
      if (it.data(ProjectTreeModel::KindRole).toInt() == ProjectTreeModel::SweepKind &&
          it.data(ProjectTreeModel::IdRole).toLongLong() == sweepId_)
        return it;
    }
  }
  return {};
}

void TestSweepView::treeListsTheSweepWithItsCounts() {
  const QModelIndex it = sweepItem();
  QVERIFY2(it.isValid(), "no sweep in the project tree");
  QCOMPARE(it.parent().data().toString(), QStringLiteral("Sweeps (1)"));
  QCOMPARE(it.data().toString(), QStringLiteral("view test (4/8 done, 4 failed)"));
}

void TestSweepView::tableHoldsWhatTheDatabaseHolds() {
  QSignalSpy shown(w_.get(), &jw::ui::MainWindow::sweepShown);
  w_->projectTree()->setCurrentIndex(sweepItem());  // selecting the sweep shows it
  QVERIFY(shown.wait(10000));
  QCOMPARE(shown.first().first().toLongLong(), sweepId_);
  QCOMPARE(w_->centralTabs()->currentWidget(), static_cast<QWidget*>(view()));

  // The stored rows by SQL: every run's status and error.
  auto p = jw::db::Project::open(project_);
  QSqlQuery q(p->db());
  QVERIFY(q.exec(QStringLiteral("SELECT run_index, status, ifnull(error, ''), ifnull(simulation_id, 0) FROM sweep_runs "
                                "WHERE sweep_id = %1 ORDER BY run_index").arg(sweepId_)));
  const jw::ui::SweepTableModel* m = view()->model();
  QCOMPARE(m->rowCount(), 8);
  int row = 0, failed = 0;
  while (q.next()) {
    QCOMPARE(m->index(row, 0).data().toInt(), q.value(0).toInt());
    QCOMPARE(m->index(row, 1).data().toString(), q.value(1).toString());
    QCOMPARE(m->index(row, m->errorColumn()).data().toString(), q.value(2).toString());
    QCOMPARE(view()->table().rows[row].simulation_id, q.value(3).toLongLong());
    if (q.value(1).toString() == "failed") {
      ++failed;
      QVERIFY2(q.value(2).toString().contains("radial_clearance_m"), qPrintable(q.value(2).toString()));
      QCOMPARE(m->index(row, 3).data(Qt::BackgroundRole).value<QColor>(), QColor(255, 222, 222));  // marked
    }
    ++row;
  }
  QCOMPARE(row, 8);
  QCOMPARE(failed, 4);

  // Every cell equals the table read back separately.
  QCOMPARE(view()->table().parameter_names, stored_.parameter_names);
  QCOMPARE(view()->table().output_names, stored_.output_names);
  QCOMPARE(m->columnCount(), int(3 + stored_.parameter_names.size() + stored_.output_names.size()));
  for (int r = 0; r < 8; ++r) {
    const auto& sr = stored_.rows[r];
    for (size_t k = 0; k < sr.parameters.size(); ++k) {
      const QString cell = m->index(r, m->parameterColumn(int(k))).data().toString();
      if (sr.parameters[k].is_number())
        QVERIFY(std::abs(cell.toDouble() - sr.parameters[k].get<double>()) <= 1e-5 * std::abs(sr.parameters[k].get<double>()));
      else
        QCOMPARE(cell, QString::fromStdString(sr.parameters[k].get<std::string>()));
    }
    for (size_t k = 0; k < sr.outputs.size(); ++k) {
      const QString cell = m->index(r, m->outputColumn(int(k))).data().toString();
      if (!std::isfinite(sr.outputs[k])) {
        QVERIFY(cell.isEmpty());
        continue;
      }
      QVERIFY2(std::abs(cell.toDouble() - sr.outputs[k]) <= 1e-5 * std::abs(sr.outputs[k]) + 1e-300,
               qPrintable(QString("%1 vs %2").arg(cell).arg(sr.outputs[k])));
    }
  }
  // Units in the headers, from the names (and for "rpm", from the field it sets).
  auto header = [m](int c) { return m->headerData(c, Qt::Horizontal).toString(); };
  QCOMPARE(header(m->parameterColumn(0)), QStringLiteral("rpm [r/min]"));
  QCOMPARE(header(m->parameterColumn(1)), QStringLiteral("elastic_model"));
  QCOMPARE(header(m->parameterColumn(2)), QStringLiteral("clearance [m]"));
  QCOMPARE(header(m->outputColumn(stored_.outputColumn("accel_rms_mps2"))), QString::fromUtf8("accel_rms [m/s²]"));
  QCOMPARE(header(m->outputColumn(stored_.outputColumn("contact_force_max_N"))), QStringLiteral("contact_force_max [N]"));
}

std::set<std::pair<double, double>> TestSweepView::points(const std::vector<QScatterSeries*>& series) {
  std::set<std::pair<double, double>> out;
  for (QScatterSeries* s : series)
    for (const QPointF& pt : s->points()) out.insert({pt.x(), pt.y()});
  return out;
}

void TestSweepView::chartPointsAreTheTableColumns() {
  const int rpm = 0, model = 1, clearance = 2;
  const int max = stored_.outputColumn("accel_max_mps2");
  QVERIFY(max >= 0);
  view()->yCombo()->setCurrentIndex(view()->yCombo()->findData(max));
  view()->xCombo()->setCurrentIndex(view()->xCombo()->findData(rpm));
  view()->groupCombo()->setCurrentIndex(view()->groupCombo()->findData(model));
  // Expected: one point per done run, (rpm, accel_max), one series per contact law.
  std::set<std::pair<double, double>> expect;
  std::map<std::string, int> perModel;
  for (const auto& r : stored_.rows) {
    if (r.status != "done") continue;
    expect.insert({r.parameters[rpm].get<double>(), r.outputs[max]});
    ++perModel[r.parameters[model].get<std::string>()];
  }
  QCOMPARE(int(expect.size()), 4);
  auto series = view()->series();
  QCOMPARE(int(series.size()), 2);
  QCOMPARE(points(series), expect);
  for (QScatterSeries* s : series) {
    const std::string law = s->name().section(" = ", 1).toStdString();
    QVERIFY2(perModel.count(law), qPrintable(s->name()));
    QCOMPARE(s->count(), perModel[law]);
  }
  QTest::qWait(100);
  QVERIFY(w_->grab().save("screenshots/sweep_view.png"));
  QVERIFY(view()->exportPng(dir_.filePath("chart.png")));
  QImage png(dir_.filePath("chart.png"));
  QVERIFY(!png.isNull());
  QCOMPARE(png.size(), view()->chartView()->size() * view()->chartView()->devicePixelRatio());

  // A category X axis (the contact law), not coloured: one series, x = the category's index.
  view()->groupCombo()->setCurrentIndex(view()->groupCombo()->findData(-1));
  view()->xCombo()->setCurrentIndex(view()->xCombo()->findData(model));
  series = view()->series();
  QCOMPARE(int(series.size()), 1);
  const QStringList cats = view()->categories();
  QCOMPARE(cats, QStringList({"hertz", "elastic_foundation"}));
  expect.clear();
  for (const auto& r : stored_.rows)
    if (r.status == "done")
      expect.insert({double(cats.indexOf(QString::fromStdString(r.parameters[model].get<std::string>()))), r.outputs[max]});
  QCOMPARE(points(series), expect);
  QTest::qWait(100);  // the chart lays out its new axes on the next event-loop pass
  QVERIFY(w_->grab().save("screenshots/sweep_view_categories.png"));

  // The clearance as X: only the good clearance has points.
  view()->xCombo()->setCurrentIndex(view()->xCombo()->findData(clearance));
  for (const auto& pt : points(view()->series())) QCOMPARE(pt.first, 0.00025);
  QCOMPARE(int(points(view()->series()).size()), 4);
}

void TestSweepView::csvExportIsTheTable() {
  const QString path = dir_.filePath("table.csv");
  QVERIFY(view()->exportCsv(path));
  QFile f(path);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QByteArray csv = f.readAll();
  QCOMPARE(csv, QByteArray::fromStdString(stored_.toCsv()));
  // And, independently of toCsv: the rms of each done run as the database stores it.
  const QList<QByteArray> lines = csv.trimmed().split('\n');
  QCOMPARE(lines.size(), 9);
  const int col = lines[0].split(',').indexOf("accel_rms_mps2");
  QVERIFY(col > 0);
  auto p = jw::db::Project::open(project_);
  QSqlQuery q(p->db());
  QVERIFY(q.exec(QStringLiteral("SELECT run_index, outputs_json FROM sweep_runs WHERE sweep_id = %1 AND status = 'done'")
                     .arg(sweepId_)));
  int n = 0;
  while (q.next()) {
    const double rms = json::parse(q.value(1).toString().toStdString()).at("accel_rms_mps2").get<double>();
    const double cell = lines[1 + q.value(0).toInt()].split(',')[col].toDouble();
    QVERIFY(std::abs(cell - rms) <= 1e-9 * std::abs(rms));
    ++n;
  }
  QCOMPARE(n, 4);
  // A file that cannot be written: an error naming it, nothing else changed.
  QString error;
  QVERIFY(!view()->exportCsv(dir_.filePath("no/such/folder/t.csv"), &error));
  QVERIFY2(error.contains("t.csv"), qPrintable(error));
}

void TestSweepView::doubleClickOpensTheRun() {
  QTableView* tv = view()->tableView();
  int failedRow = -1, doneRow = -1;
  for (int r = 0; r < 8; ++r) (stored_.rows[r].status == "done" ? doneRow : failedRow) = r;
  // A failed run has no curves: a double-click on it does nothing.
  const auto before = w_->selection().simulationIds;
  emit tv->doubleClicked(tv->model()->index(failedRow, 2));
  QCOMPARE(w_->selection().simulationIds, before);
  QCOMPARE(w_->centralTabs()->currentWidget(), static_cast<QWidget*>(view()));

  // A done run, double-clicked with the mouse: its simulation alone in the comparison view.
  const qint64 sim = stored_.rows[doneRow].simulation_id;
  QVERIFY(sim > 0);
  QSignalSpy clicked(tv, &QAbstractItemView::doubleClicked);
  const QModelIndex cell = tv->model()->index(doneRow, 1);
  tv->scrollTo(cell);
  // As a user's double-click reaches the view: press/release, then the second press as a double-click.
  QTest::mouseClick(tv->viewport(), Qt::LeftButton, {}, tv->visualRect(cell).center());
  QTest::mouseDClick(tv->viewport(), Qt::LeftButton, {}, tv->visualRect(cell).center());
  QVERIFY2(clicked.count() == 1, qPrintable(QString("doubleClicked emitted %1 times").arg(clicked.count())));
  QCOMPARE(w_->selection().simulationIds, std::vector<qint64>{sim});
  QCOMPARE(w_->centralTabs()->currentWidget(), static_cast<QWidget*>(w_->centralSplitter()));
  QVERIFY(w_->waitForComparison());
  QVERIFY(w_->accelerationChart()->curveCount() >= 1);
  QTest::qWait(100);
  QVERIFY(w_->grab().save("screenshots/sweep_run_opened.png"));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_sweep_view");
  QApplication app(argc, argv);
  TestSweepView t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_sweep_view.moc"
