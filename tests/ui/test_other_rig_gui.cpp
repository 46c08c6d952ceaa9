// Issue 18, the combined GUI test: a user's own R-S-S-P (crank 70 mm, rod 280 mm, crank
// pivot (0, 90, 110) mm, 50 r/min, clearance 0.20 mm) built in a real window through the
// Study dock's widgets (typed and confirmed, never JSON), stored with "Store as new study…",
// then Scheme 0 and Scheme 2 run from the project tree's context menu. Checked against
// numbers computed here, with core's closed form (core/rssp/rssp_closed_form.h) of THIS
// rig written out as literals (not read back from the study):
//  - the stored study's geometry is what was typed and the dock's closure error is ~0;
//  - the Scheme 0 run's slider acceleration is the closed form of this rig;
//  - the comparison's "Ideal joints (closed form)" curve is this rig's closed form, and
//    not the reference rig's;
//  - Table 7's MSD of the Scheme 2 run is the mean over the stored last revolution of
//    (a_sim - a_ideal)^2, computed here sample by sample from the stored channels.
//  - the comparison does not count this rig as the paper's (no paper figure beside its
//    Table 7), although the study keeps the reference study's name.
#include <QAction>
#include <QApplication>
#include <QChart>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeView>
#include <QUndoStack>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/study/rssp_geometry.h"
#include "core/study/rssp_geometry_edit.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "ui/acceleration_chart.h"
#include "ui/comparison_data.h"
#include "ui/comparison_view.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/run_queue.h"
#include "ui/study_form.h"
#include "tests/ui/modal_watch.h"
#include "tests/core/other_rig.h"

using jw::ui::ProjectTreeModel;
using jw::ui::RunState;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kOmega50 = 50.0 * 2.0 * kPi / 60.0;  // 50 r/min in rad/s
constexpr double kOmega60 = 2.0 * kPi;                // the reference rig's 60 r/min

// The other rig, as the issue states it (m); guide along x through the origin, crank
// assembled along +z at driver angle 0.
jw::rssp::RsspGeometry otherRig() { return jw::testing::otherRigGeometry(); }
// The reference rig's drawing (docs/model.md): crank 80 mm, rod 300 mm, pivot (0, 100, 120) mm.
jw::rssp::RsspGeometry referenceRig() {
  jw::rssp::RsspGeometry g;
  g.crank_pivot_y_m = 0.10;
  g.crank_pivot_z_m = 0.12;
  g.crank_length_m = 0.08;
  g.rod_length_m = 0.30;
  return g;
}
double closedFormAccel(const jw::rssp::RsspGeometry& g, double theta_rad, double omega) {
  return jw::rssp::sliderKinematics(g, theta_rad, omega).a_mps2;
}

using jw::testing::onNext;

// The stored channel `name` of a run.
const jw::results::Channel* channel(const std::vector<jw::results::Channel>& cs, const char* name) {
  for (const auto& c : cs)
    if (c.name == name) return &c;
  return nullptr;
}

// The samples of the stored run's last complete crank revolution, by hand: the crank
// angle is stored wrapped to [0, 2 pi) (core/sim/result_channels.h), so a revolution
// starts where it falls back by more than half a turn; a last piece shorter than 90 % of
// the revolution before it is a fragment, and the one before it is taken. (The rule the
// statistics state in core/sim/result_channels.cpp, lastCrankCycle; written out here so
// the MSD below is computed from the stored samples, not by the code under test.)
struct Revolution {
  std::vector<double> theta_rad, accel_mps2;
};
Revolution lastRevolution(const std::vector<jw::results::Channel>& cs) {
  Revolution r;
  const auto* th = channel(cs, "crank_angle_rad");
  const auto* a = channel(cs, "accel_x_mps2");
  if (!th || !a || th->values.size() != a->values.size() || th->values.size() < 2) return r;
  std::vector<size_t> starts{0};
  for (size_t i = 1; i < th->values.size(); ++i)
    if (th->values[i] < th->values[i - 1] - kPi) starts.push_back(i);
  size_t begin = starts.back(), end = th->values.size();
  if (starts.size() >= 2) {
    const size_t before = starts.back() - starts[starts.size() - 2];
    if (10 * (end - begin) < 9 * before) {
      end = starts.back();
      begin = starts[starts.size() - 2];
    }
  }
  for (size_t i = begin; i < end; ++i) {
    r.theta_rad.push_back(th->values[i]);
    r.accel_mps2.push_back(a->values[i]);
  }
  return r;
}

QModelIndex treeItem(QAbstractItemModel* m, int kind, qint64 id) {
  for (int g = 0; g < m->rowCount(); ++g)
    for (int r = 0; r < m->rowCount(m->index(g, 0)); ++r) {
      const QModelIndex it = m->index(r, 0, m->index(g, 0));
      if (it.data(ProjectTreeModel::KindRole).toInt() == kind && it.data(ProjectTreeModel::IdRole).toLongLong() == id)
        return it;
    }
  return {};
}

}  // namespace

class TestOtherRigGui : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void buildTheOtherRigInTheStudyDock();
  void runSchemes0And2FromTheTree();
  void scheme0IsTheClosedFormOfThisRig();
  void table7WithScheme0Shown();
  void idealCurveIsTheClosedFormOfThisRig();
  void table7MsdIsTheHandComputation();
  void cleanupTestCase();

 private:
  // Types `text` into the dock's field `name` (its objectName) like a user: select all, type, Enter.
  bool type(const QString& name, const QString& text);
  // Opens the tree's context menu on `idx` and chooses the entry `entry`; false if it is not there.
  bool chooseFromContextMenu(const QModelIndex& idx, const QString& entry);
  jw::ui::StudyForm* form() const { return w_->studyForm(); }
  QDockWidget* dock(const char* name) const { return w_->findChild<QDockWidget*>(QLatin1String(name)); }

  QElapsedTimer clock_;
  QTemporaryDir dir_;
  std::unique_ptr<jw::ui::MainWindow> w_;
  qint64 otherStudy_ = 0;
  qint64 sim0_ = 0, sim2_ = 0;
};

void TestOtherRigGui::initTestCase() {
  clock_.start();
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);  // never the user's settings
  QDir().mkpath("screenshots");
  w_ = std::make_unique<jw::ui::MainWindow>();
  w_->setAutoRunNewProjects(false);  // only the runs this test starts
  QString error;
  QVERIFY2(w_->openProject(dir_.filePath("other-rig.jwdb"), true, &error), qPrintable(error));
  QVERIFY(w_->waitForComparison());
  w_->show();
  QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
}

bool TestOtherRigGui::type(const QString& name, const QString& text) {
  auto* e = dock("studyDock")->findChild<QLineEdit*>(name);
  if (!e || !e->isEnabled() || e->isReadOnly()) return false;
  if (auto* scroll = dock("studyDock")->findChild<QScrollArea*>()) scroll->ensureWidgetVisible(e);
  e->setFocus();
  e->selectAll();
  QTest::keyClicks(e, text);
  QTest::keyClick(e, Qt::Key_Return);
  // Accepted: no error at the field and the field shows the value (re-read from the study).
  return form()->fieldError(name).isEmpty() && e->text() == text;
}

bool TestOtherRigGui::chooseFromContextMenu(const QModelIndex& idx, const QString& entry) {
  dock("projectDock")->raise();
  QTest::qWait(50);
  QTreeView* tree = w_->projectTree();
  tree->scrollTo(idx);
  const QRect r = tree->visualRect(idx);
  if (!r.isValid() || tree->indexAt(r.center()) != idx) return false;
  // Shared with the watcher: it may outlive this call if no menu ever opens.
  auto chosen = std::make_shared<bool>(false);
  auto entries = std::make_shared<QStringList>();
  auto menu = onNext<QMenu>([chosen, entries, entry](QMenu* popup) {
    QAction* pick = nullptr;
    for (QAction* a : popup->actions()) {
      *entries << a->text();
      if (a->text() == entry) pick = a;
    }
    if (!pick) {
      popup->close();
      return;
    }
    *chosen = true;
    popup->setActiveAction(pick);
    QTest::keyClick(popup, Qt::Key_Return);
  });
  emit tree->customContextMenuRequested(r.center());  // returns when the menu is closed
  if (!*chosen) qWarning("no '%s' in the menu: %s", qPrintable(entry), qPrintable(entries->join(" | ")));
  return menu->seen && *chosen;
}

void TestOtherRigGui::buildTheOtherRigInTheStudyDock() {
  jw::db::Project& p = w_->session()->project();
  const size_t studiesBefore = jw::db::listItems(p, jw::db::ItemKind::Study).size();
  // File > New Study > from the reference rig: stored, selected, opened in the Study dock.
  auto* newStudyMenu = w_->findChild<QMenu*>(QStringLiteral("newStudyMenu"));
  QVERIFY(newStudyMenu);
  QAction* fromReference = nullptr;
  for (QAction* a : newStudyMenu->actions())
    if (a->objectName() == QLatin1String("newReferenceStudyAction")) fromReference = a;
  QVERIFY(fromReference && fromReference->isEnabled());
  fromReference->trigger();
  const auto studies = jw::db::listItems(p, jw::db::ItemKind::Study);
  QCOMPARE(studies.size(), studiesBefore + 1);
  QCOMPARE(form()->studyId(), studies.back().id);
  dock("studyDock")->raise();
  w_->resizeDocks({dock("studyDock")}, {460}, Qt::Horizontal);
  QTest::qWait(50);
  const int edits0 = form()->undoStack()->count();

  // The reference rig first (mm in the dock).
  auto* crank = dock("studyDock")->findChild<QLineEdit*>(QStringLiteral("geometry/crank_length_m"));
  QVERIFY(crank);
  QCOMPARE(crank->text(), QStringLiteral("80"));

  // The other rig, field by field, each typed and confirmed (each edit re-assembles the
  // R-S-S-P and is checked by the study reader; an intermediate rig must assemble too).
  QVERIFY(type(QStringLiteral("geometry/crank_pivot_x_m"), QStringLiteral("0")));  // unchanged: no edit
  QVERIFY(type(QStringLiteral("geometry/crank_pivot_y_m"), QStringLiteral("90")));
  QVERIFY(type(QStringLiteral("geometry/crank_pivot_z_m"), QStringLiteral("110")));
  QVERIFY(type(QStringLiteral("geometry/crank_length_m"), QStringLiteral("70")));
  QVERIFY(type(QStringLiteral("geometry/rod_length_m"), QStringLiteral("280")));
  QVERIFY(type(QStringLiteral("/driver/speed_rpm"), QStringLiteral("50")));
  QVERIFY(type(QStringLiteral("/joints/C/radial_clearance_m"), QStringLiteral("0.2")));  // mm
  // Few revolutions (the run time): one to settle, two recorded (so "the last" is not the first).
  QVERIFY(type(QStringLiteral("/solver/settling_cycles"), QStringLiteral("1")));
  QVERIFY(type(QStringLiteral("/solver/cycles"), QStringLiteral("2")));
  QCOMPARE(form()->undoStack()->count(), edits0 + 8);

  // The closure error the dock shows: rounding level (the dock prints 3 digits of mm).
  auto* closure = dock("studyDock")->findChild<QLabel*>(QStringLiteral("rigGeometryClosure"));
  QVERIFY(closure);
  const QString shown = closure->text();
  QVERIFY2(shown.endsWith(QStringLiteral(" mm at the initial crank angle")), qPrintable(shown));
  bool ok = false;
  const double closure_mm = shown.section(QLatin1Char(' '), 0, 0).toDouble(&ok);
  QVERIFY2(ok, qPrintable(shown));
  // 1e-9 mm = 1e-12 m: some 1e4 ulps of a 0.3 m coordinate; a real misassembly is
  // micrometres or more (the assembly tolerance is 1 um, study::kAssemblyTolerance_m).
  QVERIFY2(std::abs(closure_mm) < 1e-9, qPrintable(shown));

  // The dock with the other rig, for the record.
  if (auto* scroll = dock("studyDock")->findChild<QScrollArea*>()) scroll->ensureVisible(0, 0);
  QTest::qWait(100);
  QVERIFY(dock("studyDock")->grab().save(QStringLiteral("screenshots/other_rig_study_dock.png")));
  if (auto* scroll = dock("studyDock")->findChild<QScrollArea*>()) {  // and its speed and cycles
    scroll->ensureWidgetVisible(dock("studyDock")->findChild<QLineEdit*>(QStringLiteral("/solver/cycles")));
    QTest::qWait(100);
    QVERIFY(dock("studyDock")->grab().save(QStringLiteral("screenshots/other_rig_study_dock_driver.png")));
    scroll->ensureVisible(0, 0);
  }

  // "Store as new study…": the name asked in a dialog.
  auto* store = dock("studyDock")->findChild<QPushButton*>(QStringLiteral("storeStudy"));
  QVERIFY(store && store->isEnabled());
  auto named = onNext<QInputDialog>([](QInputDialog* d) {
    d->setTextValue(QStringLiteral("Other rig (crank 70 mm, rod 280 mm)"));
    d->accept();
  });
  QTest::mouseClick(store, Qt::LeftButton);
  QVERIFY(QTest::qWaitFor([&] { return named->seen; }, 15000));
  const auto after = jw::db::listItems(p, jw::db::ItemKind::Study);
  QCOMPARE(after.size(), studiesBefore + 2);
  QCOMPARE(after.back().name, QStringLiteral("Other rig (crank 70 mm, rod 280 mm)"));
  otherStudy_ = after.back().id;

  // Read back from the database by core's reader: the typed rig (1e-12 m: the dock turns
  // the mm typed into m by one division, exact to rounding).
  const nlohmann::json stored = nlohmann::json::parse(jw::db::loadStudyJson(p, otherStudy_).toStdString());
  for (const char* scheme : {"0", "2"}) {
    const nlohmann::json resolved = nlohmann::json::parse(
        jw::db::schemeStudyJson(jw::db::loadStudyJson(p, otherStudy_).toStdString(), scheme));
    const jw::rssp::RsspGeometry g = jw::study::readRsspGeometry(resolved);
    const jw::rssp::RsspGeometry e = otherRig();
    QVERIFY(std::abs(g.crank_pivot_x_m - e.crank_pivot_x_m) < 1e-12);
    QVERIFY(std::abs(g.crank_pivot_y_m - e.crank_pivot_y_m) < 1e-12);
    QVERIFY(std::abs(g.crank_pivot_z_m - e.crank_pivot_z_m) < 1e-12);
    QVERIFY(std::abs(g.crank_length_m - e.crank_length_m) < 1e-12);
    QVERIFY(std::abs(g.rod_length_m - e.rod_length_m) < 1e-12);
    QVERIFY(std::abs(g.guide_offset_y_m) < 1e-12 && std::abs(g.guide_offset_z_m) < 1e-12);
    QVERIFY(std::abs(g.crank_angle_offset_rad) < 1e-12);
    QVERIFY(jw::study::rsspClosureError_m(resolved) < 1e-12);
    QCOMPARE(resolved.at(nlohmann::json::json_pointer("/driver/speed_rpm")).get<double>(), 50.0);
    QVERIFY(std::abs(resolved.at(nlohmann::json::json_pointer("/joints/C/radial_clearance_m")).get<double>() - 2e-4) <
            1e-15);
  }
  // The assembly by hand: B = A + r e_z = (0, 0.09, 0.18), C on the guide at x = sqrt(L^2 - yB^2 - zB^2).
  const double xC = std::sqrt(0.28 * 0.28 - 0.09 * 0.09 - 0.18 * 0.18);
  QVERIFY(std::abs(stored.at(nlohmann::json::json_pointer("/joints/B/point_m/2")).get<double>() - 0.18) < 1e-12);
  QVERIFY(std::abs(stored.at(nlohmann::json::json_pointer("/joints/C/point_m/0")).get<double>() - xC) < 1e-12);
  QVERIFY(std::abs(stored.at(nlohmann::json::json_pointer("/bodies/slider/position_m/0")).get<double>() - xC) < 1e-12);
  QVERIFY(std::abs(jw::rssp::sliderKinematics(otherRig(), 0.0, kOmega50).x_m - xC) < 1e-15);
}

void TestOtherRigGui::runSchemes0And2FromTheTree() {
  QVERIFY(otherStudy_ > 0);
  QAbstractItemModel* m = w_->projectTree()->model();
  const QModelIndex study = treeItem(m, ProjectTreeModel::StudyKind, otherStudy_);
  QVERIFY(study.isValid());
  w_->projectTree()->expand(study);
  QCOMPARE(m->rowCount(study), 4);
  auto scheme = [&](const QString& key) {
    for (int r = 0; r < m->rowCount(study); ++r) {
      const QModelIndex s = m->index(r, 0, study);
      if (s.data(ProjectTreeModel::IdRole).toString() == key) return s;
    }
    return QModelIndex();
  };
  jw::ui::RunQueue* q = w_->runQueue();
  const int rows0 = q->count();
  // Right-click on the scheme, "Run scheme": both queued, run on the workers side by side.
  QVERIFY(chooseFromContextMenu(scheme(QStringLiteral("0")), QStringLiteral("Run scheme")));
  QCOMPARE(q->count(), rows0 + 1);
  QVERIFY(chooseFromContextMenu(scheme(QStringLiteral("2")), QStringLiteral("Run scheme")));
  QCOMPARE(q->count(), rows0 + 2);
  const int row0 = rows0, row2 = rows0 + 1;
  QCOMPARE(q->job(row0).schemeKey, QStringLiteral("0"));
  QCOMPARE(q->job(row2).schemeKey, QStringLiteral("2"));
  QTRY_VERIFY_WITH_TIMEOUT(q->job(row0).state != RunState::Queued && q->job(row0).state != RunState::Running, 40000);
  QTRY_VERIFY_WITH_TIMEOUT(q->job(row2).state != RunState::Queued && q->job(row2).state != RunState::Running, 40000);
  QVERIFY2(q->job(row0).state == RunState::Done, qPrintable(q->job(row0).message));
  QVERIFY2(q->job(row2).state == RunState::Done, qPrintable(q->job(row2).message));
  sim0_ = q->job(row0).simulationId;
  sim2_ = q->job(row2).simulationId;
  qInfo("scheme 0 run %lld: %.2f s, scheme 2 run %lld: %.2f s", static_cast<long long>(sim0_), q->job(row0).elapsed_s,
        static_cast<long long>(sim2_), q->job(row2).elapsed_s);
  // The runs are of the stored other rig.
  jw::db::Project& p = w_->session()->project();
  for (qint64 sim : {sim0_, sim2_}) {
    const auto info = jw::db::loadSimulation(p, sim);
    QCOMPARE(info.study_id, otherStudy_);
    QCOMPARE(info.status, QStringLiteral("done"));
    const auto g = jw::study::readRsspGeometry(nlohmann::json::parse(info.study_json.toStdString()));
    QVERIFY(std::abs(g.crank_length_m - 0.07) < 1e-12 && std::abs(g.rod_length_m - 0.28) < 1e-12);
  }
  // A finished run joins the comparison: both are shown once read.
  QTRY_VERIFY_WITH_TIMEOUT(w_->comparisonView()->data().rows.size() == 2, 20000);
  QVERIFY(w_->waitForComparison());
}

void TestOtherRigGui::scheme0IsTheClosedFormOfThisRig() {
  QVERIFY(sim0_ > 0);
  const auto cs = jw::db::loadSimulationChannels(w_->session()->project(), sim0_);
  const auto* th = channel(cs, "crank_angle_rad");
  const auto* a = channel(cs, "accel_x_mps2");
  QVERIFY(th && a && th->values.size() == a->values.size());
  // Two recorded revolutions at 50 r/min (2.4 s) at the output rate.
  QVERIFY2(a->values.size() >= static_cast<size_t>(2.4 * a->sample_rate_hz) - 1, qPrintable(QString::number(a->values.size())));
  double peak = 0.0, worst = 0.0, worstReference = 0.0;
  for (size_t i = 0; i < a->values.size(); ++i) peak = std::max(peak, std::abs(closedFormAccel(otherRig(), th->values[i], kOmega50)));
  for (size_t i = 0; i < a->values.size(); ++i) {
    worst = std::max(worst, std::abs(a->values[i] - closedFormAccel(otherRig(), th->values[i], kOmega50)));
    worstReference = std::max(worstReference, std::abs(a->values[i] - closedFormAccel(referenceRig(), th->values[i], kOmega50)));
  }
  qInfo("scheme 0: peak %.6g m/s^2, max |a - a_closed| = %.3g m/s^2 (%.3g of the peak); against the reference "
        "rig's closed form %.3g of the peak",
        peak, worst, worst / peak, worstReference / peak);
  QVERIFY(peak > 1.0);  // about 1.49 m/s^2
  // 1e-6 of the peak: the engine's own bound for Scheme 0 against the closed form
  // (tests/core/test_ideal_joint_closed_form.cpp: 1e-6 relative per sample, floored at
  // 1e-3 of the peak, with the study's dopri5 relative tolerance 1e-6); relative to the
  // peak it is the same bound near the peak and looser near the zero crossings. The stored
  // crank angle is the driver's to 1e-7 deg, worth < 1e-8 of the peak here.
  QVERIFY2(worst <= 1e-6 * peak, qPrintable(QString("%1 m/s^2 of a %2 m/s^2 peak").arg(worst).arg(peak)));
  // And it is this rig's closed form, not the reference rig's (about 24 % of the peak apart at 50 r/min).
  QVERIFY2(worstReference > 0.1 * peak, qPrintable(QString::number(worstReference / peak)));
}

void TestOtherRigGui::table7WithScheme0Shown() {
  // Both runs shown: the reference curve is the Scheme 0 run itself (ui/comparison_data.cpp),
  // interpolated onto each run's crank angles, and each run's MSD is taken against it.
  const jw::ui::ComparisonData& d = w_->comparisonView()->data();
  QVERIFY(!d.sources.empty());
  QCOMPARE(d.sources.front().kind, QStringLiteral("ideal"));
  QCOMPARE(d.sources.front().id, sim0_);
  const auto cs0 = jw::db::loadSimulationChannels(w_->session()->project(), sim0_);
  const auto cs2 = jw::db::loadSimulationChannels(w_->session()->project(), sim2_);
  const Revolution r0 = lastRevolution(cs0), r2 = lastRevolution(cs2);
  QVERIFY(r0.theta_rad.size() > 1000 && r2.theta_rad.size() > 1000);
  qInfo("last revolution: scheme 0 %zu samples (%.9g..%.9g rad), scheme 2 %zu samples (%.9g..%.9g rad)",
        r0.theta_rad.size(), r0.theta_rad.front(), r0.theta_rad.back(), r2.theta_rad.size(), r2.theta_rad.front(),
        r2.theta_rad.back());
  // By hand, against the closed form of this rig.
  double msdVsClosed = 0.0;
  for (size_t i = 0; i < r2.theta_rad.size(); ++i) {
    const double dev = r2.accel_mps2[i] - closedFormAccel(otherRig(), r2.theta_rad[i], kOmega50);
    msdVsClosed += dev * dev;
  }
  msdVsClosed /= static_cast<double>(r2.theta_rad.size());
  // What the Scheme 0 reference may differ from the closed form on the Scheme 2 angles: its
  // own deviation at its samples, plus linear interpolation between them (at most
  // h^2/8 max|d2a/dtheta2|, h the largest angle step of its revolution, seam included).
  double delta0 = 0.0, h = 0.0;
  std::vector<double> sorted = r0.theta_rad;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < r0.theta_rad.size(); ++i)
    delta0 = std::max(delta0, std::abs(r0.accel_mps2[i] - closedFormAccel(otherRig(), r0.theta_rad[i], kOmega50)));
  for (size_t i = 1; i < sorted.size(); ++i) h = std::max(h, sorted[i] - sorted[i - 1]);
  h = std::max(h, sorted.front() + 2.0 * kPi - sorted.back());
  double curvature = 0.0;
  const double k = 1e-3;
  for (int i = 0; i < 3600; ++i) {
    const double t = 2.0 * kPi * i / 3600.0;
    curvature = std::max(curvature, std::abs(closedFormAccel(otherRig(), t + k, kOmega50) -
                                             2.0 * closedFormAccel(otherRig(), t, kOmega50) +
                                             closedFormAccel(otherRig(), t - k, kOmega50)) / (k * k));
  }
  const double delta = delta0 + 1.1 * h * h / 8.0 * curvature;  // 10 % for the sampled maximum
  const jw::signal::StatisticsRow* row0 = nullptr;
  const jw::signal::StatisticsRow* row2 = nullptr;
  for (const auto& r : d.rows) {
    if (r.source == "simulation " + std::to_string(sim0_)) row0 = &r;
    if (r.source == "simulation " + std::to_string(sim2_)) row2 = &r;
  }
  QVERIFY(row0 && row2);
  QCOMPARE(row0->stats.msd_from_ideal_m2ps4, 0.0);  // the reference against itself, at its own samples
  // |mean (e + d)^2 - mean e^2| <= 2 sqrt(mean e^2) max|d| + max|d|^2, e the deviation from the
  // closed form, d what the reference differs from it.
  const double bound = 2.0 * std::sqrt(msdVsClosed) * delta + delta * delta;
  qInfo("scheme 2 MSD, scheme 0 shown: table %.10g, by hand against the closed form %.10g; allowed %.3g "
        "(scheme 0 off the closed form by %.3g m/s^2, interpolation step %.3g rad)",
        row2->stats.msd_from_ideal_m2ps4, msdVsClosed, bound, delta0, h);
  QVERIFY2(std::abs(row2->stats.msd_from_ideal_m2ps4 - msdVsClosed) <= bound,
           qPrintable(QString("%1 vs %2").arg(row2->stats.msd_from_ideal_m2ps4, 0, 'g', 12).arg(msdVsClosed, 0, 'g', 12)));
  QVERIFY(bound < 1e-3 * msdVsClosed);  // and the allowance is small beside the MSD itself
}

void TestOtherRigGui::idealCurveIsTheClosedFormOfThisRig() {
  // "Show only this run" on the Scheme 2 run: the reference is then core's closed form of the
  // run's own study (ui/comparison_data.cpp), drawn as "Ideal joints (closed form)".
  const QModelIndex item = treeItem(w_->projectTree()->model(), ProjectTreeModel::SimulationKind, sim2_);
  QVERIFY(item.isValid());
  const int shown = w_->comparisonsShown();
  QVERIFY(chooseFromContextMenu(item, QStringLiteral("Show only this run")));
  QVERIFY(w_->selection().simulationIds == std::vector<qint64>{sim2_});
  QTRY_VERIFY_WITH_TIMEOUT(w_->comparisonsShown() > shown, 10000);
  QVERIFY(w_->waitForComparison());
  const jw::ui::ComparisonData& d = w_->comparisonView()->data();
  QCOMPARE(d.sources.front().label, QStringLiteral("Ideal joints (closed form)"));
  QCOMPARE(d.crankSpeed_rpm, 50.0);

  // The curve on the chart (what the user sees), point by point.
  jw::ui::AccelerationChart* chart = w_->accelerationChart();
  QLineSeries* ideal = nullptr;
  for (int i = 0; i < chart->curveCount(); ++i)
    if (chart->curve(i)->name() == QLatin1String("Ideal joints (closed form)")) ideal = chart->curve(i);
  QVERIFY(ideal);
  QVERIFY2(ideal->count() >= 360, qPrintable(QString::number(ideal->count())));
  double peak = 0.0, worst = 0.0, fromReference60 = 0.0, fromReference50 = 0.0;
  for (const QPointF& pt : ideal->points()) {
    const double th = pt.x() * kPi / 180.0;
    const double expected = closedFormAccel(otherRig(), th, kOmega50);
    peak = std::max(peak, std::abs(expected));
    worst = std::max(worst, std::abs(pt.y() - expected));
    fromReference60 = std::max(fromReference60, std::abs(pt.y() - closedFormAccel(referenceRig(), th, kOmega60)));
    fromReference50 = std::max(fromReference50, std::abs(pt.y() - closedFormAccel(referenceRig(), th, kOmega50)));
  }
  qInfo("ideal curve: %lld points, max |y - closed form of this rig| = %.3g m/s^2; from the reference rig's at 60 r/min "
        "%.3g, at 50 r/min %.3g of the peak",
        static_cast<long long>(ideal->count()), worst, fromReference60 / peak, fromReference50 / peak);
  // The same closed form evaluated at the same angles: only the degree/radian round trip
  // differs (1e-12 of the peak is some thousand ulps).
  QVERIFY2(worst <= 1e-12 * peak, qPrintable(QString::number(worst)));
  // Not the reference rig's: neither the reference study as it is (60 r/min) nor its
  // geometry at this rig's speed (79 % and 24 % of the peak apart).
  QVERIFY2(fromReference60 > 0.5 * peak, qPrintable(QString::number(fromReference60 / peak)));
  QVERIFY2(fromReference50 > 0.1 * peak, qPrintable(QString::number(fromReference50 / peak)));
  // The chart names the rig shown and its speed.
  const QString title = chart->chart()->title();
  QVERIFY2(title.contains(QStringLiteral("Other rig (crank 70 mm, rod 280 mm)")) && title.contains(QStringLiteral("50 r/min")),
           qPrintable(title));
  // Not the paper's rig: the paper's Table 7 figures (its -57.89 % coating change) do not
  // belong beside this rig's numbers.
  QVERIFY(!d.referenceRig);
  QTest::qWait(100);
  QVERIFY(w_->grab().save(QStringLiteral("screenshots/other_rig_comparison.png")));
}

void TestOtherRigGui::table7MsdIsTheHandComputation() {
  const jw::ui::ComparisonData& d = w_->comparisonView()->data();
  const std::string source = "simulation " + std::to_string(sim2_);
  const jw::signal::StatisticsRow* row = nullptr;
  for (const auto& r : d.rows)
    if (r.source == source) row = &r;
  QVERIFY(row);
  QCOMPARE(row->scheme, std::string("2"));

  // By hand: the stored last revolution, sample by sample, against the closed form of this rig.
  const Revolution rev = lastRevolution(jw::db::loadSimulationChannels(w_->session()->project(), sim2_));
  // One revolution at the output rate: 1.2 s at 5000 Hz.
  QVERIFY2(rev.theta_rad.size() >= 5990 && rev.theta_rad.size() <= 6010, qPrintable(QString::number(rev.theta_rad.size())));
  // The statistics' grid is these samples: the Scheme 2 curve shown has them, angle for angle.
  const jw::ui::SourceCurves* curve = nullptr;
  for (const auto& s : d.sources)
    if (s.kind == QLatin1String("simulation") && s.id == sim2_) curve = &s;
  QVERIFY(curve);
  QCOMPARE(curve->angle_deg.size(), rev.theta_rad.size());
  {
    std::vector<double> deg;
    for (double t : rev.theta_rad) deg.push_back(t * 180.0 / kPi);
    std::sort(deg.begin(), deg.end());
    double worst = 0.0;
    for (size_t i = 0; i < deg.size(); ++i) worst = std::max(worst, std::abs(deg[i] - curve->angle_deg[i]));
    QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));
  }
  double sum = 0.0, peakDev = 0.0;
  for (size_t i = 0; i < rev.theta_rad.size(); ++i) {
    const double dev = rev.accel_mps2[i] - closedFormAccel(otherRig(), rev.theta_rad[i], kOmega50);
    sum += dev * dev;
    peakDev = std::max(peakDev, std::abs(dev));
  }
  const double msd = sum / static_cast<double>(rev.theta_rad.size());
  qInfo("scheme 2 MSD from the closed form of this rig: table %.10g, by hand %.10g m^2/s^4 (largest deviation %.3g m/s^2)",
        row->stats.msd_from_ideal_m2ps4, msd, peakDev);
  QVERIFY(msd > 0.0);  // the clearance joint's impacts make a curve other than the ideal one
  // The same terms summed in another order (the table sums in crank-angle order): rounding only.
  QVERIFY2(std::abs(row->stats.msd_from_ideal_m2ps4 - msd) <= 1e-9 * msd,
           qPrintable(QString("%1 vs %2").arg(row->stats.msd_from_ideal_m2ps4, 0, 'g', 12).arg(msd, 0, 'g', 12)));
  // And against the reference rig's closed form it would be another number entirely.
  double sumReference = 0.0;
  for (size_t i = 0; i < rev.theta_rad.size(); ++i) {
    const double dev = rev.accel_mps2[i] - closedFormAccel(referenceRig(), rev.theta_rad[i], kOmega50);
    sumReference += dev * dev;
  }
  QVERIFY(sumReference / static_cast<double>(rev.theta_rad.size()) > 2.0 * msd);

  // Table 7 as the view shows it (5 significant digits).
  QTableWidget* table = w_->comparisonView()->statisticsTable();
  int shownRow = -1;
  for (int r = 0; r < table->rowCount(); ++r)
    if (table->item(r, 1) && table->item(r, 1)->text() == QString::fromStdString(source)) shownRow = r;
  QVERIFY(shownRow >= 0);
  QVERIFY(table->horizontalHeaderItem(6)->text().startsWith(QStringLiteral("MSD")));
  bool ok = false;
  const double cell = table->item(shownRow, 6)->text().toDouble(&ok);
  QVERIFY2(ok, qPrintable(table->item(shownRow, 6)->text()));
  QVERIFY2(std::abs(cell - msd) <= 5e-5 * msd, qPrintable(QString("%1 vs %2").arg(table->item(shownRow, 6)->text()).arg(msd)));
}

void TestOtherRigGui::cleanupTestCase() {
  if (w_) {
    w_->close();
    w_.reset();
  }
  qInfo("test time %.1f s", clock_.elapsed() / 1000.0);
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_other_rig_gui");
  QApplication app(argc, argv);
  TestOtherRigGui t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_other_rig_gui.moc"
