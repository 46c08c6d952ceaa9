// The project file under faults:
// - a full disk during a save (RLIMIT_FSIZE in a child process, SIGXFSZ
//   ignored so writes fail with EFBIG): the save throws DbError with a
//   sentence, the previous state (an earlier finished run, sample by sample)
//   is intact, the failed run has no result rows, integrity_check is ok;
// - a file that is not a JointWear project (text, foreign SQLite), a
//   truncated project and a project with a newer schema are refused with a
//   DbError and left byte for byte as they were.
#include <signal.h>
#include <sys/resource.h>

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QFile>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <cstdio>

#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/simulation_store.h"

using namespace jw::db;

namespace {
constexpr int kSamples = 50000;
double value(qint64 sim, int c, int k) { return sim * 10.0 + c + k * 1e-4; }

jw::results::SimulationResult result(qint64 id) {
  jw::results::SimulationResult res;
  for (int c = 0; c < 3; ++c) {
    jw::results::Channel ch{"ch" + std::to_string(c), "m/s^2", 5000.0, 0.0, std::vector<double>(kSamples)};
    for (int k = 0; k < kSamples; ++k) ch.values[k] = value(id, c, k);
    res.channels.push_back(std::move(ch));
  }
  return res;
}

qint64 queue(Project& p) {
  SimulationRequest r;
  r.scheme_key = "2";
  r.name = "fault";
  r.study_json = "{}";
  return queueSimulation(p, r);
}

// Child: saves simulation `id` with every file limited to `limit` bytes.
// Exit 3 with the message on stdout if DbError, 0 if the save succeeded.
int fullDiskWriter(const QString& path, qint64 id, long limit) {
  signal(SIGXFSZ, SIG_IGN);
  auto p = Project::open(path);
  rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
  setrlimit(RLIMIT_FSIZE, &rl);
  try {
    setSimulationStatus(*p, id, SimulationStatus::Running);
    saveFinishedSimulation(*p, id, result(id));
  } catch (const DbError& e) {
    std::printf("%s\n", e.what());
    std::fflush(stdout);
    return 3;
  }
  return 0;
}

QByteArray digest(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}

void expectRefusedUnchanged(const QString& path, const char* what) {
  const QByteArray before = digest(path);
  QVERIFY(!before.isEmpty());
  bool refused = false;
  QString message;
  try {
    auto p = Project::open(path);
  } catch (const DbError& e) {
    refused = true;
    message = e.what();
  }
  QVERIFY2(refused, what);
  QVERIFY2(message.size() > 10, qPrintable(message));
  QCOMPARE(digest(path), before);
  qInfo("%s: refused (%s)", what, qPrintable(message));
}
}  // namespace

class TestFaultsProject : public QObject {
  Q_OBJECT
 private slots:
  void fullDiskDuringSaveKeepsPreviousState() {
    QTemporaryDir dir;
    const QString path = dir.filePath("full.jwdb");
    createDefaultProject(path);
    qint64 first = 0;
    {
      auto p = Project::open(path);
      first = queue(*p);
      setSimulationStatus(*p, first, SimulationStatus::Running);
      saveFinishedSimulation(*p, first, result(first));
    }
    const int trials = 10;
    int failures = 0;
    for (int t = 0; t < trials; ++t) {
      qint64 id = 0;
      {
        auto p = Project::open(path);
        id = queue(*p);
      }
      // Room for a fraction of the run's 1.2 MB of samples in the WAL (a new file).
      const long limit = 4096L + 60000L * t;
      QProcess child;
      child.start(QCoreApplication::applicationFilePath(),
                  {"--full-disk-writer", path, QString::number(id), QString::number(limit)});
      QVERIFY(child.waitForFinished(60000));
      const QString msg = QString::fromLocal8Bit(child.readAllStandardOutput()).trimmed();
      bool ok = child.exitStatus() == QProcess::NormalExit && child.exitCode() == 3 && msg.contains("disk");
      auto p = Project::open(path);
      QSqlQuery q(p->db());
      ok = ok && q.exec("PRAGMA integrity_check") && q.next() && q.value(0).toString() == "ok";
      const auto info = loadSimulation(*p, id);
      ok = ok && info.status != "done" && loadSimulationChannels(*p, id).empty();
      const auto old = loadSimulationChannels(*p, first);
      ok = ok && loadSimulation(*p, first).status == "done" && old.size() == 3;
      for (int c = 0; ok && c < 3; ++c)
        for (int k = 0; ok && k < kSamples; ++k) ok = old[c].values[k] == value(first, c, k);
      if (!ok) {
        ++failures;
        qWarning("trial %d (limit %ld): exit %d, status %s, message '%s'", t, limit, child.exitCode(),
                 qPrintable(info.status), qPrintable(msg));
      } else if (t == 0) {
        qInfo("full disk: '%s'", qPrintable(msg));
      }
    }
    qInfo("full disk during a save: %d trials, %d failures", trials, failures);
    QCOMPARE(failures, 0);
  }

  void foreignTruncatedAndNewerFilesAreRefusedUnmodified() {
    QTemporaryDir dir;
    const QString text = dir.filePath("notes.jwdb");
    {
      QFile f(text);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("these are my notes, not a project\n");
    }
    expectRefusedUnchanged(text, "text file");

    const QString foreign = dir.filePath("foreign.jwdb");
    {
      auto db = QSqlDatabase::addDatabase("QSQLITE", "foreign");
      db.setDatabaseName(foreign);
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(q.exec("CREATE TABLE accounts (id INTEGER PRIMARY KEY, owner TEXT)"));
      QVERIFY(q.exec("INSERT INTO accounts (owner) VALUES ('someone')"));
      db.close();
    }
    QSqlDatabase::removeDatabase("foreign");
    expectRefusedUnchanged(foreign, "foreign SQLite database");

    const QString good = dir.filePath("good.jwdb");
    createDefaultProject(good);
    QByteArray bytes;
    {
      QFile f(good);
      QVERIFY(f.open(QIODevice::ReadOnly));
      bytes = f.readAll();
    }
    QVERIFY(bytes.size() > 8192);
    for (const double fraction : {0.5, 0.1}) {
      const QString cut = dir.filePath(QString("truncated-%1.jwdb").arg(fraction));
      QFile f(cut);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(bytes.left(static_cast<int>(bytes.size() * fraction)));
      f.close();
      expectRefusedUnchanged(cut, "truncated project");
    }

    const QString newer = dir.filePath("newer.jwdb");
    QVERIFY(QFile::copy(good, newer));
    {
      auto db = QSqlDatabase::addDatabase("QSQLITE", "newer");
      db.setDatabaseName(newer);
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(q.exec(QString("PRAGMA user_version = %1").arg(Project::latestSchemaVersion() + 1)));
      QVERIFY(q.exec("PRAGMA journal_mode = DELETE"));
      db.close();
    }
    QSqlDatabase::removeDatabase("newer");
    expectRefusedUnchanged(newer, "newer schema");
  }
};

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  if (argc == 5 && QByteArray(argv[1]) == "--full-disk-writer")
    return fullDiskWriter(QString::fromLocal8Bit(argv[2]), QByteArray(argv[3]).toLongLong(), QByteArray(argv[4]).toLong());
  TestFaultsProject t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_faults_project.moc"
