// Geometry -> study (core/study/rssp_geometry_edit.h): withRsspGeometry is the
// inverse of readRsspGeometry, in the reference study's own convention (it
// reproduces the reference's bodies and joints from the reference's geometry,
// and rig B's hand-written study from rig B's numbers), it refuses a rig that
// cannot assemble with the reason, and a rig built by it from the reference
// study runs, through the engine's ideal-joint scheme 0, on the closed form.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/rssp/rssp_closed_form.h"
#include "core/sim/driven_run.h"
#include "core/study/rssp_geometry.h"
#include "core/study/rssp_geometry_edit.h"
#include "core/study/study.h"
#include "tests/core/other_rig.h"

using namespace jw;
using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

json load(const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return study::parseStudyJson(text, path);
}
json reference() { return load(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json"); }
json rigB() { return load(std::string(JW_TEST_DATA_DIR) + "/rig-b-scheme2-steady-cycle/study.json"); }

// The other rig of the brief (rig B's drawing): crank 0.07 m, rod 0.28 m, pivot (0, 0.09, 0.11) m.
rssp::RsspGeometry rigBGeometry() { return testing::otherRigGeometry(); }

// The first difference between two JSON values beyond tol (absolute, numbers); "" if none.
std::string firstDifference(const json& a, const json& b, double tol, const std::string& at = "") {
  if (a.is_number() && b.is_number())
    return std::abs(a.get<double>() - b.get<double>()) <= tol ? "" : at + ": " + a.dump() + " vs " + b.dump();
  if (a.type() != b.type()) return at + ": " + a.dump() + " vs " + b.dump();
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return at + "/" + k + ": missing on the right";
      if (auto d = firstDifference(v, b.at(k), tol, at + "/" + k); !d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return at + "/" + k + ": missing on the left";
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return at + ": sizes differ";
    for (size_t i = 0; i < a.size(); ++i)
      if (auto d = firstDifference(a[i], b[i], tol, at + "/" + std::to_string(i)); !d.empty()) return d;
    return "";
  }
  return a == b ? "" : at + ": " + a.dump() + " vs " + b.dump();
}

// Geometric fields of a study: what withRsspGeometry may rewrite.
json geometryOf(const json& s) {
  json out;
  for (const char* b : {"crank", "rod", "slider"})
    for (const char* k : {"position_m", "x_axis", "y_axis"}) out["bodies"][b][k] = s["bodies"][b][k];
  for (const char* j : {"A", "B", "C", "D"}) {
    out["joints"][j]["point_m"] = s["joints"][j]["point_m"];
    if (s["joints"][j].contains("axis")) out["joints"][j]["axis"] = s["joints"][j]["axis"];
  }
  return out;
}

std::string sameGeometry(const rssp::RsspGeometry& a, const rssp::RsspGeometry& b, double tol) {
  const std::pair<const char*, double> d[] = {
      {"crank_pivot_x_m", a.crank_pivot_x_m - b.crank_pivot_x_m},   {"crank_pivot_y_m", a.crank_pivot_y_m - b.crank_pivot_y_m},
      {"crank_pivot_z_m", a.crank_pivot_z_m - b.crank_pivot_z_m},   {"crank_length_m", a.crank_length_m - b.crank_length_m},
      {"rod_length_m", a.rod_length_m - b.rod_length_m},            {"guide_offset_y_m", a.guide_offset_y_m - b.guide_offset_y_m},
      {"guide_offset_z_m", a.guide_offset_z_m - b.guide_offset_z_m},
      {"crank_angle_offset_rad", a.crank_angle_offset_rad - b.crank_angle_offset_rad}};
  for (const auto& [name, v] : d)
    if (!(std::abs(v) <= tol)) return std::string(name) + " differs by " + std::to_string(v);
  return "";
}

std::string refusalOf(const json& s, const rssp::RsspGeometry& g) {
  try {
    (void)study::withRsspGeometry(s, g);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

class TestRsspGeometryEdit : public QObject {
  Q_OBJECT

 private slots:
  void referenceGeometryReproducesTheReferenceStudy() {
    const json ref = reference();
    const rssp::RsspGeometry g = study::readRsspGeometry(ref);
    const json t = study::withRsspGeometry(ref, g);
    // The study's own convention: bodies and joints as the file has them (its 15-digit axes).
    const std::string d = firstDifference(geometryOf(t), geometryOf(ref), 1e-12);
    QVERIFY2(d.empty(), d.c_str());
    // Everything else untouched.
    json rest = t, refRest = ref;
    for (json* x : {&rest, &refRest}) {
      for (const char* b : {"crank", "rod", "slider"})
        for (const char* k : {"position_m", "x_axis", "y_axis"}) (*x)["bodies"][b].erase(k);
      for (const char* j : {"A", "B", "C", "D"}) {
        (*x)["joints"][j].erase("point_m");
        (*x)["joints"][j].erase("axis");
      }
    }
    QVERIFY(rest == refRest);
    const std::string back = sameGeometry(study::readRsspGeometry(t), g, 1e-12);
    QVERIFY2(back.empty(), back.c_str());
    QVERIFY(study::rsspClosureError_m(t) < 1e-12);
  }

  void rigBFromTheReferenceIsRigBsHandWrittenStudy() {
    const rssp::RsspGeometry g = rigBGeometry();
    const json t = study::withRsspGeometry(reference(), g);
    const std::string back = sameGeometry(study::readRsspGeometry(t), g, 1e-12);
    QVERIFY2(back.empty(), back.c_str());
    // By hand: C on the guide at x = sqrt(L^2 - yB^2 - zB^2) with B = (0, 0.09, 0.18).
    const double xC = std::sqrt(0.28 * 0.28 - 0.09 * 0.09 - 0.18 * 0.18);
    QVERIFY(std::abs(t["joints"]["C"]["point_m"][0].get<double>() - xC) < 1e-15);
    QVERIFY(std::abs(t["bodies"]["rod"]["position_m"][0].get<double>() - 0.5 * xC) < 1e-15);
    // rig B's study was written by hand for the same drawing: same assembly.
    const std::string d = firstDifference(geometryOf(t), geometryOf(rigB()), 1e-12);
    QVERIFY2(d.empty(), d.c_str());
    // Masses and inertias stay the reference's.
    QCOMPARE(t["bodies"]["slider"]["mass_kg"].get<double>(), 2.0);
    QCOMPARE(t["bodies"]["rod"]["inertia_kgm2"], reference()["bodies"]["rod"]["inertia_kgm2"]);
    // And it builds in every scheme (the load-time assembly check included).
    for (int s : {0, 1, 2, 3}) (void)study::buildStudy(t, s);
  }

  void rotatedOffsetAndInitialAngleRoundTrip() {
    rssp::RsspGeometry g = rigBGeometry();
    g.crank_pivot_x_m = 0.005;
    g.guide_offset_y_m = -0.004;
    g.guide_offset_z_m = 0.01;
    g.crank_angle_offset_rad = 10.0 * kDeg;
    for (double initial_deg : {0.0, 30.0, 200.0, -75.0}) {
      const json t = study::withRsspGeometry(reference(), g, initial_deg);
      QCOMPARE(t["driver"]["initial_angle_deg"].get<double>(), initial_deg);
      const std::string back = sameGeometry(study::readRsspGeometry(t), g, 1e-12);
      QVERIFY2(back.empty(), (std::to_string(initial_deg) + " deg: " + back).c_str());
      // Independently: B where a crank at 10 deg + initial puts it, the rod's length from B to C.
      const double phi = (10.0 + initial_deg) * kDeg;
      const json& B = t["joints"]["B"]["point_m"];
      const json& C = t["joints"]["C"]["point_m"];
      QVERIFY(std::abs(B[1].get<double>() - (0.09 - 0.07 * std::sin(phi))) < 1e-15);
      QVERIFY(std::abs(B[2].get<double>() - (0.11 + 0.07 * std::cos(phi))) < 1e-15);
      const double L = std::hypot(C[0].get<double>() - B[0].get<double>(), C[1].get<double>() - B[1].get<double>(),
                                  C[2].get<double>() - B[2].get<double>());
      QVERIFY(std::abs(L - 0.28) < 1e-15);
      QCOMPARE(C[1].get<double>(), -0.004);
      QCOMPARE(C[2].get<double>(), 0.01);
      QVERIFY(study::rsspClosureError_m(t) < 1e-12);
      (void)study::buildStudy(t, 2);
    }
  }

  void refusalsNameTheFieldAndWhy() {
    const json ref = reference();
    rssp::RsspGeometry g = study::readRsspGeometry(ref);
    // Too short already at the initial angle: B = (0, 0.10, 0.20) is sqrt(0.05) = 0.223607 m from the guide.
    g.rod_length_m = 0.05;
    std::string m = refusalOf(ref, g);
    QVERIFY2(contains(m, "rod length 0.05 m is shorter than the 0.223607 m from the crank pin to the guide at the initial "
                         "crank angle 0 deg: the rig cannot assemble"),
             m.c_str());
    // Long enough at the initial angle (0.2236 m), not at the farthest crank pin:
    // |A - guide| + r = hypot(0.10, 0.12) + 0.08 = 0.236205 m, crank along -(A - guide),
    // at 360 - atan(0.10 / 0.12) = 320.194 deg (the slider's inner dead centre, docs/model.md).
    g.rod_length_m = 0.23;
    m = refusalOf(ref, g);
    QVERIFY2(contains(m, "rod length 0.23 m is shorter than the 0.236205 m from the crank pin to the guide at 320.194 deg"),
             m.c_str());
    QVERIFY2(contains(m, "cannot assemble"), m.c_str());
    // Just reaching: locks there.
    g.rod_length_m = std::hypot(0.10, 0.12) + 0.08 + 0.5e-6;
    m = refusalOf(ref, g);
    QVERIFY2(contains(m, "by less than 0.001 mm") && contains(m, "lock"), m.c_str());
    g.rod_length_m = 0.30;
    g.crank_length_m = 0.0;
    m = refusalOf(ref, g);
    QVERIFY2(contains(m, "crank length 0 m must be positive"), m.c_str());
    g.crank_length_m = 0.08;
    g.crank_pivot_y_m = std::numeric_limits<double>::quiet_NaN();
    m = refusalOf(ref, g);
    QVERIFY2(contains(m, "crank pivot y") && contains(m, "not a finite number"), m.c_str());
    // Nothing of the study is changed by a refusal (it is returned, not edited in place).
    QVERIFY(ref == reference());
  }

  void rigBBuiltFromTheReferenceRunsOnTheClosedForm() {
    const rssp::RsspGeometry g = rigBGeometry();
    json s = study::buildStudy(study::withRsspGeometry(reference(), g), 0).resolved;
    s["solver"]["relative_tolerance"] = 1e-8;  // the engine's own error far below what is checked
    const study::Study st = study::buildStudy(s, std::nullopt);
    sim::RunOptions opt;
    opt.settling_cycles = 0;
    opt.cycles = 1;
    opt.sample_rate_hz = 1000.0;
    const sim::RunResult r = sim::runStudy(st, opt);
    QCOMPARE(r.time_s.size(), size_t(1000));  // 1 s at 60 r/min, 1 kHz
    QVERIFY(r.events.empty());
    double dx = 0.0;
    for (size_t i = 0; i < r.time_s.size(); ++i)
      dx = std::max(dx, std::abs(r.slider_x_m[i] - rssp::sliderKinematics(g, r.crank_angle_deg[i] * kDeg, 0.0).x_m));
    qInfo("rig B from the reference: max |x - x_closed| = %.3g m", dx);
    QVERIFY2(dx <= 1e-9, qPrintable(QString::number(dx)));
    // Not the reference rig's curve: the comparison can tell the two apart.
    double dxRef = 0.0;
    for (size_t i = 0; i < r.time_s.size(); ++i)
      dxRef = std::max(dxRef, std::abs(r.slider_x_m[i] -
                                       rssp::sliderKinematics(rssp::RsspGeometry{}, r.crank_angle_deg[i] * kDeg, 0.0).x_m));
    QVERIFY(dxRef > 1e-3);
  }
};

QTEST_APPLESS_MAIN(TestRsspGeometryEdit)
#include "test_rssp_geometry_edit.moc"
