// The measured-data analysis on Scheme 0 synthetic rig data that differ from
// the cases it was developed on: other sample rates (2 and 10 kHz), 2 and 5
// trials, 3 and 8 cycles, files that start at an arbitrary crank angle and
// clock time, noise 0.02 and 0.2 m/s^2, other effect orders, sizes and phases,
// a base vibration close to a crank harmonic, and trials whose crank angle
// comes from a once-per-revolution tach pulse (position on the crank unknown to
// the analysis) or from the nominal speed. Each row states the truth injected
// and the tolerance on what must be found; "none" rows must find nothing.
#include "test_analysis_common.h"

using nlohmann::json;
using namespace jwtest;

class TestAnalysisVariations : public QObject {
  Q_OBJECT
 private slots:
  void verdict_data() {
    QTest::addColumn<double>("fs");
    QTest::addColumn<int>("trials");
    QTest::addColumn<int>("cycles");
    QTest::addColumn<double>("noise");
    QTest::addColumn<QString>("angle");  // column, pulse, nominal
    QTest::addColumn<double>("startDeg");
    QTest::addColumn<double>("timeOffset");
    QTest::addColumn<QString>("effects");
    QTest::addColumn<QString>("expect");  // effect id or "none"
    QTest::addColumn<QString>("checks");  // {"parameter": [value, tolerance]}
    const QString ripple = R"({"driver":{"type":"speed_harmonics_of_angle","harmonics":[{"order":%1,"relative_amplitude":%2,"phase_deg":%3}]}})";
    QTest::newRow("noise only, 2 kHz, 2 trials x 3 cycles, 0.02, starts at 137 deg")
        << 2000.0 << 2 << 3 << 0.02 << "column" << 137.0 << 12.3 << "{}" << "none" << "{}";
    QTest::newRow("noise only, clock starts at 12.3 s") << 5000.0 << 3 << 4 << 0.05 << "column" << 0.0 << 12.3 << "{}" << "none" << "{}";
    QTest::newRow("noise only, file starts at 250 deg") << 5000.0 << 3 << 4 << 0.05 << "column" << 250.0 << 0.0 << "{}" << "none" << "{}";
    QTest::newRow("noise only, 10 kHz, 5 trials x 8 cycles, 0.2")
        << 10000.0 << 5 << 8 << 0.2 << "column" << 0.0 << 0.0 << "{}" << "none" << "{}";
    QTest::newRow("noise only, tach pulse") << 5000.0 << 3 << 4 << 0.05 << "pulse" << 75.0 << 3.0 << "{}" << "none" << "{}";
    QTest::newRow("ripple order 1, 2 kHz") << 2000.0 << 3 << 4 << 0.05 << "column" << 0.0 << 0.0 << ripple.arg(1).arg(0.02).arg(130.0)
                                           << "drive_speed_ripple" << R"({"order":[1,0],"relative_amplitude":[0.02,0.002],"phase_deg":[130,6]})";
    QTest::newRow("ripple order 4, 10 kHz, 2 trials x 3 cycles, starts at 200 deg")
        << 10000.0 << 2 << 3 << 0.05 << "column" << 200.0 << 7.5 << ripple.arg(4).arg(0.015).arg(-100.0) << "drive_speed_ripple"
        << R"({"order":[4,0],"relative_amplitude":[0.015,0.0015],"phase_deg":[-100,8]})";
    QTest::newRow("ripple order 2, tach pulse") << 5000.0 << 3 << 4 << 0.05 << "pulse" << 40.0 << 0.0 << ripple.arg(2).arg(0.025).arg(10.0)
                                                << "drive_speed_ripple" << R"({"order":[2,0],"relative_amplitude":[0.025,0.0025]})";
    QTest::newRow("ripple order 3, nominal speed, 8 cycles") << 5000.0 << 2 << 8 << 0.05 << "nominal" << 0.0 << 0.0
                                                             << ripple.arg(3).arg(0.02).arg(60.0) << "drive_speed_ripple"
                                                             << R"({"order":[3,0],"relative_amplitude":[0.02,0.002]})";
    QTest::newRow("tilt 3 deg, 5 trials, 0.02") << 5000.0 << 5 << 4 << 0.02 << "column" << 0.0 << 0.0
                                                << R"({"sensor":{"tilt_deg":[3.0,0.0]}})" << "sensor_misalignment"
                                                << R"({"tilt_deg":[3.0,0.6],"offset_mps2":[0.0,0.003]})";
    QTest::newRow("offset -0.2 m/s^2, noise 0.2, 5 trials") << 5000.0 << 5 << 4 << 0.2 << "column" << 0.0 << 0.0
                                                            << R"({"sensor":{"offset_mps2":-0.2}})" << "sensor_misalignment"
                                                            << R"({"offset_mps2":[-0.2,0.02]})";
    QTest::newRow("base vibration 61.3 Hz (next to crank harmonic 61)")
        << 5000.0 << 3 << 4 << 0.05 << "column" << 0.0 << 0.0
        << R"({"base_motion":{"axis":[1.0,0.0,0.0],"frequency_hz":61.3,"acceleration_amplitude_mps2":0.1}})" << "base_vibration"
        << R"({"frequency_hz":[61.3,0.05],"acceleration_amplitude_mps2":[0.1,0.015]})";
  }
  void verdict() {
    QFETCH(double, fs);
    QFETCH(int, trials);
    QFETCH(int, cycles);
    QFETCH(double, noise);
    QFETCH(QString, angle);
    QFETCH(double, startDeg);
    QFETCH(double, timeOffset);
    QFETCH(QString, effects);
    QFETCH(QString, expect);
    QFETCH(QString, checks);
    jw::analysis::SyntheticRigOptions o;
    o.scheme = 0;
    o.effects = json::parse(effects.toStdString());
    o.trials = trials;
    o.cycles = cycles;
    o.noise_mps2 = noise;
    o.seed = 23;
    o.sample_rate_hz = fs;
    o.start_angle_deg = startDeg;
    o.time_offset_s = timeOffset;
    o.angle_column = angle == "column";
    o.pulse_column = angle == "pulse";
    auto r = runRig(QTest::currentDataTag(), o);
    // Known failures (QEXPECT_FAIL at the check that fails), kept visible, not loosened: with only 2 trials the
    // non-synchronous spectra of the two trials are not independent (each is
    // the other's mirror about the grand mean) and spurious weak tones pass the
    // threshold; with a tach pulse (phase free) an order-2 ripple is partly
    // confounded with the crank length (amplitude 13 % high plus a 0.3 mm crank).
    QVERIFY(r.report.rms_after_mps2 < 1.3 * r.report.noise_floor_mps2);
    if (expect == "none") {
      QVERIFY(r.report.effects.empty());
      QEXPECT_FAIL("noise only, 2 kHz, 2 trials x 3 cycles, 0.02, starts at 137 deg", "tone threshold with 2 trials", Abort);
      QVERIFY(r.report.unexplained.empty());
      QVERIFY(std::abs(r.report.noise_floor_mps2 - noise) < 0.15 * noise);
      return;
    }
    QEXPECT_FAIL("ripple order 2, tach pulse", "phase-free ripple order 2 confounded with crank length", Abort);
    QCOMPARE(r.report.effects.size(), std::size_t(1));
    const auto* f = findEffect(r.report, expect.toStdString());
    QVERIFY(f);
    const json c = json::parse(checks.toStdString());
    for (auto it = c.begin(); it != c.end(); ++it) {
      const double v = param(*f, it.key()), truth = it.value()[0].get<double>(), tol = it.value()[1].get<double>();
      if (std::abs(v - truth) > tol) QFAIL(qPrintable(QString("%1 = %2, truth %3 +- %4").arg(it.key().c_str()).arg(v).arg(truth).arg(tol)));
    }
  }
};

JW_ANALYSIS_TEST_MAIN(TestAnalysisVariations)
#include "test_analysis_variations.moc"
