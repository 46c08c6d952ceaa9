// Two writers on one project: `jointwear-cli sweep` storing its runs while
// another connection (the workbench's) writes experiments and reads the tree.
// Every committed run and every write of the second connection is there
// afterwards, the second connection sees new runs while the sweep goes on (what
// View > Refresh shows), and a write lock held past the busy timeout gives a
// clear BusyError that wrote nothing, after which the same write goes through.
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "db/experiment_store.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/sweep_store.h"

using json = nlohmann::json;
using namespace jw::db;

namespace {

const QString kCli = QStringLiteral(JW_BIN_DIR "/jointwear-cli");

int scalar(Project& p, const QString& sql) {
  QSqlQuery q(p.db());
  if (!q.exec(sql) || !q.next()) return -1;
  return q.value(0).toInt();
}

// `n` one-cycle Scheme 2 runs without settling, at n crank speeds.
QString writeSweep(const QTemporaryDir& dir, int n) {
  json speeds = json::array();
  for (int i = 0; i < n; ++i) speeds.push_back(110 + i);
  json s{{"format", "jointwear-sweep"},
         {"name", "two writers"},
         {"study", JW_SOURCE_DIR "/resources/studies/rssp-reference.json"},
         {"scheme", 2},
         {"base_patch", {{"solver", {{"settling_cycles", 0}}}}},
         {"parameters", json::array({{{"name", "rpm"}, {"pointer", "/driver/speed_rpm"}, {"values", speeds}}})},
         {"outputs", {{"statistics", true}, {"series", true}}},
         {"run", {{"cycles", 1}, {"sample_rate_hz", 2000}}}};
  const QString path = dir.filePath("sweep.json");
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write %s", qPrintable(path));
  f.write(QByteArray::fromStdString(s.dump(2)));
  return path;
}

}  // namespace

class TestTwoWriters : public QObject {
  Q_OBJECT
 private slots:
  void sweepAndWorkbenchWriteTheSameProject() {
    QTemporaryDir dir;
    const QString project = dir.filePath("shared.jwdb");
    constexpr int kRuns = 12;
    auto workbench = Project::open(project);  // the workbench's connection, open throughout

    QProcess sweep;
    sweep.setProcessChannelMode(QProcess::MergedChannels);
    sweep.start(kCli, {"sweep", writeSweep(dir, kRuns), "--project", project, "--jobs", "1"});
    QVERIFY(sweep.waitForStarted());

    // While the sweep stores its runs: write experiments one transaction each,
    // and read the simulations the way a refresh of the tree does.
    int written = 0;
    int seenWhileRunning = 0;
    QElapsedTimer clock;
    clock.start();
    while (sweep.state() != QProcess::NotRunning && clock.elapsed() < 300000) {
      ExperimentInfo e;
      e.name = QStringLiteral("written beside the sweep %1").arg(written + 1);
      addExperiment(*workbench, e);  // a BusyError here fails the test
      ++written;
      seenWhileRunning = std::max(seenWhileRunning,
                                  static_cast<int>(listItems(*workbench, ItemKind::Simulation).size()));
      sweep.waitForFinished(50);
    }
    QVERIFY2(sweep.state() == QProcess::NotRunning, "the sweep did not finish in 5 minutes");
    const QByteArray log = sweep.readAll();
    QVERIFY2(sweep.exitStatus() == QProcess::NormalExit && sweep.exitCode() == 0, log.constData());
    QVERIFY2(written >= 5, qPrintable(QString("only %1 writes while the sweep ran").arg(written)));
    // New runs appeared to the open connection while the sweep was still storing them.
    QVERIFY2(seenWhileRunning >= 1 && seenWhileRunning <= kRuns, qPrintable(QString::number(seenWhileRunning)));

    QCOMPARE(scalar(*workbench, "SELECT count(*) FROM experiments"), written);
    QCOMPARE(scalar(*workbench, "SELECT count(*) FROM sweep_runs WHERE status = 'done'"), kRuns);
    QCOMPARE(scalar(*workbench, "SELECT count(*) FROM simulations WHERE status = 'done'"), kRuns);
    // Each done run is whole: its acceleration channel holds samples.
    QCOMPARE(scalar(*workbench, "SELECT count(DISTINCT simulation_id) FROM simulation_channels "
                                "WHERE sample_count > 0"),
             kRuns);
    QSqlQuery q(workbench->db());
    QVERIFY(q.exec("PRAGMA integrity_check") && q.next());
    QCOMPARE(q.value(0).toString(), QString("ok"));
  }

  void writeLockHeldPastTheTimeoutGivesAClearErrorAndLosesNothing() {
    QTemporaryDir dir;
    const QString path = dir.filePath("busy.jwdb");
    auto first = Project::open(path);
    auto second = Project::open(path);
    QSqlQuery hold(first->db());
    QVERIFY(hold.exec("BEGIN IMMEDIATE"));  // another program writing, for longer than the wait

    QElapsedTimer waited;
    waited.start();
    QString message;
    try {
      ExperimentInfo e;
      e.name = QStringLiteral("while busy");
      addExperiment(*second, e);
    } catch (const BusyError& e) {
      message = QString::fromStdString(e.what());
    }
    QVERIFY2(message.contains("busy") && message.contains("nothing was written"), qPrintable(message));
    QVERIFY2(waited.elapsed() >= kBusyTimeoutMs - 200, qPrintable(QString::number(waited.elapsed())));
    QVERIFY(hold.exec("COMMIT"));

    ExperimentInfo e;
    e.name = QStringLiteral("after the lock");
    addExperiment(*second, e);  // the retry goes through
    QCOMPARE(scalar(*first, "SELECT count(*) FROM experiments"), 1);
    QCOMPARE(scalar(*first, "SELECT count(*) FROM experiments WHERE name = 'after the lock'"), 1);
  }
};

QTEST_GUILESS_MAIN(TestTwoWriters)
#include "test_two_writers.moc"
