// The complete default project (createDemoProject, as `jointwear-cli
// demo-project` writes it): schemes 0-3 simulated, three synthetic demo
// experiments of three trials each, named and noted as synthetic, and one
// stored comparison per experiment against its scheme's simulation. The stored
// samples are checked against an independent regeneration of the synthetic rig
// from the reference study resource, parsed from the CSV text.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

#include "core/analysis/synthetic_rig.h"
#include "core/io/rig_recording.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/demo_experiment.h"
#include "db/project_items.h"

using namespace jw::db;

class TestDemoProject : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString path_;
  DemoProject demo_;
  double seconds_ = 0.0;

 private slots:
  void initTestCase() {
    path_ = tmp_.filePath("demo.jwdb");
    QElapsedTimer t;
    t.start();
    demo_ = createDemoProject(path_);
    seconds_ = t.elapsed() / 1000.0;
    // Reported, not asserted: speed is for benchmarks (a timed test fails on a loaded or sanitizer build).
    qInfo() << "createDemoProject took" << seconds_ << "s";
  }

  void simulationsDone() {
    auto p = Project::open(path_);
    QCOMPARE(demo_.simulation_ids.size(), std::size_t(4));
    for (qint64 id : demo_.simulation_ids) QCOMPARE(loadSimulation(*p, id).status, QString("done"));
  }

  void threeSyntheticExperimentsOfThreeTrials() {
    auto p = Project::open(path_);
    const auto exps = listItems(*p, ItemKind::Experiment);
    QCOMPARE(exps.size(), std::size_t(3));
    for (int k = 0; k < 3; ++k) {
      const ExperimentInfo e = loadExperiment(*p, exps[k].id);
      QCOMPARE(e.scheme, QString::number(k + 1));
      QCOMPARE(e.name, QString("Synthetic rig, scheme %1 (demo)").arg(k + 1));
      QVERIFY2(e.name.contains("Synthetic"), qPrintable(e.name));
      QVERIFY2(e.notes.startsWith("SYNTHETIC") && e.notes.contains("not a rig measurement"), qPrintable(e.notes));
      QVERIFY2(e.rig.contains("SYNTHETIC"), qPrintable(e.rig));
      const QJsonObject md = QJsonDocument::fromJson(e.metadata_json).object();
      QVERIFY2(md.value("data_source").toString().startsWith("synthetic"), e.metadata_json.constData());
      QCOMPARE(listTrials(*p, e.id).size(), std::size_t(3));
    }
  }

  void samplesEqualAnIndependentRegeneration() {
    // The reference study from the source tree, not the copy compiled into jw_db.
    std::ifstream in(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto doc = jw::study::parseStudyJson(text, "rssp-reference.json");
    auto p = Project::open(path_);
    const auto exps = listItems(*p, ItemKind::Experiment);
    for (int k = 0; k < 3; ++k) {
      jw::analysis::SyntheticRigOptions o;  // written out here, not taken from demoRigOptions
      o.scheme = k + 1;
      o.effects = {{"driver", {{"type", "speed_harmonics_of_angle"},
                               {"harmonics", nlohmann::json::array({{{"order", 2}, {"relative_amplitude", 0.06},
                                                                     {"phase_deg", 40.0}}})}}}};
      o.trials = 3;
      o.cycles = 4;
      o.noise_mps2 = 0.05;
      o.seed = 100u + 10u * static_cast<unsigned>(k + 1);
      const auto files = jw::analysis::makeSyntheticRig(doc, o);
      const auto trials = listTrials(*p, exps[k].id);
      QCOMPARE(trials.size(), files.size());
      for (std::size_t t = 0; t < files.size(); ++t) {
        const auto rec = jw::io::parseRigCsv(files[t].csv, files[t].name);
        const auto* expected = rec.trials.front().find("accel_x_mps2");
        QVERIFY(expected);
        const auto stored = loadTrialChannels(*p, trials[t].id);
        const jw::results::Channel* got = nullptr;
        for (const auto& c : stored)
          if (c.name == "accel_x_mps2") got = &c;
        QVERIFY(got);
        QCOMPARE(got->values.size(), expected->values.size());
        QVERIFY(got->values.size() > 1000);
        for (std::size_t i = 0; i < got->values.size(); ++i)
          if (got->values[i] != expected->values[i])
            QFAIL(qPrintable(QString("scheme %1 trial %2 sample %3: %4 != %5")
                                 .arg(k + 1).arg(t + 1).arg(i).arg(got->values[i]).arg(expected->values[i])));
      }
    }
  }

  void comparisonsReferenceExperimentAndSimulations() {
    auto p = Project::open(path_);
    QCOMPARE(demo_.comparison_ids.size(), std::size_t(3));
    for (int k = 0; k < 3; ++k) {
      const qint64 c = demo_.comparison_ids[k];
      QSqlQuery q(p->db());
      q.prepare("SELECT experiment_id, statistics_json, name FROM comparisons WHERE id = ?");
      q.addBindValue(c);
      QVERIFY(q.exec() && q.next());
      QCOMPARE(q.value(0).toLongLong(), demo_.experiment_ids[k]);
      QVERIFY(q.value(2).toString().contains("Synthetic"));
      const auto sims = comparisonSimulations(*p, c);
      QCOMPARE(sims.size(), std::size_t(2));
      QStringList schemes;
      for (qint64 s : sims) schemes << loadSimulation(*p, s).scheme_key;
      QVERIFY(schemes.contains("0"));
      QVERIFY(schemes.contains(QString::number(k + 1)));
      const QJsonObject st = QJsonDocument::fromJson(q.value(1).toString().toUtf8()).object();
      const QJsonArray rows = st.value("rows").toArray();
      QCOMPARE(rows.size(), 3);  // the experiment, scheme 0, scheme k
      QCOMPARE(rows[0].toObject().value("source").toString(), QString("experiment %1").arg(demo_.experiment_ids[k]));
      // The experiment's RMS acceleration is that of the slider over a cycle (about 1.5 m/s^2 at 60 r/min,
      // the ideal-joint value 1.4966 of the reference platform plus ripple and noise).
      const double rms = rows[0].toObject().value("rms_mps2").toDouble();
      QVERIFY2(rms > 1.2 && rms < 3.0, qPrintable(QString::number(rms)));
      QVERIFY(!st.value("table_text").toString().isEmpty());
      QVERIFY(st.value("view").isObject());
    }
  }
};

QTEST_GUILESS_MAIN(TestDemoProject)
#include "test_demo_project.moc"
