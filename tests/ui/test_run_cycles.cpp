// 100 start/cancel cycles through the real run queue of the main window, three
// runs at a time (more than the pool's threads, so some wait queued): runs are
// cancelled at random moments (seeded) from the run panel's buttons or the
// queue, and every tenth cycle one short run is left to finish. Checked: no
// crash; every cycle settles within 20 s (no deadlock); each job ends done or
// cancelled with the same status in the project; the project holds exactly one
// row per job, every "done" row has all its channels whole and every
// cancelled row no result at all (nothing half-written); the window closes
// within 10 s and leaves no pooled thread behind.
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThreadPool>
#include <QtTest>

#include <memory>
#include <random>

#include "db/project.h"
#include "db/project_items.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/run_panel.h"
#include "ui/run_queue.h"

using jw::ui::RunState;

namespace {
// Threads of QThreadPools alive in this process: Qt names them "Thread (pooled)".
int pooledThreads() {
  int n = 0;
  for (const QString& task : QDir("/proc/self/task").entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QFile comm(QStringLiteral("/proc/self/task/%1/comm").arg(task));
    if (comm.open(QIODevice::ReadOnly) && comm.readAll().trimmed() == "Thread (pooled)") ++n;
  }
  return n;
}
}  // namespace

class TestRunCycles : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QStandardPaths::setTestModeEnabled(true);
  }
  void hundredStartCancelCyclesLeaveNothingHalfDone();

 private:
  QTemporaryDir dir_;
};

void TestRunCycles::hundredStartCancelCyclesLeaveNothingHalfDone() {
  const int cycles = qEnvironmentVariableIsSet("JW_RUN_CYCLES") ? qEnvironmentVariableIntValue("JW_RUN_CYCLES") : 100;
  const QString path = dir_.filePath("cycles.jwdb");
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> wait_ms(0, 150);
  int jobs = 0, done = 0, cancelled = 0, by_button = 0, maxRunning = 0, maxPooled = 0;
  QElapsedTimer total;
  total.start();
  {
    auto w = std::make_unique<jw::ui::MainWindow>();
    w->setAutoRunNewProjects(false);
    QVERIFY(w->openProject(path, true));
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    const qint64 study = jw::db::listItems(w->session()->project(), jw::db::ItemKind::Study).front().id;
    jw::ui::RunQueue* q = w->runQueue();
    for (int c = 0; c < cycles; ++c) {
      const bool letShortFinish = c % 10 == 9;
      // Two long runs (400 recorded cycles) and a short one (1 cycle).
      const int rows[3] = {w->runScheme(study, "2", 400), w->runScheme(study, "1", 400), w->runScheme(study, "0", 1)};
      for (int r : rows) QVERIFY(r >= 0);
      jobs += 3;
      QTest::qWait(wait_ms(rng));
      int running = 0;
      for (int r : rows) running += q->job(r).state == RunState::Running;
      maxRunning = std::max(maxRunning, running);
      maxPooled = std::max(maxPooled, pooledThreads());
      for (int i = 0; i < 3; ++i) {
        if (i == 2 && letShortFinish) continue;
        QPushButton* b = w->runPanel()->cancelButton(rows[i]);
        if (b && b->isEnabled() && (rng() & 1)) {
          QTest::mouseClick(b, Qt::LeftButton);
          ++by_button;
        } else {
          q->cancel(rows[i]);
        }
      }
      QTRY_VERIFY2_WITH_TIMEOUT(!q->busy(), qPrintable(QString("cycle %1 did not settle").arg(c)), 20000);
    }
    // Every job ended done or cancelled, and the project says the same.
    for (int r = 0; r < q->count(); ++r) {
      const auto& j = q->job(r);
      QVERIFY2(j.state == RunState::Done || j.state == RunState::Cancelled,
               qPrintable(QString("job %1: %2 (%3)").arg(r).arg(jw::ui::toString(j.state), j.message)));
      QVERIFY2(j.simulationId > 0, qPrintable(QString("job %1 has no stored row").arg(r)));
      const QString status = jw::db::loadSimulation(w->session()->project(), j.simulationId).status;
      QCOMPARE(status, j.state == RunState::Done ? QStringLiteral("done") : QStringLiteral("cancelled"));
      (j.state == RunState::Done ? done : cancelled)++;
    }
    QCOMPARE(q->count(), jobs);
    QElapsedTimer closing;
    closing.start();
    w.reset();  // ~RunQueue cancels and waits for its workers
    QVERIFY2(closing.elapsed() < 10000, qPrintable(QString("closing took %1 ms").arg(closing.elapsed())));
  }
  QThreadPool::globalInstance()->waitForDone();
  QCOMPARE(QThreadPool::globalInstance()->activeThreadCount(), 0);
  QVERIFY2(maxPooled > 0, "no pooled thread seen while runs went: the thread count below proves nothing");
  QTRY_COMPARE_WITH_TIMEOUT(pooledThreads(), 0, 5000);

  // The file after the window closed: one row per job, nothing half-written.
  auto p = jw::db::Project::open(path);
  QSqlQuery s(p->db());
  QVERIFY(s.exec("PRAGMA integrity_check") && s.next());
  QCOMPARE(s.value(0).toString(), QStringLiteral("ok"));
  QVERIFY(s.exec("SELECT count(*) FROM simulations") && s.next());
  QCOMPARE(s.value(0).toInt(), jobs);
  QVERIFY(s.exec("SELECT count(*) FROM simulations WHERE status NOT IN ('done', 'cancelled')") && s.next());
  QCOMPARE(s.value(0).toInt(), 0);
  // Done: at least ten channels, each blob 8 bytes per sample it declares.
  QVERIFY(s.exec("SELECT count(*) FROM simulations m WHERE m.status = 'done' AND ("
                 "(SELECT count(*) FROM simulation_channels c WHERE c.simulation_id = m.id) < 10 OR EXISTS ("
                 "SELECT 1 FROM simulation_channels c WHERE c.simulation_id = m.id AND "
                 "(c.sample_count = 0 OR length(c.samples) != 8 * c.sample_count)))") &&
          s.next());
  QCOMPARE(s.value(0).toInt(), 0);
  QVERIFY(s.exec("SELECT count(*) FROM simulations m WHERE m.status = 'cancelled' AND ("
                 "EXISTS (SELECT 1 FROM simulation_channels c WHERE c.simulation_id = m.id) OR "
                 "EXISTS (SELECT 1 FROM wear_maps w WHERE w.simulation_id = m.id))") &&
          s.next());
  QCOMPARE(s.value(0).toInt(), 0);
  QVERIFY(done > 0);       // the short runs left alone finished
  QVERIFY(cancelled > 0);  // and the rest were cancelled
  QVERIFY2(maxRunning >= 2, qPrintable(QString::number(maxRunning)));
  qInfo("%d start/cancel cycles, %d runs (%d cancelled, %d from the run panel's button, %d done), up to %d running "
        "at once and %d pooled threads; 0 failures, 0 half-written rows, 0 pooled threads left; %.1f s",
        cycles, jobs, cancelled, by_button, done, maxRunning, maxPooled, total.elapsed() / 1000.0);
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_run_cycles");
  QApplication app(argc, argv);
  TestRunCycles t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_run_cycles.moc"
