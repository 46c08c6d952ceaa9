// The curves the loop-closure analysis stores with its numbers
// (ExplainReport::curves): on the cheapest synthetic case of the analysis tests
// (Scheme 0, ideal joints, an undeclared 2nd-order drive speed ripple of 3 %),
// the residual over the stored crank cycle has the RMS the report states, the
// refitted model differs from the nominal one, the ripple's line is marked,
// and the curves survive toJson/fromJson.
#include "test_analysis_common.h"  // first: it brings QtTest, before the standard headers (moc)

#include <numbers>
#include <optional>

using nlohmann::json;
using namespace jwtest;

namespace {

double rmsOfDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.empty() ? 0.0 : std::sqrt(s / a.size());
}

}  // namespace

class TestLoopClosureCurves : public QObject {
  Q_OBJECT
  std::optional<CaseResult> r_;
  double crank_hz_ = 0;

 private slots:
  void initTestCase() {
    json e = {{"driver", {{"type", "speed_harmonics_of_angle"},
                          {"harmonics", json::array({{{"order", 2}, {"relative_amplitude", 0.03}, {"phase_deg", 40.0}}})}}}};
    r_ = runCase("ripple, for the curves", 0, e);
    const auto st = jw::study::buildStudy(referenceStudy(), 0);
    QVERIFY(st.model.driver);
    crank_hz_ = std::abs(st.model.driver->speed_radps) / (2.0 * std::numbers::pi);
    QCOMPARE(r_->report.effects.size(), std::size_t(1));  // the ripple is claimed (test_analysis_scheme0 checks its values)
  }

  void oneCycleAndOneSpectrum() {
    const auto& c = r_->report.curves;
    QVERIFY(!c.empty());
    const std::size_t n = c.angle_deg.size();
    QVERIFY(n >= 360);
    for (const auto* v : {&c.measured_mean_mps2, &c.measured_spread_mps2, &c.nominal_mps2, &c.refitted_mps2})
      QCOMPARE(v->size(), n);
    QVERIFY(c.angle_deg.front() >= 0.0 && c.angle_deg.back() < 360.0);
    for (std::size_t i = 1; i < n; ++i) QVERIFY(c.angle_deg[i] > c.angle_deg[i - 1]);
    for (double s : c.measured_spread_mps2) QVERIFY(s >= 0.0);
    const std::size_t m = c.frequency_hz.size();
    QVERIFY(m >= 100);
    QCOMPARE(c.spectrum_before_mps2.size(), m);
    QCOMPARE(c.spectrum_after_mps2.size(), m);
    QVERIFY(c.frequency_hz.front() > 0.0);
    for (std::size_t i = 1; i < m; ++i) QVERIFY(c.frequency_hz[i] > c.frequency_hz[i - 1]);
    QVERIFY(c.frequency_hz.back() > 100.0 * crank_hz_);  // far beyond the crank orders the fit uses
  }

  // The picture and the numbers agree: the RMS over the stored cycle of
  // (measured mean - model) is the cycle-averaged RMS the report states, before
  // (nominal) and after (refitted). Tolerance, on the squares: where the model
  // predicts the phase both are the same sum (Parseval), apart from the curve
  // keeping M of the N grid points (relative error of a mean square of M
  // noise-like samples sqrt(2/M); 4 of those); in the bands whose phase the model
  // cannot predict the report compares the power per revolution, the curve the
  // samples, which differ by at most the cycle-averaged noise, the simulated
  // cycle-to-cycle variation (up to 4 times its power: such a band's content is
  // below 4 times its variation) and the model-form floor, all three reported.
  void residualRmsIsTheReportedOne() {
    const auto& rep = r_->report;
    const auto& c = rep.curves;
    const double M = static_cast<double>(c.angle_deg.size());
    const double floors2 = std::pow(rep.cycle_noise_floor_mps2, 2) + 4.0 * std::pow(rep.cycle_variability_mps2, 2) +
                           std::pow(rep.model_form_floor_mps2, 2);
    auto check = [&](const char* what, double curve, double reported) {
      const double tol2 = 4.0 * std::sqrt(2.0 / M) * std::max(curve * curve, reported * reported) + floors2;
      qInfo() << what << "curve RMS" << curve << "reported" << reported << "tolerance on the squares" << tol2;
      QVERIFY2(std::abs(curve * curve - reported * reported) <= tol2, what);
    };
    const double before = rmsOfDifference(c.measured_mean_mps2, c.nominal_mps2);
    const double after = rmsOfDifference(c.measured_mean_mps2, c.refitted_mps2);
    check("before (nominal)", before, rep.cycle_rms_before_mps2);
    check("after (refitted)", after, rep.cycle_rms_after_mps2);
    QVERIFY(after < 0.5 * before);  // the claimed ripple is what the residual was
  }

  void refittedDiffersFromNominal() {
    const auto& rep = r_->report;
    const auto& c = rep.curves;
    // The claimed ripple changes the model by far more than the noise of the cycle average.
    QVERIFY(rmsOfDifference(c.nominal_mps2, c.refitted_mps2) > 3.0 * rep.cycle_noise_floor_mps2);
  }

  void rippleLineIsMarked() {
    const auto& c = r_->report.curves;
    bool found = false;
    for (const auto& l : c.lines)
      if (l.found && std::abs(l.frequency_hz - 2.0 * crank_hz_) < 1e-6 * crank_hz_) found = true;
    QVERIFY(found);  // order 2 of the crank frequency
    for (const auto& l : c.lines) QVERIFY(!l.label.empty());
  }

  void jsonRoundTrips() {
    const auto& c = r_->report.curves;
    const json j = c.toJson();
    QVERIFY(r_->json.contains("curves"));
    QCOMPARE(r_->json["curves"], j);  // what ExplainReport::toJson stores
    const auto back = jw::analysis::LoopClosureCurves::fromJson(json::parse(j.dump()));
    QCOMPARE(back.toJson(), j);
    auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)  // 6 significant digits stored: half a unit of the 6th, 5e-6
        if (std::abs(a[i] - b[i]) > 5e-6 * std::abs(a[i]) + 1e-300) return false;
      return true;
    };
    QVERIFY(same(back.angle_deg, c.angle_deg));
    QVERIFY(same(back.measured_mean_mps2, c.measured_mean_mps2));
    QVERIFY(same(back.measured_spread_mps2, c.measured_spread_mps2));
    QVERIFY(same(back.nominal_mps2, c.nominal_mps2));
    QVERIFY(same(back.refitted_mps2, c.refitted_mps2));
    QVERIFY(same(back.frequency_hz, c.frequency_hz));
    QVERIFY(same(back.spectrum_before_mps2, c.spectrum_before_mps2));
    QVERIFY(same(back.spectrum_after_mps2, c.spectrum_after_mps2));
    QCOMPARE(back.lines.size(), c.lines.size());
    for (std::size_t i = 0; i < c.lines.size(); ++i) {
      QCOMPARE(back.lines[i].label, c.lines[i].label);
      QCOMPARE(back.lines[i].found, c.lines[i].found);
    }
  }

  void fromJsonIsTolerant() {
    using jw::analysis::LoopClosureCurves;
    QVERIFY(LoopClosureCurves::fromJson(json()).empty());
    QVERIFY(LoopClosureCurves::fromJson(json::object()).empty());
    const auto c = LoopClosureCurves::fromJson({{"angle_deg", {0.0, 180.0}}, {"lines", {{{"label", "x"}}, 3}}, {"nominal_mps2", "?"}});
    QCOMPARE(c.angle_deg.size(), std::size_t(2));
    QVERIFY(c.measured_mean_mps2.empty() && c.nominal_mps2.empty() && c.frequency_hz.empty());
    QCOMPARE(c.lines.size(), std::size_t(1));
    QCOMPARE(c.lines[0].frequency_hz, 0.0);
    QVERIFY(!c.lines[0].found);
  }
};

QTEST_GUILESS_MAIN(TestLoopClosureCurves)
#include "test_loop_closure_curves.moc"
