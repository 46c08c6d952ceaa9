// Scheme 0 (all joints ideal) driven at 60 r/min reproduces the closed-form
// slider kinematics of docs/model.md, "Frame, bodies, joints":
// x(theta) = sqrt(L^2 - yB^2 - zB^2), yB = 0.10 - 0.08 sin(theta), zB = 0.12 + 0.08 cos(theta).
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

using namespace jw;

namespace {
const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
constexpr double kOmega = 2.0 * std::numbers::pi;  // 60 r/min
}  // namespace

class TestIdealJointClosedForm : public QObject {
  Q_OBJECT
  sim::RunResult run_;

 private slots:
  void initTestCase() {
    const study::Study st = study::loadStudyFile(kStudy, 0);
    sim::RunOptions opt;
    opt.settling_cycles = 0;
    opt.cycles = 1;
    opt.sample_rate_hz = 1000.0;
    run_ = sim::runStudy(st, opt);
    QCOMPARE(run_.time_s.size(), size_t(1000));
  }

  void closedFormItselfMatchesTheSpecExtremes() {
    // Independent of the engine: the numbers of docs/model.md for the closed form.
    const rssp::RsspGeometry g;
    QVERIFY(std::abs(rssp::sliderKinematics(g, 0.0, kOmega).x_m - 0.2) < 1e-15);       // sqrt(0.09 - 0.01 - 0.04)
    QVERIFY(std::abs(rssp::sliderKinematics(g, 0.0, kOmega).v_mps - 0.04 * kOmega) < 1e-14);  // x' = 0.1*0.08/0.2
    double xmin = 1, xmax = 0, thMin = 0, thMax = 0;
    for (int k = 0; k < 36000; ++k) {
      const double th = k * 0.01 * std::numbers::pi / 180.0;
      const double x = rssp::sliderKinematics(g, th, kOmega).x_m;
      if (x < xmin) xmin = x, thMin = k * 0.01;
      if (x > xmax) xmax = x, thMax = k * 0.01;
    }
    QVERIFY(std::abs(xmin - 0.18496) < 1e-5 && std::abs(thMin - 320.2) < 0.1);
    QVERIFY(std::abs(xmax - 0.29015) < 1e-5 && std::abs(thMax - 140.2) < 0.1);
  }

  void sliderPositionFollowsClosedFormWithin1nm() {
    const rssp::RsspGeometry g;
    double worst = 0.0;
    for (size_t i = 0; i < run_.time_s.size(); ++i) {
      const double th = kOmega * run_.time_s[i];  // constant speed from crank angle 0 at t = 0
      worst = std::max(worst, std::abs(run_.slider_x_m[i] - rssp::sliderKinematics(g, th, kOmega).x_m));
    }
    qInfo("max |x - x_closed| = %.3g m", worst);
    QVERIFY2(worst <= 1e-9, qPrintable(QString::number(worst)));
  }

  void crankAngleOutputIsTheDriverAngle() {
    for (size_t i = 0; i < run_.time_s.size(); ++i) {
      const double expected = std::fmod(360.0 * run_.time_s[i], 360.0);  // 60 r/min: 360 deg/s
      double d = std::abs(run_.crank_angle_deg[i] - expected);
      d = std::min(d, 360.0 - d);
      QVERIFY2(d < 1e-7, qPrintable(QString("t %1: %2 vs %3").arg(run_.time_s[i]).arg(run_.crank_angle_deg[i]).arg(expected)));
    }
  }

  void sliderAccelerationFollowsClosedFormWithin1ppm() {
    const rssp::RsspGeometry g;
    std::vector<double> aRef;
    double amax = 0.0;
    for (double t : run_.time_s) {
      aRef.push_back(rssp::sliderKinematics(g, kOmega * t, kOmega).a_mps2);
      amax = std::max(amax, std::abs(aRef.back()));
    }
    QVERIFY(amax > 1.0);  // about 2.5 m/s^2 at 60 r/min
    double worst = 0.0;
    for (size_t i = 0; i < aRef.size(); ++i)
      worst = std::max(worst, std::abs(run_.slider_a_mps2[i] - aRef[i]) / std::max(std::abs(aRef[i]), 1e-3 * amax));
    qInfo("max relative acceleration error = %.3g", worst);
    QVERIFY2(worst <= 1e-6, qPrintable(QString::number(worst)));
  }

  void sliderVelocityFollowsClosedForm() {
    const rssp::RsspGeometry g;
    double worst = 0.0;
    for (size_t i = 0; i < run_.time_s.size(); ++i)
      worst = std::max(worst, std::abs(run_.slider_v_mps[i] - rssp::sliderKinematics(g, kOmega * run_.time_s[i], kOmega).v_mps));
    QVERIFY2(worst <= 1e-8, qPrintable(QString::number(worst)));  // |v| up to about 0.35 m/s
  }

  void idealJointHasNoContact() {
    QVERIFY(run_.events.empty());
    QVERIFY(run_.free_flights.empty());
  }
};

QTEST_APPLESS_MAIN(TestIdealJointClosedForm)
#include "test_ideal_joint_closed_form.moc"
