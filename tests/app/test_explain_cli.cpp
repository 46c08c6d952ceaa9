// jointwear-cli explain end to end: three synthetic Scheme 0 trials (the engine
// with an undeclared drive speed ripple, sensor noise; core/analysis/synthetic_rig)
// written as rig CSV files, explained by the CLI; the JSON report has the
// documented keys, finds the ripple with its true parameters and brings the
// error down to the noise floor. Set JW_EXPLAIN_CLI_DIR to keep the files there.
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

#include <nlohmann/json.hpp>

#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlQuery>

#include "core/analysis/synthetic_rig.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/measured_import.h"

using json = nlohmann::json;

namespace {
const QString kCli = QStringLiteral(JW_BIN_DIR "/jointwear-cli");
const QString kStudy = QStringLiteral(JW_SOURCE_DIR "/resources/studies/rssp-reference.json");
}  // namespace

class TestExplainCli : public QObject {
  Q_OBJECT
 private slots:
  void explainsSyntheticTrials() {
    QVERIFY2(QFile::exists(kCli), qPrintable(kCli + " not built"));
    QTemporaryDir tmp;
    QString dirPath = tmp.path();
    if (qEnvironmentVariableIsSet("JW_EXPLAIN_CLI_DIR")) {
      dirPath = qEnvironmentVariable("JW_EXPLAIN_CLI_DIR");
      QDir().mkpath(dirPath);
    }
    std::ifstream in(kStudy.toStdString());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const json doc = jw::study::parseStudyJson(text, "rssp-reference.json");
    jw::analysis::SyntheticRigOptions o;
    o.scheme = 0;
    o.trials = 3;
    o.cycles = 4;
    o.noise_mps2 = 0.05;
    o.seed = 5;
    o.effects = {{"driver", {{"type", "speed_harmonics_of_angle"},
                             {"harmonics", json::array({{{"order", 2}, {"relative_amplitude", 0.03}, {"phase_deg", 40.0}}})}}}};
    QStringList args{"explain", kStudy, "--scheme", "0"};
    int k = 0;
    for (const auto& f : jw::analysis::makeSyntheticRig(doc, o)) {
      const QString path = dirPath + QString("/T%1.csv").arg(++k);
      std::ofstream(path.toStdString()) << f.csv;
      args << path;
    }
    const QString out = dirPath + "/out.json";
    args << "--json" << out;
    QProcess p;
    QElapsedTimer timer;
    timer.start();
    p.start(kCli, args);
    QVERIFY(p.waitForFinished(300000));
    const double wall = timer.elapsed() / 1000.0;
    const QString stdoutText = QString::fromLocal8Bit(p.readAllStandardOutput());
    qInfo().noquote() << stdoutText.right(1500) << "\nexplain CLI wall time" << wall << "s";
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QVERIFY2(p.exitCode() == 0, qPrintable(QString::fromLocal8Bit(p.readAllStandardError())));

    std::ifstream js(out.toStdString());
    QVERIFY(js.good());
    const json r = json::parse(js);
    for (const char* key : {"rms_before_mps2", "rms_after_mps2", "noise_floor_mps2"}) {
      QVERIFY2(r.contains(key) && r[key].is_number(), key);
    }
    for (const char* key : {"effects", "unexplained", "candidates"}) QVERIFY2(r.contains(key) && r[key].is_array(), key);
    for (const auto& e : r["effects"])
      QVERIFY(e.contains("id") && e["id"].is_string() && e.contains("parameters") && e["parameters"].is_object() &&
              e.contains("explained_fraction") && e["explained_fraction"].is_number());
    for (const auto& u : r["unexplained"])
      QVERIFY(u.contains("description") && u["description"].is_string() && u.contains("frequency_hz") &&
              u["frequency_hz"].is_number() && u.contains("amplitude_mps2") && u["amplitude_mps2"].is_number());
    QVERIFY(!r["candidates"].empty());
    for (const auto& c : r["candidates"]) QVERIFY(c.contains("id") && c["id"].is_string() && c.contains("score") && c["score"].is_number());

    // the content: the ripple, with its true parameters (10 % amplitude, 5 deg phase), error at the noise floor
    QCOMPARE(r["effects"].size(), std::size_t(1));
    const json& e = r["effects"][0];
    QCOMPARE(QString::fromStdString(e["id"].get<std::string>()), QString("drive_speed_ripple"));
    QCOMPARE(e["parameters"]["order"].get<int>(), 2);
    QVERIFY(std::abs(e["parameters"]["relative_amplitude"].get<double>() - 0.03) < 0.003);
    QVERIFY(std::abs(e["parameters"]["phase_deg"].get<double>() - 40.0) < 5.0);
    QVERIFY(r["rms_after_mps2"].get<double>() < 1.3 * r["noise_floor_mps2"].get<double>());
    QVERIFY(r["rms_before_mps2"].get<double>() > r["rms_after_mps2"].get<double>());
  }

  // explain --project P --comparison ID without STUDY/TRIAL: the comparison's
  // simulation gives the study and scheme, its experiment the trials; the report
  // lands in statistics_json["loop_closure"] with the other keys kept.
  void explainsAStoredComparisonAndStoresTheReport() {
    QTemporaryDir tmp;
    const QString project = tmp.filePath("p.jwdb");
    qint64 comparison = 0;
    {
      const qint64 study = jw::db::createDefaultProject(project);
      auto p = jw::db::Project::open(project);
      const qint64 sim = jw::db::queueScheme(*p, study, "0");
      QVERIFY(jw::db::executeSimulation(*p, sim).status == jw::db::SimulationStatus::Done);
      std::ifstream in(kStudy.toStdString());
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      jw::analysis::SyntheticRigOptions o;
      o.scheme = 0;
      o.seed = 21;
      o.effects = {{"driver", {{"type", "speed_harmonics_of_angle"},
                               {"harmonics", json::array({{{"order", 3}, {"relative_amplitude", 0.04}, {"phase_deg", -30.0}}})}}}};
      QStringList files;
      for (const auto& f : jw::analysis::makeSyntheticRig(jw::study::parseStudyJson(text, "ref"), o)) {
        files << tmp.filePath(QString::fromStdString(f.name));
        std::ofstream(files.back().toStdString()) << f.csv;
      }
      const auto imp = jw::db::importMeasuredFiles(*p, files);
      QCOMPARE(imp.experiment_ids.size(), std::size_t(1));
      comparison = jw::db::addComparison(*p, "c", imp.experiment_ids[0], {sim}, R"({"rows":[],"marker":7})");
    }
    QProcess bad;
    bad.start(kCli, {"explain", "--project", project, "--comparison", "999", "--quiet"});
    QVERIFY(bad.waitForFinished(60000));
    QVERIFY(bad.exitCode() != 0);
    QVERIFY2(QString::fromLocal8Bit(bad.readAllStandardError()).contains("no comparison 999"), "error names the comparison");

    QProcess p;
    p.start(kCli, {"explain", "--project", project, "--comparison", QString::number(comparison), "--quiet"});
    QVERIFY(p.waitForFinished(300000));
    const QString out = QString::fromLocal8Bit(p.readAllStandardOutput());
    qInfo().noquote() << out.right(1200);
    QVERIFY2(p.exitCode() == 0, qPrintable(QString::fromLocal8Bit(p.readAllStandardError())));
    QVERIFY(out.contains(QString("stored in comparison %1").arg(comparison)));

    auto db = jw::db::Project::open(project);
    const QJsonObject st = QJsonDocument::fromJson(jw::db::loadComparison(*db, comparison).statistics_json).object();
    QCOMPARE(st.value("marker").toInt(), 7);  // the other keys kept
    QVERIFY(st.value("rows").isArray());
    const json lc = json::parse(QJsonDocument(st.value("loop_closure").toObject()).toJson().toStdString());
    QCOMPARE(lc["input"]["comparison_id"].get<qint64>(), comparison);
    QCOMPARE(QString::fromStdString(lc["input"]["scheme"].get<std::string>()), QString("0"));
    QCOMPARE(lc["effects"].size(), std::size_t(1));
    QCOMPARE(QString::fromStdString(lc["effects"][0]["id"].get<std::string>()), QString("drive_speed_ripple"));
    QCOMPARE(lc["effects"][0]["parameters"]["order"].get<int>(), 3);
    QVERIFY(std::abs(lc["effects"][0]["parameters"]["relative_amplitude"].get<double>() - 0.04) < 0.004);
    QVERIFY(lc["rms_after_mps2"].get<double>() < 1.3 * lc["noise_floor_mps2"].get<double>());
  }
};

QTEST_GUILESS_MAIN(TestExplainCli)
#include "test_explain_cli.moc"
