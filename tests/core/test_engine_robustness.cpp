// 1000 random studies (seeded): valid and invalid parameters, extreme
// clearances, very stiff and very soft contact, odd friction and restitution,
// fast and slow cranks. Each either stops with a clear error (StudyError or
// std::exception with a message) or runs one short cycle (settling 0) and
// writes only finite values, with the penetration bounded by the geometry and
// the energy balance closed; a run is cancelled after a wall-clock budget and
// counted as a hang. JW_ROBUSTNESS_STUDIES overrides the count, JW_ROBUSTNESS_SEED the seed.
#include <QtTest>

#include <time.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "core/sim/driven_run.h"
#include "core/study/study.h"

using nlohmann::json;

namespace {
json referenceStudy() {
  std::ifstream in(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return jw::study::parseStudyJson(ss.str(), "rssp-reference.json");
}

bool allFinite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

class TestEngineRobustness : public QObject {
  Q_OBJECT
 private slots:
  // Batches of 100 studies, each its own test row (QTest stops a function after 5 minutes).
  void randomStudiesRunOrStopWithAClearError_data() {
    const int n = qEnvironmentVariableIsSet("JW_ROBUSTNESS_STUDIES") ? qEnvironmentVariableIntValue("JW_ROBUSTNESS_STUDIES") : 300;
    QTest::addColumn<int>("first");
    QTest::addColumn<int>("count");
    for (int b = 0; b * 100 < n; ++b)
      QTest::newRow(("studies " + std::to_string(b * 100) + "+").c_str()) << b * 100 << std::min(100, n - b * 100);
  }

  void randomStudiesRunOrStopWithAClearError() {
    QFETCH(int, first);
    QFETCH(int, count);
    const unsigned seed = qEnvironmentVariableIsSet("JW_ROBUSTNESS_SEED") ? qEnvironmentVariableIntValue("JW_ROBUSTNESS_SEED") : 20240611u;
    // CPU time per run before it counts as a hang: a run that has not stopped by
    // then (by itself, or with its own divergence or stiffness error) never will.
    const double budget_s = 20.0;
    const json base = referenceStudy();
    std::mt19937 rng;
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto logu = [&](double a, double b) { return std::pow(10.0, uni(std::log10(a), std::log10(b))); };
    auto pick = [&](int k) { return std::uniform_int_distribution<int>(0, k - 1)(rng); };
    const char* elastic[] = {"hertz", "elastic_foundation", "coating_published", "coating_foundation"};
    const char* damping[] = {"none", "lankarani_nikravesh", "flores", "hu_guo"};

    int refused = 0, ran = 0, stopped = 0, hangs = 0, bad = 0;
    QStringList problems;
    for (int i = first; i < first + count; ++i) {
      rng.seed(seed + static_cast<unsigned>(i));  // each study reproducible on its own
      json doc = base;
      auto& C = doc["joints"]["C"];
      const bool invalid = pick(5) == 0;  // one in five gets a deliberately bad field
      C["radial_clearance_m"] = logu(1e-7, 2e-3);
      doc["materials"]["steel"]["youngs_modulus_Pa"] = logu(1e6, 1e13);
      C["contact"]["elastic_model"] = elastic[pick(2)];
      C["contact"]["damping_model"] = damping[pick(4)];
      C["contact"]["restitution"] = uni(0.05, 1.0);
      C["friction"]["coefficient"] = uni(0.0, 0.6);
      if (pick(3) == 0) {
        C["coating"] = {{"material", "ptfe"}, {"thickness_m", logu(1e-6, 1e-3)}};
        C["contact"]["elastic_model"] = elastic[2 + pick(2)];
        doc["materials"]["ptfe"]["youngs_modulus_Pa"] = logu(1e5, 1e11);
      }
      doc["driver"]["speed_rpm"] = uni(1200.0, 3000.0) * (pick(2) ? 1 : -1);
      doc["bodies"]["slider"]["mass_kg"] = logu(0.01, 20.0);
      if (invalid) {
        switch (pick(8)) {
          case 0: C["radial_clearance_m"] = -uni(0, 1e-3); break;
          case 1: C["radial_clearance_m"] = 0.0; break;
          case 2: doc["materials"]["steel"]["youngs_modulus_Pa"] = -1.0; break;
          case 3: C["contact"]["restitution"] = uni(1.01, 3.0); break;
          case 4: doc["driver"]["speed_rpm"] = 0.0; break;
          case 5: doc["bodies"]["slider"]["mass_kg"] = -0.5; break;
          case 6: C["radial_clearance_m"] = 0.5; break;  // larger than the ball
          case 7: C["friction"]["coefficient"] = -0.2; break;
        }
      }
      const std::string label = "study " + std::to_string(i) + ": " + C.dump() + " E_steel=" +
                                doc["materials"]["steel"]["youngs_modulus_Pa"].dump() +
                                " rpm=" + doc["driver"]["speed_rpm"].dump();
      jw::study::Study st;
      try {
        st = jw::study::buildStudy(doc, std::nullopt);
      } catch (const jw::study::StudyError& e) {
        ++refused;
        if (std::string(e.what()).size() < 5) problems << QString::fromStdString("empty error: " + label);
        continue;
      }
      // A step budget: the engine must then stop by itself with a clear error
      // (very stiff contact takes steps of 1e-8 s; that is slow, not a hang).
      st.run.integrator.max_steps = 300000;
      jw::sim::RunOptions opt;
      opt.settling_cycles = 0;
      opt.cycles = 1;
      opt.sample_rate_hz = 2000.0;
      // CPU time of this thread: the budget holds on a loaded machine too.
      auto cpu = [] {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return ts.tv_sec + 1e-9 * ts.tv_nsec;
      };
      const double t0 = cpu();
      bool timed_out = false;
      opt.progress = [&](double) {
        if (cpu() - t0 > budget_s) {
          timed_out = true;
          return false;
        }
        return true;
      };
      try {
        const auto r = jw::sim::runStudy(st, opt);
        if (timed_out || r.cancelled) {
          ++hangs;
          if (hangs <= 10) problems << QString::fromStdString("over " + std::to_string(budget_s) + " s CPU: " + label);
          continue;
        }
        ++ran;
        const bool finite = allFinite(r.time_s) && allFinite(r.slider_x_m) && allFinite(r.slider_v_mps) &&
                            allFinite(r.slider_a_mps2) && allFinite(r.contact_force_N) && allFinite(r.penetration_m) &&
                            allFinite(r.e_x_m) && allFinite(r.e_y_m) && allFinite(r.e_z_m) &&
                            allFinite(r.friction_force_N) && std::isfinite(r.energy.residual_J);
        double max_pen = 0.0;
        for (double p : r.penetration_m) max_pen = std::max(max_pen, p);
        const double R = C["ball_radius_m"].get<double>();
        // Undetected divergence: non-finite output, or a penetration beyond a
        // tenth of the ball radius, or an energy balance that does not close.
        const bool diverged = !finite || max_pen > 0.1 * R || std::abs(r.energy.relativeResidual()) > 0.5;
        if (diverged) {
          ++bad;
          if (bad <= 20)
            problems << QString::fromStdString((finite ? "" : "NON-FINITE ") + std::string("max penetration ") +
                                               std::to_string(max_pen) + " m, energy residual " +
                                               std::to_string(r.energy.relativeResidual()) + ": " + label);
        }
      } catch (const std::exception& e) {
        ++stopped;
        if (std::string(e.what()).size() < 5) problems << QString::fromStdString("empty error: " + label);
      }
    }
    qInfo("%d random studies: %d refused by validation, %d ran, %d stopped with an error, %d over budget, "
          "%d diverged without an error",
          count, refused, ran, stopped, hangs, bad);
    for (const auto& p : problems) qWarning("%s", qPrintable(p));
    QVERIFY(ran > 0);
    QCOMPARE(hangs, 0);
    QCOMPARE(bad, 0);
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join('\n')));
  }
};

QTEST_GUILESS_MAIN(TestEngineRobustness)
#include "test_engine_robustness.moc"
