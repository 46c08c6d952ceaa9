// Start/stop trimming on a crank that ramps up for 1 s, turns steadily for
// 4 s and runs down for 1 s, and angle unwrapping.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/signal/crank_trimming.h"

class TestSignalTrimming : public QObject {
  Q_OBJECT
 private slots:
  void keepsTheSteadyBandOnly() {
    const double w = 2 * std::numbers::pi;  // steady speed, rad/s
    std::vector<double> t, a;
    for (int i = 0; i <= 6000; ++i) {
      const double ti = i * 1e-3;
      t.push_back(ti);
      // angle = integral of the speed profile (quadratic on the ramps)
      double ang;
      if (ti <= 1) ang = 0.5 * w * ti * ti;
      else if (ti <= 5) ang = 0.5 * w + w * (ti - 1);
      else ang = 4.5 * w + w * ((ti - 5) - 0.5 * (ti - 5) * (ti - 5));
      a.push_back(ang);
    }
    jw::signal::TrimOptions o;
    o.speed_tolerance = 0.0505;  // band [0.9495 w, 1.0505 w]
    o.speed_window_s = 0.01;
    const auto r = jw::signal::detectSteadyCrank(t, a, o);
    QVERIFY(std::abs(r.steady_speed_radps - w) < 1e-9);
    QVERIFY(std::abs(r.low_threshold_radps - 0.9495 * w) < 1e-9);
    QVERIFY(std::abs(r.high_threshold_radps - 1.0505 * w) < 1e-9);
    // Ramp up: speed = w t >= 0.9495 w from t = 0.9495 s: first sample 950.
    QCOMPARE(r.begin, std::size_t(950));
    // Ramp down: speed = w (6 - t) >= 0.9495 w until t = 5.0505 s: last sample 5050.
    QCOMPARE(r.end, std::size_t(5051));
    QVERIFY(r.describe().find("kept samples 950..5051") == 0);
  }
  void unwrapsA360DegreeColumn() {
    const double p = std::numbers::pi;
    const auto u = jw::signal::unwrapAngle({0.0, 0.8 * p, 1.6 * p, 0.3 * p, 1.1 * p, 1.9 * p, 0.5 * p});
    const std::vector<double> expect{0.0, 0.8 * p, 1.6 * p, 2.3 * p, 3.1 * p, 3.9 * p, 4.5 * p};
    for (std::size_t i = 0; i < u.size(); ++i) QVERIFY(std::abs(u[i] - expect[i]) < 1e-12);
  }
};

QTEST_APPLESS_MAIN(TestSignalTrimming)
#include "test_signal_trimming.moc"
