// jointwear-cli sweep end to end: a local sweep on 2 threads stores every run
// (a failing one as failed with its error) and exports the table; a sweep
// stopped after K runs (and one stopped by a real SIGINT) resumes without
// repeating a run; under mpirun with 2 ranks every run is stored once; a
// worker rank killed (SIGKILL) mid-sweep loses no run and duplicates none: its
// run is handed out exactly once more.
#include <QFile>
#include <QProcess>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>

#include <nlohmann/json.hpp>

#include "db/project.h"
#include "db/sweep_store.h"

using json = nlohmann::json;

namespace {
const QString kCli = QStringLiteral(JW_BIN_DIR "/jointwear-cli");

struct Ran {
  int code = -1;
  QString out, err;
};

QProcessEnvironment env(const QStringList& extra = {}) {
  QProcessEnvironment e = QProcessEnvironment::systemEnvironment();
  e.insert("OMPI_ALLOW_RUN_AS_ROOT", "1");
  e.insert("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
  e.insert("OMPI_MCA_mpi_yield_when_idle", "1");
  for (const QString& kv : extra) e.insert(kv.section('=', 0, 0), kv.section('=', 1));
  return e;
}

Ran run(const QString& program, const QStringList& args, const QStringList& extraEnv = {}, int timeout_ms = 120000) {
  QProcess p;
  p.setProcessEnvironment(env(extraEnv));
  p.start(program, args);
  Ran r;
  if (!p.waitForFinished(timeout_ms)) {
    p.kill();
    p.waitForFinished();
    r.err = "timed out";
    return r;
  }
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromLocal8Bit(p.readAllStandardOutput());
  r.err = QString::fromLocal8Bit(p.readAllStandardError());
  return r;
}

// A quick sweep: Scheme 2, one cycle at 120 r/min without settling, `n` speeds (+ a bad clearance if asked).
QString writeSweep(const QTemporaryDir& dir, int n, bool withBadRun) {
  json speeds = json::array();
  for (int i = 0; i < n; ++i) speeds.push_back(120 + i);
  json params = json::array({{{"name", "rpm"}, {"pointer", "/driver/speed_rpm"}, {"values", speeds}}});
  if (withBadRun) params.push_back({{"name", "clearance"}, {"pointer", "/joints/C/radial_clearance_m"}, {"values", {0.00025, -1.0}}});
  json s{{"format", "jointwear-sweep"}, {"name", "cli test"}, {"study", JW_SOURCE_DIR "/resources/studies/rssp-reference.json"},
         {"scheme", 2}, {"base_patch", {{"solver", {{"settling_cycles", 0}}}}}, {"parameters", params},
         {"outputs", {{"statistics", true}, {"series", true}}}, {"run", {{"cycles", 1}, {"sample_rate_hz", 2000}}}};
  const QString path = dir.filePath("sweep.json");
  QFile f(path);
  f.open(QIODevice::WriteOnly);
  f.write(QByteArray::fromStdString(s.dump(2)));
  return path;
}

int scalar(jw::db::Project& p, const QString& sql) {
  QSqlQuery q(p.db());
  if (!q.exec(sql) || !q.next()) return -1;
  return q.value(0).toInt();
}

QString mpirun() { return QStandardPaths::findExecutable("mpirun"); }

// A jointwear-cli configured with JW_WITH_MPI=OFF (or without an MPI) has no sweep --mpi.
bool cliHasMpi() { return !run(kCli, {"--version"}).out.contains("without MPI"); }

// Every run done, each with exactly one simulation, no stray simulation.
void checkComplete(const QString& project, int n) {
  auto p = jw::db::Project::open(project);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE status = 'done'"), n);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM simulations WHERE status = 'done'"), n);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM simulations"), n);
  QCOMPARE(scalar(*p, "SELECT count(DISTINCT simulation_id) FROM sweep_runs"), n);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM simulation_channels sc JOIN sweep_runs r ON r.simulation_id = sc.simulation_id "
                      "WHERE sc.name = 'accel_x_mps2' AND sc.sample_count > 500"), n);
}
}  // namespace

class TestSweepCli : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void localSweepStoresEveryRunAndTheFailure();
  void stoppedSweepResumesWithoutRepeating();
  void ctrlCStopsCleanly();
  void mpiTwoRanks();
  void mpiKilledWorkerLosesNothingDuplicatesNothing();
};

void TestSweepCli::initTestCase() { QVERIFY2(QFileInfo(kCli).isExecutable(), "build the jointwear-cli target"); }

void TestSweepCli::localSweepStoresEveryRunAndTheFailure() {
  QTemporaryDir dir;
  const QString sweep = writeSweep(dir, 3, true), project = dir.filePath("p.jwdb"), csv = dir.filePath("t.csv");
  const Ran r = run(kCli, {"sweep", sweep, "--project", project, "--jobs", "2", "--csv", csv});
  QVERIFY2(r.code == 3, qPrintable(r.out + r.err));  // 3: finished with failed runs
  QVERIFY2(r.out.contains("3/6 done, 3 failed"), qPrintable(r.out));
  QVERIFY2(r.err.contains("radial_clearance_m"), qPrintable(r.err));
  auto p = jw::db::Project::open(project);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE status = 'failed' AND error LIKE '%radial_clearance_m%'"), 3);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM simulations WHERE status = 'failed'"), 3);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM simulations WHERE status = 'done'"), 3);
  // The table: 6 rows; the rms of a done run is a plausible slider acceleration (~ r w^2 scale).
  const auto t = jw::db::loadSweepTable(*p, 1);
  QCOMPARE(int(t.rows.size()), 6);
  const int rms = t.outputColumn("accel_rms_mps2");
  QVERIFY(rms >= 0);
  for (const auto& row : t.rows) {
    const bool bad = row.parameters[1].get<double>() < 0;
    QCOMPARE(QString::fromStdString(row.status), bad ? QString("failed") : QString("done"));
    if (!bad) QVERIFY2(row.outputs[rms] > 2.0 && row.outputs[rms] < 100.0, qPrintable(QString::number(row.outputs[rms])));
  }
  QFile f(csv);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(f.readAll()).trimmed().split('\n');
  QCOMPARE(lines.size(), 7);
  QVERIFY(lines[0].startsWith("run_index,simulation_id,status,rpm,clearance,accel_max_mps2"));
  // Again: nothing to do (failed runs are not retried without --retry-failed).
  const Ran again = run(kCli, {"sweep", sweep, "--project", project, "--quiet"});
  QVERIFY2(again.out.contains("0 stored by this run"), qPrintable(again.out));
}

void TestSweepCli::stoppedSweepResumesWithoutRepeating() {
  QTemporaryDir dir;
  const QString sweep = writeSweep(dir, 6, false), project = dir.filePath("p.jwdb");
  const Ran first = run(kCli, {"sweep", sweep, "--project", project, "--jobs", "1"}, {"JW_SWEEP_TEST_STOP_AFTER=2"});
  QVERIFY2(first.code == 130, qPrintable(first.out + first.err));
  QVERIFY2(first.out.contains("2/6 done") && first.out.contains("resume"), qPrintable(first.out));
  std::vector<int> firstSims;
  {
    auto p = jw::db::Project::open(project);
    QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE status = 'running'"), 0);  // handed back
    QSqlQuery q(p->db());
    q.exec("SELECT simulation_id FROM sweep_runs WHERE status = 'done' ORDER BY run_index");
    while (q.next()) firstSims.push_back(q.value(0).toInt());
    QCOMPARE(int(firstSims.size()), 2);
  }
  const Ran second = run(kCli, {"sweep", sweep, "--project", project, "--jobs", "2"});
  QVERIFY2(second.code == 0, qPrintable(second.out + second.err));
  QVERIFY2(second.err.contains("resuming, 2 done"), qPrintable(second.err));
  QVERIFY2(second.out.contains("6/6 done, 0 failed, 4 stored by this run"), qPrintable(second.out));
  checkComplete(project, 6);
  auto p = jw::db::Project::open(project);
  QCOMPARE(scalar(*p, "SELECT max(attempts) FROM sweep_runs"), 1);  // nothing ran twice
  QSqlQuery q(p->db());
  q.exec("SELECT simulation_id FROM sweep_runs WHERE status = 'done' ORDER BY run_index LIMIT 2");
  for (int id : firstSims) {
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toInt(), id);  // the first session's results are kept as they were
  }
}

void TestSweepCli::ctrlCStopsCleanly() {
  QTemporaryDir dir;
  // 40 short runs: enough that the interrupt lands while runs remain, even on quiet cores.
  constexpr int kRuns = 40;
  const QString sweep = writeSweep(dir, kRuns, false), project = dir.filePath("p.jwdb");
  QProcess p;
  p.setProcessEnvironment(env());
  p.start(kCli, {"sweep", sweep, "--project", project, "--jobs", "1"});
  QVERIFY(p.waitForStarted());
  QString err;
  QElapsedTimer t;
  t.start();
  while (!err.contains(" 2/40 done") && t.elapsed() < 60000) {
    p.waitForReadyRead(200);
    err += QString::fromLocal8Bit(p.readAllStandardError());
  }
  QVERIFY2(err.contains(" 2/40 done"), qPrintable(err));
  ::kill(static_cast<pid_t>(p.processId()), SIGINT);
  QVERIFY(p.waitForFinished(60000));
  QCOMPARE(p.exitCode(), 130);
  int done = 0;
  {
    auto pr = jw::db::Project::open(project);
    QCOMPARE(scalar(*pr, "SELECT count(*) FROM sweep_runs WHERE status = 'running'"), 0);
    done = scalar(*pr, "SELECT count(*) FROM sweep_runs WHERE status = 'done'");
    QVERIFY(done >= 2 && done < kRuns);
    QCOMPARE(scalar(*pr, "SELECT count(*) FROM simulations"), done);  // the cancelled run left nothing behind
  }
  const Ran again = run(kCli, {"sweep", sweep, "--project", project, "--jobs", "2"});
  QVERIFY2(again.code == 0, qPrintable(again.out + again.err));
  QVERIFY2(again.out.contains(QString("%1 stored by this run").arg(kRuns - done)), qPrintable(again.out));
  checkComplete(project, kRuns);
}

void TestSweepCli::mpiTwoRanks() {
  if (mpirun().isEmpty()) QSKIP("mpirun not installed (openmpi-bin)");
  if (!cliHasMpi()) QSKIP("jointwear-cli built without MPI");
  QTemporaryDir dir;
  const QString sweep = writeSweep(dir, 6, false), project = dir.filePath("p.jwdb");
  const Ran r = run(mpirun(), {"--oversubscribe", "-n", "2", kCli, "sweep", sweep, "--project", project, "--mpi"});
  QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains("6/6 done, 0 failed, 6 stored by this run"), qPrintable(r.out + r.err));
  checkComplete(project, 6);
  auto p = jw::db::Project::open(project);
  QCOMPARE(scalar(*p, "SELECT max(attempts) FROM sweep_runs"), 1);
  QVERIFY(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE worker = 'rank 1'") >= 1);  // the worker rank took part
  QVERIFY(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE worker LIKE 'thread%'") >= 1);  // and rank 0's thread
}

void TestSweepCli::mpiKilledWorkerLosesNothingDuplicatesNothing() {
  if (mpirun().isEmpty()) QSKIP("mpirun not installed (openmpi-bin)");
  if (!cliHasMpi()) QSKIP("jointwear-cli built without MPI");
  QTemporaryDir dir;
  const int n = 12;
  const QString sweep = writeSweep(dir, n, false), project = dir.filePath("p.jwdb");
  // Rank 0 only coordinates; rank 1 (which holds two runs: one computing, one queued) dies when it
  // receives its 3rd run. By then it has finished its 1st, and perhaps its 2nd too (it then asked for a
  // 4th, which rank 0 handed out): rank 2 carries on.
  const Ran r = run(mpirun(), {"--oversubscribe", "--enable-recovery", "-n", "3", kCli, "sweep", sweep, "--project", project,
                               "--mpi", "--jobs", "0", "--heartbeat", "0.3", "--worker-timeout", "3"},
                    {"JW_SWEEP_TEST_KILL_RANK=1", "JW_SWEEP_TEST_KILL_AT_TASK=3"});
  QVERIFY2(r.err.contains("rank 1 silent"), qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains(QString("%1/%1 done, 0 failed").arg(n)), qPrintable(r.out + r.err));
  checkComplete(project, n);
  auto p = jw::db::Project::open(project);
  // Every run rank 1 held when it died was handed out again exactly once, to rank 2, and no other run was
  // handed out twice.
  const int reissued = int(r.err.count("handed out again"));
  QVERIFY2(reissued == 1 || reissued == 2, qPrintable(r.err));
  QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE attempts = 2"), reissued);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE attempts = 1"), n - reissued);
  QCOMPARE(scalar(*p, "SELECT count(*) FROM sweep_runs WHERE attempts = 2 AND worker = 'rank 2'"), reissued);
  // Rank 1 finished its 1st run and perhaps its 2nd; with the runs it lost, it was given 3 (or 4, see above).
  const int finishedByRankOne = scalar(*p, "SELECT count(*) FROM sweep_runs WHERE worker = 'rank 1'");
  QVERIFY2(finishedByRankOne == 1 || finishedByRankOne == 2, qPrintable(QString::number(finishedByRankOne)));
  const int givenToRankOne = finishedByRankOne + reissued;
  QVERIFY2(givenToRankOne == 3 || givenToRankOne == 4, qPrintable(QString::number(givenToRankOne)));
}

QTEST_GUILESS_MAIN(TestSweepCli)
#include "test_sweep_cli.moc"
