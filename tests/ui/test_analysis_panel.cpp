// The "Loop closure" tab (ui/analysis_panel): a small project with a synthetic
// Scheme 0 experiment (the engine with an undeclared 2nd-order drive speed
// ripple of 3 %, sensor noise; the fast case) and a stored comparison against
// the Scheme 0 simulation. Explain residual runs on a worker; the tables show
// the injected effect with its true parameters, and the numbers shown are the
// report's (read back from the database, formatted independently); the report
// is stored in the comparison. Cancel stops within a second and stores nothing.
// The analysis is drawn: three charts from the curves stored with the report
// (also for a stored report made here from known curves), the before/after
// table reads without scrolling, the summary is a paragraph across the panel,
// and "against" starts at the simulation of the experiment's own scheme.
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/analysis/synthetic_rig.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "db/default_project.h"
#include "db/measured_import.h"
#include "ui/analysis_panel.h"
#include "ui/comparison_data.h"
#include "ui/report_chart_view.h"
#include "image_checks.h"

using namespace jw;

namespace {

// The three charts are drawn (not blank, not uniform) and differ from one another (titles, curves).
void checkCharts(ui::AnalysisPanel& panel) {
  QImage img[3];
  for (int i = 0; i < 3; ++i) {
    ui::ReportChartView* v = panel.chartView(i);
    QVERIFY(v);
    QVERIFY2(v->hasChart(), qPrintable(QString::number(i)));
    QVERIFY(v->isVisible() && v->width() >= 200 && v->height() >= 150);
    img[i] = v->image();
    const auto st = test::imageStats(img[i]);
    qInfo() << "chart" << i << v->size() << "colours" << st.distinctColours << "drawn" << st.nonBackgroundFraction;
    QVERIFY2(st.distinctColours > 20, qPrintable(QString::number(i)));
    QVERIFY2(st.nonBackgroundFraction > 0.02, qPrintable(QString::number(i)));
  }
  for (int i = 0; i < 3; ++i) {
    const QImage a = img[i].scaled(300, 200), b = img[(i + 1) % 3].scaled(300, 200);
    QVERIFY(test::changedFraction(a, b) > 0.02);
  }
}

// The before/after table: no horizontal scroll bar, every column at least as wide as its text.
void checkErrorTableFits(QTableWidget* t) {
  QVERIFY(t->isVisible());
  QVERIFY(!t->horizontalScrollBar()->isVisible());
  int total = 0;
  for (int c = 0; c < t->columnCount(); ++c) {
    const int need = std::max(static_cast<QAbstractItemView*>(t)->sizeHintForColumn(c), t->horizontalHeader()->sectionSizeHint(c));
    QVERIFY2(t->columnWidth(c) >= need, qPrintable(QStringLiteral("column %1: %2 < %3").arg(c).arg(t->columnWidth(c)).arg(need)));
    total += t->columnWidth(c);
  }
  QVERIFY2(total <= t->viewport()->width(), qPrintable(QStringLiteral("%1 > %2").arg(total).arg(t->viewport()->width())));
}

// A paragraph across the panel, not a column a few words wide.
void checkSummary(ui::AnalysisPanel& panel) {
  QLabel* s = panel.summaryLabel();
  QVERIFY(s->isVisible());
  QVERIFY(s->text().size() > 80);
  QVERIFY2(s->width() > panel.width() / 2, qPrintable(QString::number(s->width())));
}

}  // namespace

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
    // The pictures, from the curves stored with the report.
    QVERIFY(r.value("curves").toObject().value("angle_deg").toArray().size() >= 360);
    QTest::qWait(200);
    checkCharts(panel);
    checkErrorTableFits(err);
    checkSummary(panel);
    QVERIFY(panel.summaryLabel()->text().contains(f(r.value("rms_after_mps2").toDouble())));
    QVERIFY(panel.grab().save("screenshots/analysis_panel.png"));

    // Opening the stored comparison shows its stored analysis, with no run.
    ui::AnalysisPanel again;
    again.setData(ui::buildComparison(*proj, {experiment_, {sim_}}));
    again.setComparison(path_, comparisonA_);
    QVERIFY(!again.isRunning());
    QCOMPARE(cell(again.errorTable(), 0, 1), f(r.value("rms_before_mps2").toDouble()));
    QVERIFY(cell(again.effectsTable(), 0, 0).startsWith("drive_speed_ripple"));
    QVERIFY(again.statusLabel()->text().contains("stored in comparison"));
    for (int i = 0; i < 3; ++i) QVERIFY(again.chartView(i)->hasChart());
    QCOMPARE(again.chartView(0)->spec().series.size(), std::size_t(3));
  }

  // A stored report made here from known curves: the charts draw them, the
  // residual chart is measured minus model, the spectrum's lines are marked.
  void drawsStoredCurves() {
    const int n = 360;
    nlohmann::json angle = nlohmann::json::array(), mean = nlohmann::json::array(), spread = nlohmann::json::array(),
                   nominal = nlohmann::json::array(), refit = nlohmann::json::array();
    for (int i = 0; i < n; ++i) {
      const double th = i * std::numbers::pi / 180.0;
      angle.push_back(double(i));
      mean.push_back(5.0 * std::sin(th) + 2.0 * std::sin(2.0 * th));
      spread.push_back(0.3);
      nominal.push_back(5.0 * std::sin(th));
      refit.push_back(5.0 * std::sin(th) + 2.0 * std::sin(2.0 * th) + 0.05 * std::sin(7.0 * th));
    }
    nlohmann::json freq = nlohmann::json::array(), before = nlohmann::json::array(), after = nlohmann::json::array();
    for (int i = 0; i < 200; ++i) {
      const double f = std::pow(10.0, 3.0 * i / 199.0);  // 1 Hz .. 1 kHz
      freq.push_back(f);
      before.push_back(2.0 / f);
      after.push_back(0.02 / std::sqrt(f));
    }
    const nlohmann::json report = {
        {"rms_before_mps2", 1.414}, {"rms_after_mps2", 0.0354}, {"noise_floor_mps2", 0.03}, {"model_form_floor_mps2", 0.002},
        {"cycle_averaged", {{"rms_before_mps2", 1.414}, {"rms_after_mps2", 0.0354}, {"noise_floor_mps2", 0.01},
                            {"chi2_before", 1e4}, {"chi2_after", 400.0}, {"elements", 720}}},
        {"effects", nlohmann::json::array({{{"id", "drive_speed_ripple"}, {"variant", "order 2"},
                                            {"parameters", {{"order", 2}, {"relative_amplitude", 0.03}}},
                                            {"explained_fraction", 0.99}, {"evidence", "made by the test"}}})},
        {"unexplained", nlohmann::json::array({{{"description", "unexplained tone at 37.5 Hz"}, {"frequency_hz", 37.5}}})},
        {"candidates", nlohmann::json::array()},
        {"notes", nlohmann::json::array({"made by the test"})},
        {"input", {{"simulation_id", sim_}, {"scheme", "0"}}},
        {"curves", {{"angle_deg", angle}, {"measured_mean_mps2", mean}, {"measured_spread_mps2", spread},
                    {"nominal_mps2", nominal}, {"refitted_mps2", refit}, {"frequency_hz", freq},
                    {"spectrum_before_mps2", before}, {"spectrum_after_mps2", after},
                    {"lines", nlohmann::json::array({{{"frequency_hz", 2.0}, {"label", "speed ripple, order 2"}, {"found", true}},
                                                     {{"frequency_hz", 37.5}, {"label", "unexplained 37.5 Hz"}, {"found", false}}})}}}};
    qint64 comparison = 0;
    {
      auto p = db::Project::open(path_);
      comparison = db::addComparison(*p, "C", experiment_, {sim_}, "{}");
      db::storeLoopClosure(*p, comparison, QByteArray::fromStdString(report.dump()));
    }
    ui::AnalysisPanel panel;
    panel.resize(1300, 640);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto proj = db::Project::open(path_);
    panel.setData(ui::buildComparison(*proj, {experiment_, {sim_}}));
    panel.setComparison(path_, comparison);
    QVERIFY(!panel.isRunning());
    QTest::qWait(200);

    const auto& cycle = panel.chartView(0)->spec();
    QCOMPARE(cycle.series.size(), std::size_t(3));  // measured (with its band), nominal, refitted
    QVERIFY(cycle.band);
    QCOMPARE(cycle.series[0].spread_mps2.size(), std::size_t(n));
    const auto& resid = panel.chartView(1)->spec();
    QCOMPARE(resid.series.size(), std::size_t(2));
    QVERIFY(std::abs(resid.series[0].accel_mps2[45] - 2.0) < 1e-9);   // before: 2 sin(2 x 45 deg)
    QVERIFY(std::abs(resid.series[1].accel_mps2[90] - 0.05) < 1e-9);  // after: -0.05 sin(7 x 90 deg) = 0.05
    const auto& spec = panel.chartView(2)->spec();
    QVERIFY(spec.xLog && spec.yLog);
    QCOMPARE(spec.markers.size(), std::size_t(2));
    QCOMPARE(spec.markers[0].label, QString("speed ripple, order 2"));
    QVERIFY(spec.markers[0].colour != spec.markers[1].colour);  // explained and unexplained told apart
    checkCharts(panel);
    checkErrorTableFits(panel.errorTable());
    checkSummary(panel);
    QVERIFY(panel.summaryLabel()->text().contains("37.5 Hz"));
    QVERIFY(panel.grab().save("screenshots/analysis_panel_stored.png"));
  }

  // "against" starts at the simulation of the experiment's own scheme (not the
  // ideal reference listed first); a choice the user made stays while the
  // experiment does, and a new experiment starts from its own scheme again.
  void againstIsTheExperimentsOwnScheme() {
    auto source = [](const char* kind, const char* scheme, qint64 id) {
      ui::SourceCurves s;
      s.kind = QString::fromLatin1(kind);
      s.schemeKey = QString::fromLatin1(scheme);
      s.id = id;
      s.label = QStringLiteral("Scheme %1 (%2 %3)").arg(scheme, kind).arg(id);
      return s;
    };
    ui::ComparisonData d;
    d.sources = {source("ideal", "0", 11), source("experiment", "2", 5), source("simulation", "2", 13),
                 source("simulation", "3", 14)};
    ui::AnalysisPanel panel;
    QComboBox* box = panel.simulationBox();
    panel.setData(d);
    QCOMPARE(box->count(), 3);
    QCOMPARE(box->currentData().toLongLong(), qint64(13));
    QVERIFY(box->currentText().startsWith("Scheme 2"));
    // the user picks the ideal joints; a refresh of the same experiment keeps it
    box->setCurrentIndex(0);
    emit box->activated(0);
    panel.setData(d);
    QCOMPARE(box->currentData().toLongLong(), qint64(11));
    // another experiment, of scheme 3: its own scheme
    d.sources[1] = source("experiment", "3", 6);
    panel.setData(d);
    QCOMPARE(box->currentData().toLongLong(), qint64(14));
    // an experiment whose scheme has no simulation here: a simulation, not the ideal reference
    d.sources = {source("ideal", "0", 11), source("experiment", "1", 7), source("simulation", "3", 14)};
    panel.setData(d);
    QCOMPARE(box->currentData().toLongLong(), qint64(14));
  }
};

QTEST_MAIN(TestAnalysisPanel)
#include "test_analysis_panel.moc"
