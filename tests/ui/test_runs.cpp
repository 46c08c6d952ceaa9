// Runs on worker threads: a run streams its samples into the chart and ends "done"
// with its channels stored; a cancelled run stops within a second, is marked
// "cancelled" and stores no channel; several runs go at once; a new project runs its
// schemes by itself; the GUI thread never stalls more than 50 ms while runs go (the
// time it waits for a core on an oversubscribed machine aside).
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <tuple>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>
#include <QtTest>

#include "db/project.h"
#include "db/project_items.h"
#include "ui/acceleration_chart.h"
#include "ui/comparison_view.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/run_panel.h"
#include "ui/run_queue.h"
#include "ui/vtk_view.h"

using jw::ui::RunState;

// CPU time the calling thread has used.
static double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

// The application's clock, shared by the stall meter and the event tracer below.
static QElapsedTimer& appClock() {
  static QElapsedTimer c;
  if (!c.isValid()) c.start();
  return c;
}

// How long the calling thread has waited, runnable, for a core (the scheduler's run-queue
// delay, /proc/thread-self/schedstat, field 2); -1 where the kernel does not say.
static qint64 runQueueWaitNs() {
  const int fd = ::open("/proc/thread-self/schedstat", O_RDONLY);
  if (fd < 0) return -1;
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return -1;
  buf[n] = 0;
  unsigned long long cpu = 0, wait = 0;
  return std::sscanf(buf, "%llu %llu", &cpu, &wait) == 2 ? static_cast<qint64>(wait) : -1;
}

// Longest gap between ticks of a 5 ms timer: how long the event loop was blocked. Each
// gap is also counted without the time the GUI thread spent waiting for a core while
// runnable: what the application itself blocked (work, or waiting on a lock, the disk or
// OpenGL), as opposed to what other processes on a shared machine took from it.
class StallMeter : public QObject {
 public:
  StallMeter() {
    timer_.setInterval(5);
    timer_.setTimerType(Qt::PreciseTimer);
    connect(&timer_, &QTimer::timeout, this, [this] {
      const qint64 now = appClock().nsecsElapsed();
      const qint64 wait = runQueueWaitNs();
      if (last_ >= 0) {
        const qint64 gap = now - last_;
        const qint64 own = wait >= 0 && lastWait_ >= 0 ? gap - (wait - lastWait_) : gap;
        worst_ns_ = std::max(worst_ns_, gap);
        worstOwn_ns_ = std::max(worstOwn_ns_, own);
        if (gap > 25'000'000) gaps_.push_back({now / 1'000'000, gap / 1e6, own / 1e6});
      }
      last_ = now;
      lastWait_ = wait;
    });
    timer_.start();
  }
  double worst_ms() const { return worst_ns_ / 1e6; }
  // The longest gap less the time the GUI thread waited for a core in it.
  double worstOwn_ms() const { return worstOwn_ns_ / 1e6; }
  bool knowsWaits() const { return lastWait_ >= 0; }
  // Gaps over 25 ms: how long, the part not spent waiting for a core, when they ended (ms
  // on the application's clock).
  QString gaps() const {
    QStringList out;
    for (const auto& [at, ms, own] : gaps_)
      out << QStringLiteral("%1 (own %2) ms at t=%3 ms").arg(ms, 0, 'f', 1).arg(own, 0, 'f', 1).arg(at);
    return out.isEmpty() ? QStringLiteral("none") : out.join(QStringLiteral(", "));
  }

 private:
  QTimer timer_;
  qint64 last_ = -1, lastWait_ = -1, worst_ns_ = 0, worstOwn_ns_ = 0;
  std::vector<std::tuple<qint64, double, double>> gaps_;
};

class TestRuns : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void runToCompletionStoresAndShowsTheCurve();
  void cancelStopsWithinASecondAndStoresNothing();
  void severalRunsAtOnceWithoutStallingTheGui();
  void newProjectRunsItsSchemesOnce();

 private:
  QTemporaryDir dir_;
  static qint64 studyId(jw::ui::MainWindow& w) {
    return jw::db::listItems(w.session()->project(), jw::db::ItemKind::Study).front().id;
  }
  static bool showAndWait(jw::ui::MainWindow& w) {
    QSignalSpy painted(w.shellView(), &jw::ui::VtkView::frameSwapped);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) return false;
    if (painted.isEmpty() && !painted.wait(10000)) return false;
    return true;
  }
};

void TestRuns::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
  QDir().mkpath("screenshots");
}

void TestRuns::runToCompletionStoresAndShowsTheCurve() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("complete.jwdb"), true));
  QVERIFY(showAndWait(w));
  const int before = w.accelerationChart()->curveCount();
  const int row = w.runScheme(studyId(w), "2");
  QVERIFY(row >= 0);
  QTRY_VERIFY_WITH_TIMEOUT(w.runQueue()->job(row).state == RunState::Done, 30000);
  const qint64 sim = w.runQueue()->job(row).simulationId;
  QCOMPARE(w.runPanel()->stateText(row), QStringLiteral("done"));

  const auto info = jw::db::loadSimulation(w.session()->project(), sim);
  QCOMPARE(info.status, QStringLiteral("done"));
  const auto channels = jw::db::loadSimulationChannels(w.session()->project(), sim);
  QVERIFY(channels.size() >= 10);
  bool accel = false;
  for (const auto& c : channels)
    if (c.name == "accel_x_mps2") {
      accel = true;
      QCOMPARE(c.unit, std::string("m/s^2"));
      QCOMPARE(c.sample_rate_hz, 5000.0);
      QVERIFY(c.values.size() >= 4999);
    }
  QVERIFY(accel);
  // The stored curve is on the chart, in the scheme's colour.
  QTRY_COMPARE(w.accelerationChart()->curveCount(), before + 1);
  bool found = false;
  for (int i = 0; i < w.accelerationChart()->curveCount(); ++i) {
    QLineSeries* s = w.accelerationChart()->curve(i);
    if (s->name().contains("Scheme 2")) {
      found = true;
      QVERIFY(s->count() > 600);  // drawn decimated (first/min/max per bucket); stored in full
      QCOMPARE(s->pen().color(), jw::ui::schemeColour("2"));
    }
  }
  QVERIFY2(found, "no Scheme 2 curve on the chart");
  QTest::qWait(150);
  QVERIFY(w.grab().save("screenshots/run_complete.png"));
}

void TestRuns::cancelStopsWithinASecondAndStoresNothing() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("cancel.jwdb"), true));
  QVERIFY(showAndWait(w));
  // Many recorded cycles: a long run that streams once its settling cycles are done.
  const int row = w.runScheme(studyId(w), "2", 400);
  QVERIFY(row >= 0);
  QTRY_VERIFY_WITH_TIMEOUT(w.runQueue()->job(row).state == RunState::Running, 10000);
  const qint64 sim = w.runQueue()->job(row).simulationId;
  QVERIFY(sim > 0);
  // Partial curves stream in while the run goes.
  QTRY_VERIFY_WITH_TIMEOUT(w.comparisonView()->liveSamplesReceived(sim) > 2000, 20000);
  // Drawn: one point per degree of the current cycle (waited for: a poll just after a new
  // revolution began sees only its first points).
  QTRY_VERIFY_WITH_TIMEOUT(w.comparisonView()->livePointCount(sim) > 20, 5000);
  QCOMPARE(jw::db::loadSimulation(w.session()->project(), sim).status, QStringLiteral("running"));
  QTRY_VERIFY_WITH_TIMEOUT(w.runQueue()->job(row).remaining_s > 0, 5000);  // an estimate of the time left
  QVERIFY(w.grab().save("screenshots/run_streaming.png"));

  QPushButton* cancel = w.runPanel()->cancelButton(row);
  QVERIFY(cancel && cancel->isEnabled());
  QElapsedTimer t;
  t.start();
  QTest::mouseClick(cancel, Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(w.runQueue()->job(row).state == RunState::Cancelled, 1000);
  const qint64 took = t.elapsed();
  qInfo("cancel took effect after %lld ms", took);
  QVERIFY2(took < 1000, qPrintable(QString("cancel took %1 ms").arg(took)));
  QCOMPARE(w.runPanel()->stateText(row), QStringLiteral("cancelled"));
  QVERIFY(!cancel->isEnabled());

  const auto info = jw::db::loadSimulation(w.session()->project(), sim);
  QCOMPARE(info.status, QStringLiteral("cancelled"));
  QVERIFY(jw::db::loadSimulationChannels(w.session()->project(), sim).empty());  // nothing half-done
  QCOMPARE(w.comparisonView()->liveCurveCount(), 0);
}

void TestRuns::severalRunsAtOnceWithoutStallingTheGui() {
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("several.jwdb"), true));
  QVERIFY(showAndWait(w));
  QTest::qWait(200);
  StallMeter meter;
  // Four schemes, 8 recorded cycles each: longer than a blink, streaming all the while.
  const auto rows = w.runAllSchemes(studyId(w), 8);
  QCOMPARE(rows.size(), size_t(4));
  int maxRunning = 0;
  QElapsedTimer t;
  t.start();
  while (w.runQueue()->busy() && t.elapsed() < 120000) {
    int running = 0;
    for (int r = 0; r < w.runQueue()->count(); ++r) running += w.runQueue()->job(r).state == RunState::Running;
    maxRunning = std::max(maxRunning, running);
    QTest::qWait(20);
  }
  QVERIFY(!w.runQueue()->busy());
  const double worst = meter.worst_ms(), own = meter.worstOwn_ms();
  qInfo("longest event-loop stall during 4 runs (%d at once): %.1f ms, %.1f ms without waiting for a core%s, over "
        "%.1f s; gaps over 25 ms: %s",
        maxRunning, worst, own, meter.knowsWaits() ? "" : " (unknown here)", t.elapsed() / 1000.0,
        qPrintable(meter.gaps()));
  // At most 50 ms. (Once every repaint of the window composed it through software GL for
  // the VTK QOpenGLWidget: 90-250 ms; the 3D view now renders off-screen on a thread of
  // its own.) On a shared, oversubscribed machine a stall can also be the GUI thread
  // waiting for a core, work of other processes rather than of the application: a stall
  // over 50 ms that is within 50 ms without that wait is an expected failure; a stall the
  // application makes itself (work, or waiting on a lock, the disk or OpenGL) fails.
  // JW_TRACE_SLOW_EVENTS=<ms> names the slow GUI steps and their CPU time.
#ifndef __SANITIZE_ADDRESS__
  if (worst > 50.0 && own <= 50.0 && meter.knowsWaits())
    QEXPECT_FAIL("", "over 50 ms only while the GUI thread waited for a core (machine oversubscribed)", Continue);
  QVERIFY2(worst <= 50.0, qPrintable(QString("event loop stalled %1 ms").arg(worst)));
  QVERIFY2(own <= 50.0, qPrintable(QString("event loop stalled %1 ms, not waiting for a core").arg(own)));
#else
  // ASan + UBSan build (scripts/ci-sanitizers.sh): instrumented code runs several times
  // slower, so the stall is printed above, not judged; the rest of the test still runs.
#endif
  // Several at once: at least as many as the pool's idealThreadCount. (A job still
  // shows "running" while its results are stored off the GUI thread, when the pool
  // may already have started the next one, so the count shown can be one more.)
  QVERIFY2(maxRunning >= std::min(4, w.runQueue()->maxThreads()), qPrintable(QString::number(maxRunning)));
  for (int r : rows)
    QCOMPARE(jw::db::loadSimulation(w.session()->project(), w.runQueue()->job(r).simulationId).status,
             QStringLiteral("done"));
}

void TestRuns::newProjectRunsItsSchemesOnce() {
  jw::ui::MainWindow w;  // auto-run on, as in the application
  QVERIFY(w.autoRunNewProjects());
  QSignalSpy demo(&w, &jw::ui::MainWindow::demoReady);
  QVERIFY(w.openProject(dir_.filePath("fresh.jwdb"), true));
  QVERIFY(showAndWait(w));
  QTRY_VERIFY_WITH_TIMEOUT(w.runQueue()->count() == 4 && !w.runQueue()->busy(), 60000);
  const auto sims = jw::db::listItems(w.session()->project(), jw::db::ItemKind::Simulation);
  QCOMPARE(sims.size(), size_t(4));
  for (const auto& s : sims) QVERIFY2(s.detail.endsWith("done"), qPrintable(s.detail));

  // Then the demo experiments: one per clearance scheme, labelled synthetic, each with a
  // stored comparison; the Scheme 2 one opens.
  QTRY_VERIFY_WITH_TIMEOUT(demo.count() == 1, 120000);
  QCOMPARE(demo.at(0).at(0).toBool(), true);
  const auto exps = jw::db::listItems(w.session()->project(), jw::db::ItemKind::Experiment);
  QCOMPARE(exps.size(), size_t(3));
  for (const auto& e : exps) {
    const auto info = jw::db::loadExperiment(w.session()->project(), e.id);
    QVERIFY2(info.name.contains("Synthetic") && info.name.contains("(demo)"), qPrintable(info.name));
    QVERIFY2(info.notes.startsWith("SYNTHETIC"), qPrintable(info.notes));
  }
  const auto comps = jw::db::listItems(w.session()->project(), jw::db::ItemKind::Comparison);
  QCOMPARE(comps.size(), size_t(3));
  QCOMPARE(w.currentComparisonId(), comps[1].id);
  QVERIFY(w.waitForComparison());
  // The measured mean of the synthetic scheme 2 trials over the reference and scheme 2 runs.
  bool measured = false;
  for (int i = 0; i < w.accelerationChart()->curveCount(); ++i)
    measured |= w.accelerationChart()->curve(i)->name().contains("Synthetic rig, scheme 2");
  QVERIFY(measured);
  QTest::qWait(200);
  QVERIFY(w.grab().save("screenshots/new_project_all_schemes.png"));
  const int curves = w.accelerationChart()->curveCount();

  // Reopening shows the same, nothing re-run or added again.
  jw::ui::MainWindow again;
  QVERIFY(again.openProject(dir_.filePath("fresh.jwdb"), false));
  QVERIFY(again.waitForComparison());
  QCOMPARE(again.runQueue()->count(), 0);
  QCOMPARE(again.accelerationChart()->curveCount(), curves);
  QCOMPARE(jw::db::listItems(again.session()->project(), jw::db::ItemKind::Experiment).size(), size_t(3));
}

// With JW_TRACE_SLOW_EVENTS set, names every event that keeps the GUI thread longer than
// its value in ms (25 if not a number), with the time it ended on the application's clock.
class TracingApp : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* r, QEvent* e) override {
    static const int threshold = [] {
      bool ok = false;
      const int v = qEnvironmentVariableIntValue("JW_TRACE_SLOW_EVENTS", &ok);
      return ok && v > 0 ? v : 25;
    }();
    static const bool trace = qEnvironmentVariableIsSet("JW_TRACE_SLOW_EVENTS");
    if (!trace || QThread::currentThread() != thread()) return QApplication::notify(r, e);
    // Named before delivery: the event may delete its receiver (DeferredDelete).
    const int type = e->type();
    const char* cls = r->metaObject()->className();
    const char* parentCls = r->parent() ? r->parent()->metaObject()->className() : "-";
    const QString name = r->objectName();
    QElapsedTimer t;
    t.start();
    const double cpu0 = threadCpuMs();
    const bool res = QApplication::notify(r, e);
    // The thread's CPU time tells work (cpu close to the wall time) from waiting for a core.
    if (t.elapsed() > threshold)  // a timer is named by its owner (the timer itself is anonymous)
      qInfo("slow event %d to %s '%s' (in %s): %lld ms (cpu %.0f ms), ended at t=%lld ms", type, cls,
            qPrintable(name), parentCls, t.elapsed(), threadCpuMs() - cpu0, appClock().elapsed());
    return res;
  }
};

int main(int argc, char** argv) {
  appClock();
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_runs");
  TracingApp app(argc, argv);
  TestRuns t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_runs.moc"
