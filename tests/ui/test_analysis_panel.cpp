// The "Loop closure" tab (ui/analysis_panel): a small project with a synthetic
// Scheme 0 experiment (the engine with an undeclared 2nd-order drive speed
// ripple of 3 %, sensor noise; the fast case) and a stored comparison against
// the Scheme 0 simulation. Explain residual runs on a worker; the tables show
// the injected effect with its true parameters, and the numbers shown are the
// report's (read back from the database, formatted independently); the report
// is stored in the comparison. Cancel stops within a second and stores nothing.
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>

#include "core/analysis/synthetic_rig.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/measured_import.h"
#include "ui/analysis_panel.h"
#include "ui/comparison_data.h"

using namespace jw;

class TestAnalysisPanel : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString path_;
  qint64 experiment_ = 0, sim_ = 0, comparisonA_ = 0, comparisonB_ = 0;

  bool waitFinished(ui::AnalysisPanel& p, int ms) {
    QElapsedTimer t;
    t.start();
    while (p.isRunning() && t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
    return !p.isRunning();
  }
  QJsonObject storedLoopClosure(qint64 c) {
    auto p = db::Project::open(path_);
    return QJsonDocument::fromJson(db::loadComparison(*p, c).statistics_json).object().value("loop_closure").toObject();
  }

 private slots:
  void initTestCase() {
    QDir().mkpath("screenshots");
    path_ = tmp_.filePath("panel.jwdb");
    const qint64 study = db::createDefaultProject(path_);
    auto p = db::Project::open(path_);
    sim_ = db::queueScheme(*p, study, "0");
    QVERIFY(db::executeSimulation(*p, sim_).status == db::SimulationStatus::Done);
    std::ifstream in(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    analysis::SyntheticRigOptions o;
    o.scheme = 0;
    o.seed = 31;
    o.effects = {{"driver", {{"type", "speed_harmonics_of_angle"},
                             {"harmonics", nlohmann::json::array({{{"order", 2}, {"relative_amplitude", 0.03},
                                                                   {"phase_deg", 40.0}}})}}}};
    QStringList files;
    for (const auto& f : analysis::makeSyntheticRig(study::parseStudyJson(text, "ref"), o)) {
      files << tmp_.filePath(QString::fromStdString(f.name));
      std::ofstream(files.back().toStdString()) << f.csv;
    }
    const auto imp = db::importMeasuredFiles(*p, files);
    QCOMPARE(imp.experiment_ids.size(), std::size_t(1));
    experiment_ = imp.experiment_ids[0];
    comparisonA_ = db::addComparison(*p, "A", experiment_, {sim_}, R"({"rows":[],"marker":"kept"})");
    comparisonB_ = db::addComparison(*p, "B", experiment_, {sim_}, "{}");
  }

  void cancelStopsWithinASecondAndStoresNothing() {
    ui::AnalysisPanel panel;
    auto proj = db::Project::open(path_);
    panel.setData(ui::buildComparison(*proj, {experiment_, {sim_}}));
    panel.setComparison(path_, comparisonB_);
    QCOMPARE(panel.simulationBox()->currentData().toLongLong(), sim_);
    QVERIFY(panel.explainButton()->isEnabled());
    QSignalSpy lines(&panel, &ui::AnalysisPanel::progressLine);
    QSignalSpy done(&panel, &ui::AnalysisPanel::finished);
    QTest::mouseClick(panel.explainButton(), Qt::LeftButton);
    QVERIFY(panel.isRunning());
    QVERIFY(panel.cancelButton()->isEnabled());
    // Cancel once the analysis is re-simulating (a few progress lines in).
    QTRY_VERIFY_WITH_TIMEOUT(lines.count() >= 3, 60000);
    QElapsedTimer t;
    t.start();
    QTest::mouseClick(panel.cancelButton(), Qt::LeftButton);
    QVERIFY(waitFinished(panel, 10000));
    const double s = t.elapsed() / 1000.0;
    qInfo() << "cancel took" << s << "s after" << lines.count() << "progress lines";
    QVERIFY2(s < 1.0, qPrintable(QString::number(s)));
    QCOMPARE(done.count(), 1);
    QCOMPARE(done.first().at(0).toBool(), false);
    QVERIFY2(panel.statusLabel()->text().contains("Cancelled"), qPrintable(panel.statusLabel()->text()));
    QVERIFY(panel.reportJson().isEmpty());
    QVERIFY(storedLoopClosure(comparisonB_).isEmpty());
    QVERIFY(panel.explainButton()->isEnabled());
  }

  void explainsTheInjectedRippleAndStoresIt() {
    ui::AnalysisPanel panel;
    panel.resize(1300, 640);
    panel.show();
    auto proj = db::Project::open(path_);
    panel.setData(ui::buildComparison(*proj, {experiment_, {sim_}}));
    panel.setComparison(path_, comparisonA_);
    QSignalSpy done(&panel, &ui::AnalysisPanel::finished);
    QSignalSpy stored(&panel, &ui::AnalysisPanel::stored);
    QTest::mouseClick(panel.explainButton(), Qt::LeftButton);
    QVERIFY(waitFinished(panel, 600000));
    QCOMPARE(done.count(), 1);
    QVERIFY2(done.first().at(0).toBool(), qPrintable(done.first().at(1).toString()));
    QCOMPARE(stored.count(), 1);

    // The stored report, other keys kept.
    auto p = db::Project::open(path_);
    const QJsonObject all = QJsonDocument::fromJson(db::loadComparison(*p, comparisonA_).statistics_json).object();
    QCOMPARE(all.value("marker").toString(), QString("kept"));
    const QJsonObject r = all.value("loop_closure").toObject();
    QVERIFY(!r.isEmpty());
    QCOMPARE(r.value("input").toObject().value("simulation_id").toInteger(), sim_);

    // The injected effect, with its true parameters.
    const QJsonArray effects = r.value("effects").toArray();
    QCOMPARE(effects.size(), 1);
    const QJsonObject e = effects[0].toObject();
    QCOMPARE(e.value("id").toString(), QString("drive_speed_ripple"));
    const QJsonObject par = e.value("parameters").toObject();
    QCOMPARE(par.value("order").toInt(), 2);
    QVERIFY(std::abs(par.value("relative_amplitude").toDouble() - 0.03) < 0.003);
    QVERIFY(std::abs(par.value("phase_deg").toDouble() - 40.0) < 5.0);

    // What the tables show equals the report (formatted here with 4 significant digits).
    auto f = [](double v) { return QString::number(v, 'g', 4); };
    auto cell = [](QTableWidget* t, int r, int c) { return t->item(r, c) ? t->item(r, c)->text() : QString(); };
    QTableWidget* err = panel.errorTable();
    QCOMPARE(cell(err, 0, 1), f(r.value("rms_before_mps2").toDouble()));
    QCOMPARE(cell(err, 0, 2), f(r.value("rms_after_mps2").toDouble()));
    const double nf = r.value("noise_floor_mps2").toDouble();
    QCOMPARE(cell(err, 1, 1), f(r.value("rms_before_mps2").toDouble() / nf));
    QCOMPARE(cell(err, 1, 2), f(r.value("rms_after_mps2").toDouble() / nf));
    QCOMPARE(cell(err, 4, 1), f(r.value("model_form_floor_mps2").toDouble()));
    QVERIFY(r.value("rms_after_mps2").toDouble() < 1.3 * nf);  // down to the noise floor
    QVERIFY(r.value("rms_before_mps2").toDouble() > 2.0 * nf);

    QTableWidget* eff = panel.effectsTable();
    QVERIFY(cell(eff, 0, 0).startsWith("drive_speed_ripple"));
    bool sawAmplitude = false;
    for (int row = 0; row < eff->rowCount(); ++row)
      if (cell(eff, row, 1) == "relative_amplitude") {
        sawAmplitude = true;
        QCOMPARE(cell(eff, row, 2), f(par.value("relative_amplitude").toDouble()));
        QCOMPARE(cell(eff, row, 3), f(par.value("relative_amplitude_sigma").toDouble()));
      }
    QVERIFY(sawAmplitude);
    QCOMPARE(cell(eff, 0, 4), f(100.0 * e.value("explained_fraction").toDouble()) + " %");
    QCOMPARE(cell(eff, 0, 5), e.value("evidence").toString());

    const QJsonArray cands = r.value("candidates").toArray();
    QTableWidget* ct = panel.candidatesTable();
    QCOMPARE(ct->rowCount(), cands.size());
    QVERIFY(cands.size() >= 2);
    for (int i = 0; i < cands.size(); ++i) {
      QCOMPARE(cell(ct, i, 0), cands[i].toObject().value("id").toString());
      QCOMPARE(cell(ct, i, 2), f(cands[i].toObject().value("score").toDouble()));
    }
    QTest::qWait(200);
    QVERIFY(panel.grab().save("screenshots/analysis_panel.png"));

    // Opening the stored comparison shows its stored analysis, with no run.
    ui::AnalysisPanel again;
    again.setData(ui::buildComparison(*proj, {experiment_, {sim_}}));
    again.setComparison(path_, comparisonA_);
    QVERIFY(!again.isRunning());
    QCOMPARE(cell(again.errorTable(), 0, 1), f(r.value("rms_before_mps2").toDouble()));
    QVERIFY(cell(again.effectsTable(), 0, 0).startsWith("drive_speed_ripple"));
    QVERIFY(again.statusLabel()->text().contains("stored in comparison"));
  }
};

QTEST_MAIN(TestAnalysisPanel)
#include "test_analysis_panel.moc"
