// Everything derived from geometry comes from the study: with rig B
// (tests/data/rig-b-scheme2-steady-cycle/study.json, other dimensions than the
// reference rig) the geometry read from the study is rig B's, the closed form
// with it reproduces the engine's ideal-joint scheme 0 of that study over a
// crank revolution, also with a rotated assembly pose, another driver initial
// angle and an offset guide, and a sweep run's MSD from ideal is taken
// against rig B's curve, not the reference rig's.
#include <QtTest>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/signal/accel_statistics.h"
#include "core/sim/driven_run.h"
#include "core/sim/result_channels.h"
#include "core/study/paper_rig.h"
#include "core/study/rssp_geometry.h"
#include "core/study/study.h"
#include "core/sweep/sweep_run.h"

using namespace jw;
using nlohmann::json;

namespace {

const std::string kRigB = std::string(JW_TEST_DATA_DIR) + "/rig-b-scheme2-steady-cycle/study.json";
constexpr double kOmega = 50.0 * 2.0 * std::numbers::pi / 60.0;  // rig B: 50 r/min
constexpr double kDeg = std::numbers::pi / 180.0;

json rigBDocument() {
  std::ifstream in(kRigB);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return study::parseStudyJson(text, kRigB);
}

// Scheme 0 resolved, solver tightened so that the engine's own error is far
// below the tolerances checked (as test_ideal_joint_closed_form relies on).
json rigBScheme0() {
  json s = study::buildStudy(rigBDocument(), 0).resolved;
  s["solver"]["relative_tolerance"] = 1e-8;
  return s;
}

std::array<double, 3> pointOf(const json& s, const char* joint) {
  const json& p = s["joints"][joint]["point_m"];
  return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

sim::RunResult runOneRevolution(const json& resolved) {
  const study::Study st = study::buildStudy(resolved, std::nullopt);
  sim::RunOptions opt;
  opt.settling_cycles = 0;
  opt.cycles = 1;
  opt.sample_rate_hz = 1000.0;
  return sim::runStudy(st, opt);
}

// Worst position and acceleration differences between the run and the closed
// form of g at the run's reported crank angles.
std::pair<double, double> worstDifferences(const sim::RunResult& r, const rssp::RsspGeometry& g) {
  double dx = 0.0, da = 0.0;
  for (size_t i = 0; i < r.time_s.size(); ++i) {
    const auto k = rssp::sliderKinematics(g, r.crank_angle_deg[i] * kDeg, kOmega);
    dx = std::max(dx, std::abs(r.slider_x_m[i] - k.x_m));
    da = std::max(da, std::abs(r.slider_a_mps2[i] - k.a_mps2));
  }
  return {dx, da};
}

}  // namespace

class TestRsspGeometryFromStudy : public QObject {
  Q_OBJECT

 private slots:
  void geometryIsRigBsFromItsJointPoints() {
    const json s = rigBScheme0();
    // Expectations from the file's joint points, independently of the code under test.
    const auto A = pointOf(s, "A"), B = pointOf(s, "B"), C = pointOf(s, "C"), D = pointOf(s, "D");
    const double r = dist(A, B), L = dist(B, C);
    QVERIFY(std::abs(r - 0.07) < 1e-12);
    QVERIFY(std::abs(L - 0.28) < 1e-12);
    QVERIFY(std::abs(A[0]) < 1e-15 && std::abs(A[1] - 0.09) < 1e-15 && std::abs(A[2] - 0.11) < 1e-15);

    const rssp::RsspGeometry g = study::readRsspGeometry(s);
    QVERIFY(std::abs(g.crank_length_m - r) < 1e-15);
    QVERIFY(std::abs(g.rod_length_m - L) < 1e-15);
    QCOMPARE(g.crank_pivot_x_m, A[0]);
    QCOMPARE(g.crank_pivot_y_m, A[1]);
    QCOMPARE(g.crank_pivot_z_m, A[2]);
    QCOMPARE(g.guide_offset_y_m, D[1]);
    QCOMPARE(g.guide_offset_z_m, D[2]);
    QVERIFY(std::abs(g.crank_angle_offset_rad) < 1e-15);  // crank along +z at the start, driver from 0
    // At crank angle 0 the closed form puts C where the study does.
    QVERIFY(std::abs(rssp::sliderKinematics(g, 0.0, kOmega).x_m - C[0]) < 1e-12);
    // Not the reference rig's numbers.
    const rssp::RsspGeometry reference;
    QVERIFY(std::abs(g.crank_length_m - reference.crank_length_m) > 1e-3);
  }

  // The paper's figures go beside the reference rig at its speed only: rig B is not it,
  // nor the reference study once its speed or a link length changes (its name unchanged).
  void paperRigIsDecidedByGeometryAndSpeed() {
    std::ifstream in(JW_SOURCE_DIR "/resources/studies/rssp-reference.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const json reference = study::parseStudyJson(text, "rssp-reference.json");
    QVERIFY(study::isPaperRig(reference));
    QVERIFY(!study::isPaperRig(rigBDocument()));
    json slower = reference;
    slower["driver"]["speed_rpm"] = 50.0;
    QVERIFY(!study::isPaperRig(slower));
    rssp::RsspGeometry longer = study::readRsspGeometry(reference);
    longer.crank_length_m += 0.005;
    const json edited = study::applyRsspAssembly(reference, longer);
    QCOMPARE(QString::fromStdString(edited.value("name", std::string())), QString::fromStdString(reference.value("name", std::string())));
    QVERIFY(!study::isPaperRig(edited));
    QVERIFY(!study::isPaperRig(json::object()));
  }

  void notAnRsspNamesTheStudy() {
    json s = rigBScheme0();
    s["joints"].erase("D");
    try {
      study::readRsspGeometry(s);
      QFAIL("no error");
    } catch (const study::StudyError& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains("Rig B") && what.contains("joints.D"), qPrintable(what));
    }
  }

  void closedFormMatchesEngineScheme0OverOneRevolution() {
    const json s = rigBScheme0();
    const sim::RunResult r = runOneRevolution(s);
    QCOMPARE(r.time_s.size(), size_t(1200));  // 1.2 s at 1 kHz
    QVERIFY(r.events.empty());
    const auto [dx, da] = worstDifferences(r, study::readRsspGeometry(s));
    qInfo("rig B: max |x - x_closed| = %.3g m, max |a - a_closed| = %.3g m/s^2", dx, da);
    QVERIFY2(dx <= 1e-9, qPrintable(QString::number(dx)));
    QVERIFY2(da <= 1e-6, qPrintable(QString::number(da)));
    // The reference rig's closed form is far off on this rig.
    QVERIFY(worstDifferences(r, rssp::RsspGeometry{}).second > 0.1);
  }

  void rotatedAssemblyInitialAngleAndGuideOffsetAreHonoured() {
    // Same rig, assembled with the crank at 40 deg (from +z about +x), the
    // driver reporting 30 deg there, and the guide 10 mm higher.
    json s = rigBScheme0();
    rssp::RsspGeometry g = study::readRsspGeometry(s);
    s["driver"]["initial_angle_deg"] = 30.0;
    g.crank_angle_offset_rad = (40.0 - 30.0) * kDeg;
    g.guide_offset_z_m = 0.01;
    s = study::applyRsspAssembly(s, g);
    // Independently of the reader: B is where a 40 deg crank puts it, C on the raised guide.
    const auto A = pointOf(s, "A"), B = pointOf(s, "B"), C = pointOf(s, "C");
    QVERIFY(std::abs(B[1] - (A[1] - 0.07 * std::sin(40.0 * kDeg))) < 1e-12);
    QVERIFY(std::abs(B[2] - (A[2] + 0.07 * std::cos(40.0 * kDeg))) < 1e-12);
    QVERIFY(std::abs(C[2] - 0.01) < 1e-15 && std::abs(dist(B, C) - 0.28) < 1e-12);

    const rssp::RsspGeometry back = study::readRsspGeometry(s);
    QVERIFY(std::abs(back.crank_angle_offset_rad - 10.0 * kDeg) < 1e-12);
    QVERIFY(std::abs(back.guide_offset_z_m - 0.01) < 1e-15);
    QVERIFY(std::abs(back.crank_length_m - 0.07) < 1e-12 && std::abs(back.rod_length_m - 0.28) < 1e-12);

    const sim::RunResult r = runOneRevolution(s);
    QVERIFY(std::abs(r.crank_angle_deg.front() - 30.0) < 1e-9);  // the driver's angle at the start
    const auto [dx, da] = worstDifferences(r, back);
    qInfo("rotated rig B: max |x - x_closed| = %.3g m, max |a - a_closed| = %.3g m/s^2", dx, da);
    QVERIFY2(dx <= 1e-9, qPrintable(QString::number(dx)));
    QVERIFY2(da <= 1e-6, qPrintable(QString::number(da)));
  }

  void sweepMsdIsAgainstRigBsCurve() {
    const json s = rigBScheme0();
    const study::Study st = study::buildStudy(s, std::nullopt);
    // The sweep's reference on a grid, against rig B's closed form from the
    // expectations above (the file's numbers): MSD 0; the reference rig's is not.
    std::vector<double> deg, rigB, reference;
    rssp::RsspGeometry g;
    g.crank_pivot_y_m = 0.09;
    g.crank_pivot_z_m = 0.11;
    g.crank_length_m = 0.07;
    g.rod_length_m = 0.28;
    for (int i = 0; i < 720; ++i) {
      deg.push_back(0.5 * i);
      rigB.push_back(rssp::sliderKinematics(g, deg.back() * kDeg, kOmega).a_mps2);
      reference.push_back(rssp::sliderKinematics(rssp::RsspGeometry{}, deg.back() * kDeg, kOmega).a_mps2);
    }
    const std::vector<double> ideal = sweep::idealSliderAcceleration_mps2(st, deg);
    QCOMPARE(ideal.size(), deg.size());
    const double msd = signal::computeCurveStatistics(rigB, &ideal).msd_from_ideal_m2ps4;
    const double msdReference = signal::computeCurveStatistics(reference, &ideal).msd_from_ideal_m2ps4;
    QVERIFY2(msd < 1e-24, qPrintable(QString::number(msd)));
    QVERIFY2(msdReference > 0.01, qPrintable(QString::number(msdReference)));  // about 0.03 m^2/s^4

    // A whole sweep run of scheme 0: its accel_msd_ideal is rig B's engine
    // curve against rig B's closed form, i.e. about 0.
    sweep::SweepTask t;
    t.study = s;
    t.outputs.statistics = true;
    t.outputs.series = true;
    t.run.cycles = 1;
    t.run.settling_cycles = 0;
    t.run.sample_rate_hz = 1000.0;
    const sweep::SweepOutcome o = sweep::executeSweepTask(t);
    QVERIFY2(o.ok, o.error.c_str());
    QVERIFY(o.outputs.contains("accel_msd_ideal_m2ps4"));
    const double runMsd = o.outputs["accel_msd_ideal_m2ps4"].get<double>();
    QVERIFY2(runMsd < 1e-12, qPrintable(QString::number(runMsd)));
    // What the reference rig's curve would have given for the same run.
    const sim::CrankCycle cycle = sim::lastCrankCycle(o.result.channels);
    std::vector<double> old;
    for (double d : cycle.angle_deg) old.push_back(rssp::sliderKinematics(rssp::RsspGeometry{}, d * kDeg, kOmega).a_mps2);
    const double oldMsd = signal::computeCurveStatistics(cycle.accel_mps2, &old).msd_from_ideal_m2ps4;
    QVERIFY2(oldMsd > 0.01, qPrintable(QString::number(oldMsd)));
  }
};

QTEST_APPLESS_MAIN(TestRsspGeometryFromStudy)
#include "test_rssp_geometry_from_study.moc"
