// A finished-simulation write is atomic under SIGKILL: this binary re-executes
// itself as a writer that loops queue -> running -> saveFinishedSimulation,
// is killed at random moments, and after each kill the project must pass
// PRAGMA integrity_check and every simulation must be complete ("done" with
// all its samples, checked value by value) or have no result rows at all, and
// every simulation done before a kill must still be done after it (no
// committed run lost).
// JW_CRASH_ROUNDS sets the number of kills (default 12; scripts/ci-faults.sh
// runs 200), JW_CRASH_SEED the seed of the kill times.
#include <QCoreApplication>
#include <QProcess>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <QSet>

#include <random>

#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/simulation_store.h"

using namespace jw::db;

namespace {
constexpr int kChannels = 4;
constexpr int kSamples = 40000;
constexpr int kWearRows = 30, kWearCols = 60;

// The value every sample must have: a function of simulation, channel and index.
double expected(qint64 sim, int channel, int k) { return static_cast<double>(sim) * 1000.0 + channel * 100.0 + k * 1e-3; }

int writerLoop(const QString& path) {
  auto p = Project::open(path);
  for (;;) {
    SimulationRequest r;
    r.scheme_key = "2";
    r.name = "crash-test";
    r.study_json = "{}";
    const qint64 id = queueSimulation(*p, r);
    setSimulationStatus(*p, id, SimulationStatus::Running);
    jw::results::SimulationResult res;
    for (int c = 0; c < kChannels; ++c) {
      jw::results::Channel ch{"ch" + std::to_string(c), "m/s^2", 5000.0, 0.0, std::vector<double>(kSamples)};
      for (int k = 0; k < kSamples; ++k) ch.values[k] = expected(id, c, k);
      res.channels.push_back(std::move(ch));
    }
    res.wear_maps.push_back({"socket", "socket", kWearRows, kWearCols, std::vector<double>(kWearRows * kWearCols, 1e-9 * id)});
    saveFinishedSimulation(*p, id, res);
  }
}
}  // namespace

class TestCrashWrite : public QObject {
  Q_OBJECT
 private slots:
  void killedWriterLeavesEachSimulationWholeOrAbsent() {
    QTemporaryDir dir;
    const QString path = dir.filePath("crash.jwdb");
    createDefaultProject(path);
    const int rounds = qEnvironmentVariableIsSet("JW_CRASH_ROUNDS") ? qEnvironmentVariableIntValue("JW_CRASH_ROUNDS") : 12;
    QVERIFY(rounds > 0);
    std::mt19937 rng(qEnvironmentVariableIsSet("JW_CRASH_SEED") ? qEnvironmentVariableIntValue("JW_CRASH_SEED") : 12345);
    std::uniform_int_distribution<int> delay_ms(150, 600);
    int done_total = 0, unfinished_total = 0;
    qint64 checked_up_to = 0;  // samples of older simulations were compared in earlier rounds
    QSet<qint64> committed;    // done after an earlier kill: must stay done
    QSet<qint64> ever_done;
    for (int round = 0; round < rounds; ++round) {
      QProcess writer;
      writer.start(QCoreApplication::applicationFilePath(), {"--crash-writer", path});
      QVERIFY(writer.waitForStarted());
      QTest::qWait(delay_ms(rng));
      QCOMPARE(writer.state(), QProcess::Running);  // it must still be writing when killed
      writer.kill();                                 // SIGKILL
      QVERIFY(writer.waitForFinished());

      auto p = Project::open(path);
      QSqlQuery q(p->db());
      QVERIFY(q.exec("PRAGMA integrity_check") && q.next());
      QCOMPARE(q.value(0).toString(), QString("ok"));
      QVERIFY(q.exec("PRAGMA foreign_key_check"));
      QVERIFY(!q.next());
      int done = 0, unfinished = 0;
      // Every simulation, old or new: done <=> all result rows, each blob whole.
      QVERIFY(q.exec(QString("SELECT count(*) FROM simulations s WHERE (s.status = 'done') != ("
                             "(SELECT count(*) FROM simulation_channels c WHERE c.simulation_id = s.id "
                             "AND c.sample_count = %1 AND length(c.samples) = %2) = %3 AND "
                             "(SELECT count(*) FROM wear_maps w WHERE w.simulation_id = s.id) = 1) "
                             "OR (s.status != 'done' AND EXISTS (SELECT 1 FROM simulation_channels c "
                             "WHERE c.simulation_id = s.id))")
                         .arg(kSamples).arg(kSamples * 8).arg(kChannels)) && q.next());
      QCOMPARE(q.value(0).toInt(), 0);
      QSet<qint64> now_done;
      QVERIFY(q.exec("SELECT id FROM simulations WHERE status = 'done'"));
      while (q.next()) now_done.insert(q.value(0).toLongLong());
      for (qint64 id : committed)
        QVERIFY2(now_done.contains(id), qPrintable(QString("simulation %1 was done before kill %2, lost after it")
                                                        .arg(id).arg(round + 1)));
      for (qint64 id : now_done) ever_done.insert(id);
      done = static_cast<int>(ever_done.size());
      for (const auto& item : listItems(*p, ItemKind::Simulation)) {
        if (item.id <= checked_up_to) continue;  // compared sample by sample in an earlier round
        const auto info = loadSimulation(*p, item.id);
        const auto channels = loadSimulationChannels(*p, item.id);
        const auto wear = loadWearMaps(*p, item.id);
        if (info.status == "done") {
          QCOMPARE(channels.size(), std::size_t(kChannels));
          for (int c = 0; c < kChannels; ++c) {
            QCOMPARE(channels[c].values.size(), std::size_t(kSamples));
            for (int k = 0; k < kSamples; ++k)
              if (channels[c].values[k] != expected(item.id, c, k)) QFAIL("a sample of a done simulation differs");
          }
          QCOMPARE(wear.size(), std::size_t(1));
          QCOMPARE(wear[0].depth_m.size(), std::size_t(kWearRows * kWearCols));
          QCOMPARE(wear[0].depth_m.back(), 1e-9 * item.id);
        } else {
          QVERIFY2(info.status == "queued" || info.status == "running", qPrintable(info.status));
          QVERIFY(channels.empty());
          QVERIFY(wear.empty());
        }
      }
      QVERIFY(q.exec("SELECT count(*) FROM simulations WHERE status != 'done'") && q.next());
      unfinished = q.value(0).toInt();
      done_total = done;
      if (!listItems(*p, ItemKind::Simulation).empty()) checked_up_to = listItems(*p, ItemKind::Simulation).back().id;
      unfinished_total += unfinished;
      // Keep the file small (integrity_check reads all of it each round): all
      // but the three newest done simulations go; those must survive the next kill.
      QVERIFY(q.exec("DELETE FROM simulations WHERE id NOT IN "
                     "(SELECT id FROM simulations WHERE status = 'done' ORDER BY id DESC LIMIT 3)"));
      committed.clear();
      QVERIFY(q.exec("SELECT id FROM simulations"));
      while (q.next()) committed.insert(q.value(0).toLongLong());
    }
    qInfo("after %d kills: %d simulations done and whole, %d left unfinished by a kill (queued/running, no result "
          "rows); "
          "0 corrupt files, 0 lost or partial runs",
          rounds, done_total, unfinished_total);
    QVERIFY(done_total > 0);
  }
};

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  if (argc == 3 && QByteArray(argv[1]) == "--crash-writer") return writerLoop(QString::fromLocal8Bit(argv[2]));
  TestCrashWrite t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_crash_write.moc"
