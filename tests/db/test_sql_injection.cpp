// Every SQL statement binds its values: rig CSVs whose file names and metadata
// hold quotes, semicolons, comment markers and whole SQL statements are
// imported and listed back byte for byte, and the schema is unchanged.
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include "db/measured_import.h"
#include "db/project.h"
#include "db/project_items.h"

using namespace jw::db;

namespace {
const QStringList kEvil = {
    "O'Brien's rig",
    "x'); DROP TABLE experiments; --",
    "\"; DELETE FROM trials; SELECT \"",
    "1 OR 1=1",
    "a';PRAGMA writable_schema=1;--",
    "%_\\' ; /* */ `back` $1 ?1 :name @x",
};

QStringList tableNames(Project& p) {
  QSqlQuery q(p.db());
  q.exec("SELECT name FROM sqlite_master WHERE type IN ('table','index','trigger','view') ORDER BY name");
  QStringList out;
  while (q.next()) out << q.value(0).toString();
  return out;
}
bool jsonHolds(const QJsonValue& v, const QString& s) {
  if (v.isString()) return v.toString() == s;
  if (v.isArray()) {
    for (const auto& x : v.toArray())
      if (jsonHolds(x, s)) return true;
  }
  if (v.isObject()) {
    for (const auto& x : v.toObject())
      if (jsonHolds(x, s)) return true;
  }
  return false;
}
bool jsonHolds(const QJsonDocument& d, const QString& s) {
  return d.isObject() ? jsonHolds(QJsonValue(d.object()), s) : jsonHolds(QJsonValue(d.array()), s);
}
}  // namespace

class TestSqlInjection : public QObject {
  Q_OBJECT
 private slots:
  void hostileNamesAndMetadataRoundTrip() {
    QTemporaryDir dir;
    auto p = Project::open(dir.filePath("inj.jwdb"));
    const QStringList before = tableNames(*p);
    int n = 0;
    for (const QString& evil : kEvil) {
      ++n;
      // File names may not hold '/': the rest of the string goes in as is.
      QString fname = QString(evil).replace('/', '_') + QString(" %1.csv").arg(n);
      const QString path = QDir(dir.path()).filePath(fname);
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      const QString text = "# rig: " + evil + "\n# scheme: " + evil + "\n# operator: " + evil + "\n# note: " + evil +
                           "\ntime_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,36,2\n0.2,72,3\n";
      f.write(text.toUtf8());
      f.close();
      ImportOptions opts;
      opts.experiment_name = evil;
      const auto rep = importMeasuredFiles(*p, {path}, opts);
      QCOMPARE(rep.experiment_ids.size(), std::size_t(1));
      const auto e = loadExperiment(*p, rep.experiment_ids[0]);
      QCOMPARE(e.name, evil);
      QCOMPARE(e.rig, evil);
      QCOMPARE(e.scheme, evil);
      QCOMPARE(e.operator_name, evil);
      QVERIFY2(jsonHolds(QJsonDocument::fromJson(e.metadata_json), evil), e.metadata_json.constData());
      const auto trials = listTrials(*p, rep.experiment_ids[0]);
      QCOMPARE(trials.size(), std::size_t(1));
      QVERIFY2(trials[0].source_file.endsWith(fname), qPrintable(trials[0].source_file));
      QCOMPARE(loadTrialChannels(*p, trials[0].id).at(0).values.size(), std::size_t(3));
    }
    // Every experiment is listed with its own name, and nothing was dropped.
    const auto items = listItems(*p, ItemKind::Experiment);
    QCOMPARE(items.size(), std::size_t(kEvil.size()));
    for (int i = 0; i < kEvil.size(); ++i) QCOMPARE(items[i].name, kEvil[i]);
    QCOMPARE(tableNames(*p), before);
    QSqlQuery q(p->db());
    QVERIFY(q.exec("PRAGMA integrity_check") && q.next());
    QCOMPARE(q.value(0).toString(), QString("ok"));
    QVERIFY(q.exec("SELECT count(*) FROM trials") && q.next());
    QCOMPARE(q.value(0).toInt(), kEvil.size());
  }
};

QTEST_GUILESS_MAIN(TestSqlInjection)
#include "test_sql_injection.moc"
