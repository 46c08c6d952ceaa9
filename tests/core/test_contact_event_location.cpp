// Contact onsets and separations are located (event detection), not stepped
// over (docs/model.md, "Kinematics of contact"). Scheme 2
// driven at 300 r/min instead of 60: the ball leaves the socket wall and
// impacts it again several times per cycle.
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/multibody/integrator.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

using namespace jw;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
constexpr double kRpm = 300.0;

study::Study fastStudy() {
  std::ifstream in(kStudy);
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc = study::parseStudyJson(ss.str(), kStudy);
  doc["driver"]["speed_rpm"] = kRpm;
  return study::buildStudy(doc, 2);
}

}  // namespace

class TestContactEventLocation : public QObject {
  Q_OBJECT
  study::Study st_;
  sim::RunResult run_;

 private slots:
  void initTestCase() {
    st_ = fastStudy();
    sim::RunOptions opt;
    opt.settling_cycles = 1;
    opt.cycles = 2;
    opt.sample_rate_hz = 5000.0;
    run_ = sim::runStudy(st_, opt);
    qInfo("%s", run_.log.c_str());
  }

  void ballSeparatesAt300Rpm() {
    int recorded = 0;
    for (const auto& ev : run_.events) recorded += ev.time_s > run_.time_s.front();
    qInfo("%zu events, %d in the recorded cycles, %zu free flights", run_.events.size(), recorded, run_.free_flights.size());
    QVERIFY(recorded >= 4);
    QVERIFY(run_.free_flights.size() >= 2);
  }

  void onsetsAndSeparationsAlternate() {
    // The run starts with the ball centred (a gap), so the first event is an onset.
    QVERIFY(!run_.events.empty());
    bool expectOnset = true;
    long onsets = 0, separations = 0;
    double tPrev = -1.0;
    for (const auto& ev : run_.events) {
      QCOMPARE(ev.joint, 0);
      QCOMPARE(ev.onset, expectOnset);
      QVERIFY(ev.time_s > tPrev);
      tPrev = ev.time_s;
      expectOnset = !expectOnset;
      (ev.onset ? onsets : separations)++;
    }
    QVERIFY(onsets - separations == 0 || onsets - separations == 1);
    QCOMPARE(run_.stats.contact_onsets, onsets);
    QCOMPARE(run_.stats.contact_separations, separations);
  }

  void onsetsApproachAndSeparationsRecede() {
    for (const auto& ev : run_.events) {
      if (ev.onset) QVERIFY2(ev.normal_velocity_mps > 0.0, qPrintable(QString::number(ev.normal_velocity_mps)));
      else QVERIFY2(ev.normal_velocity_mps <= 0.0, qPrintable(QString::number(ev.normal_velocity_mps)));
    }
    for (const auto& ff : run_.free_flights) {
      QVERIFY(ff.end_s > ff.start_s);
      QVERIFY(ff.impact_velocity_mps > 0.0);
    }
  }

  void sampledPenetrationChangesSignOnlyAcrossEvents() {
    // Between two samples, an odd number of events <=> the sign of delta changed.
    const auto& t = run_.time_s;
    const auto& d = run_.penetration_m;
    int changes = 0;
    for (size_t i = 0; i + 1 < t.size(); ++i) {
      int n = 0;
      for (const auto& ev : run_.events) n += ev.time_s > t[i] && ev.time_s <= t[i + 1];
      const bool changed = (d[i] > 0.0) != (d[i + 1] > 0.0);
      changes += changed;
      QVERIFY2(changed == (n % 2 == 1), qPrintable(QString("t %1 .. %2: delta %3 -> %4, %5 events")
                                                       .arg(t[i]).arg(t[i + 1]).arg(d[i]).arg(d[i + 1]).arg(n)));
    }
    QVERIFY(changes >= 2);
    // The contact flag of each sample agrees with its penetration.
    for (size_t i = 0; i < t.size(); ++i) {
      if (run_.contact_state[i] == 0) QVERIFY(d[i] <= 0.0);
      if (run_.contact_state[i] == 2) QVERIFY(d[i] > 0.0);
      if (d[i] <= 0.0) QCOMPARE(run_.contact_force_N[i], 0.0);
    }
  }

  void penetrationIsZeroAtEveryEventTime() {
    // Integrate again from the same start, with output samples at the event times of
    // a first pass: output samples do not change the steps, so the second pass reports
    // the dense-output state at exactly those instants.
    mb::System sys(st_.model);
    const double period = 60.0 / kRpm;
    const double tEnd = 2.0 * period;
    std::vector<double> eventTimes;
    std::vector<mb::ContactEvent> firstEvents;
    {
      mb::State y = sim::consistentInitialState(st_, sys);
      mb::Integrator integ(sys, st_.run.integrator);
      integ.initialiseContactStates(y);
      double t = 0.0;
      QVERIFY(integ.integrate(y, t, tEnd, {}, {}));
      firstEvents = integ.events();
      for (const auto& ev : firstEvents) eventTimes.push_back(ev.time_s);
    }
    QVERIFY(eventTimes.size() >= 6);
    mb::System sys2(st_.model);
    mb::State y = sim::consistentInitialState(st_, sys2);
    mb::Integrator integ(sys2, st_.run.integrator);
    integ.initialiseContactStates(y);
    double t = 0.0;
    std::vector<double> pen;
    QVERIFY(integ.integrate(y, t, tEnd, eventTimes, [&](double, const mb::State& ys) { pen.push_back(sys2.penetration_m(ys, 0)); }));
    QCOMPARE(integ.events().size(), firstEvents.size());
    QCOMPARE(pen.size(), eventTimes.size());
    double worst = 0.0;
    for (size_t k = 0; k < pen.size(); ++k) {
      QCOMPARE(integ.events()[k].time_s, eventTimes[k]);
      worst = std::max(worst, std::abs(pen[k]));
      QVERIFY2(std::abs(pen[k]) < 1e-12, qPrintable(QString("event %1 at t %2: delta %3 m").arg(k).arg(eventTimes[k]).arg(pen[k])));
      // The located instant lies on the new side of the switch.
      if (firstEvents[k].onset) QVERIFY(pen[k] > 0.0);
      else QVERIFY(pen[k] <= 0.0);
    }
    qInfo("%zu events, max |delta| at the located times %.3g m", pen.size(), worst);
  }
};

QTEST_APPLESS_MAIN(TestContactEventLocation)
#include "test_contact_event_location.moc"
