// Reading a study validates every field and names the offending one
// (core/study/study.h): each bad input below must throw jw::study::StudyError
// whose message carries the field's path.
#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/study/study.h"

using namespace jw;
using nlohmann::json;

namespace {

const std::string kStudy = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

json referenceDoc() {
  std::ifstream in(kStudy);
  std::ostringstream ss;
  ss << in.rdbuf();
  return study::parseStudyJson(ss.str(), kStudy);
}

// The message of the StudyError that building doc throws; empty if none is thrown.
std::string errorOf(const json& doc, std::optional<int> scheme = 2) {
  try {
    study::buildStudy(doc, scheme);
  } catch (const study::StudyError& e) {
    return e.what();
  }
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

class TestStudyValidation : public QObject {
  Q_OBJECT
 private slots:
  void referenceStudyBuildsInEveryScheme() {
    const json doc = referenceDoc();
    for (int s : {0, 1, 2, 3}) QVERIFY2(errorOf(doc, s).empty(), errorOf(doc, s).c_str());
    const auto st = study::buildStudy(doc, 1);
    QCOMPARE(st.model.clearance_joints.at(0).contact.radial_clearance_m, 1e-5);  // the scheme patch applied
  }

  void negativeClearanceNamesTheField() {
    json doc = referenceDoc();
    doc["joints"]["C"]["radial_clearance_m"] = -1e-4;
    const std::string m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.radial_clearance_m"), m.c_str());
    QVERIFY2(contains(m, "negative"), m.c_str());
  }

  void clearanceInSchemePatchIsValidatedToo() {
    json doc = referenceDoc();
    doc["schemes"]["1"]["patch"]["joints"]["C"]["radial_clearance_m"] = -1e-5;
    const std::string m = errorOf(doc, 1);
    QVERIFY2(contains(m, "joints.C.radial_clearance_m"), m.c_str());
  }

  void zeroMassNamesTheBody() {
    json doc = referenceDoc();
    doc["bodies"]["slider"]["mass_kg"] = 0.0;
    const std::string m = errorOf(doc);
    QVERIFY2(contains(m, "bodies.slider.mass_kg"), m.c_str());
  }

  void nonPositiveDefiniteInertiaNamesTheBody() {
    json doc = referenceDoc();
    doc["bodies"]["rod"]["inertia_kgm2"] = {4e-4, 4e-3, -4e-3};
    QVERIFY2(contains(errorOf(doc), "bodies.rod.inertia_kgm2"), errorOf(doc).c_str());
    // Positive diagonal but indefinite: [[1, 2, 0], [2, 1, 0], [0, 0, 1]] has eigenvalues -1, 1, 3.
    doc["bodies"]["rod"]["inertia_kgm2"] = {1.0, 1.0, 1.0, 2.0, 0.0, 0.0};
    const std::string m = errorOf(doc);
    QVERIFY2(contains(m, "bodies.rod.inertia_kgm2") && contains(m, "positive definite"), m.c_str());
  }

  void unknownContactModelNamesTheField() {
    json doc = referenceDoc();
    doc["joints"]["C"]["contact"]["elastic_model"] = "hertzian";
    std::string m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.contact.elastic_model") && contains(m, "hertzian"), m.c_str());
    doc = referenceDoc();
    doc["joints"]["C"]["contact"]["damping_model"] = "kelvin_voigt";
    m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.contact.damping_model") && contains(m, "kelvin_voigt"), m.c_str());
  }

  void coatingModelWithoutCoatingNamesTheField() {
    json doc = referenceDoc();
    doc["joints"]["C"]["contact"]["elastic_model"] = "coating_published";  // Scheme 2 has coating: null
    const std::string m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.contact.elastic_model"), m.c_str());
  }

  void jointReferencingMissingBodyNamesJointAndBody() {
    json doc = referenceDoc();
    doc["joints"]["B"]["body_j"] = "conrod";
    std::string m = errorOf(doc);
    QVERIFY2(contains(m, "joints.B.body_j") && contains(m, "conrod"), m.c_str());
    doc = referenceDoc();
    doc["joints"]["C"]["socket_body"] = "carriage";
    m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.socket_body") && contains(m, "carriage"), m.c_str());
  }

  void unknownSchemeIsRefusedListingTheKnownOnes() {
    const std::string m = errorOf(referenceDoc(), 7);
    QVERIFY2(contains(m, "schemes") && contains(m, "7") && contains(m, "0, 1, 2, 3"), m.c_str());
  }

  void misspelledFieldIsRefused() {
    json doc = referenceDoc();
    doc["bodies"]["crank"]["mass_kgg"] = 0.12;
    std::string m = errorOf(doc);
    QVERIFY2(contains(m, "bodies.crank.mass_kgg") && contains(m, "unknown field"), m.c_str());
    doc = referenceDoc();
    doc["joints"]["C"]["friction"]["coeficient"] = 0.1;
    m = errorOf(doc);
    QVERIFY2(contains(m, "joints.C.friction.coeficient"), m.c_str());
    doc = referenceDoc();
    doc["solvr"] = json::object();
    m = errorOf(doc);
    QVERIFY2(contains(m, "solvr"), m.c_str());
  }

  void malformedJsonReportsLineAndColumn() {
    // Line 3 is `  "b": ]`: the unexpected ']' is its 8th character.
    const std::string text = "{\n  \"a\": 1,\n  \"b\": ]\n}\n";
    try {
      study::parseStudyJson(text, "bad.json");
      QFAIL("no error");
    } catch (const study::StudyError& e) {
      QVERIFY2(contains(e.what(), "bad.json:3:8"), e.what());
    }
    // A missing comma: the second key "c" (line 4, columns 3-5) is where the parser stops.
    const std::string text2 = "{\n  \"a\": 1,\n  \"b\": 2\n  \"c\": 3\n}\n";
    try {
      study::parseStudyJson(text2, "bad.json");
      QFAIL("no error");
    } catch (const study::StudyError& e) {
      const std::string m = e.what();
      QVERIFY2(contains(m, "bad.json:4:3") || contains(m, "bad.json:4:4") || contains(m, "bad.json:4:5"), m.c_str());
    }
  }

  // The load-time assembly check (an R-S-S-P must assemble and turn): the
  // engine takes every joint point as given, so these used to run until the
  // integrator gave up ("diverged or too stiff").
  void jointCOffTheGuideIsRefusedNamingTheJoints() {
    json doc = referenceDoc();
    doc["joints"]["C"]["point_m"] = {0.2, 0.0, 0.01};  // 10 mm above the guide line through D = (0, 0, 0) along x
    doc["bodies"]["slider"]["position_m"] = {0.2, 0.0, 0.01};
    for (int scheme : {0, 2}) {
      const std::string m = errorOf(doc, scheme);
      QVERIFY2(contains(m, "joints.C: joint C (0.2, 0, 0.01) m is 10 mm off the guide line of joint D"), m.c_str());
      QVERIFY2(contains(m, "cannot assemble"), m.c_str());
    }
    // Within the 1e-6 m tolerance: accepted (rounding of a written point).
    doc = referenceDoc();
    doc["joints"]["C"]["point_m"] = {0.2, 0.0, 5e-7};
    QVERIFY2(errorOf(doc).empty(), errorOf(doc).c_str());
  }

  void rodTooShortForAFullRevolutionIsRefusedNamingTheJoints() {
    // C moved along the guide so that the rod B-C is 0.23 m long: enough at the
    // start (B = (0, 0.10, 0.20) is sqrt(0.05) = 0.2236 m from the guide), not at
    // the farthest crank pin, hypot(0.10, 0.12) + 0.08 = 0.236205 m away at
    // 360 - atan(0.10 / 0.12) = 320.2 deg.
    json doc = referenceDoc();
    const double xC = std::sqrt(0.23 * 0.23 - 0.05);
    doc["joints"]["C"]["point_m"] = {xC, 0.0, 0.0};
    doc["bodies"]["slider"]["position_m"] = {xC, 0.0, 0.0};
    const std::string m = errorOf(doc);
    QVERIFY2(contains(m, "joints.B: the rod from joint B to joint C is 230 mm long"), m.c_str());
    QVERIFY2(contains(m, "than the 236.205 mm from the crank pin to the guide line of joint D at crank angle 320.2 deg"),
             m.c_str());
    QVERIFY2(contains(m, "full revolution"), m.c_str());
    // The same rig free (no driver): the crank need not turn round, not refused by this check.
    doc.erase("driver");
    doc["solver"]["duration_s"] = 0.1;
    QVERIFY2(errorOf(doc).empty(), errorOf(doc).c_str());
  }

  void everyShippedStudyStillBuilds() {
    for (const std::string& path : {std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json",
                                    std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-blank.json",
                                    std::string(JW_SOURCE_DIR) + "/resources/studies/iftomm-spatial-slider-crank.json",
                                    std::string(JW_SOURCE_DIR) + "/tests/data/rig-b-scheme2-steady-cycle/study.json"}) {
      const json doc = study::parseStudyJson([&] {
        std::ifstream in(path);
        std::ostringstream ss;
        ss << in.rdbuf();
        return ss.str();
      }(), path);
      QVERIFY2(errorOf(doc, std::nullopt).empty(), (path + ": " + errorOf(doc, std::nullopt)).c_str());
      for (const auto& s : study::listSchemes(doc))
        QVERIFY2(errorOf(doc, s.id).empty(), (path + ": " + errorOf(doc, s.id)).c_str());
    }
  }

  void missingStudyFileIsAStudyError() {
    try {
      study::loadStudyFile("/nonexistent/study.json", 2);
      QFAIL("no error");
    } catch (const study::StudyError& e) {
      QVERIFY(contains(e.what(), "/nonexistent/study.json"));
    }
  }
};

QTEST_APPLESS_MAIN(TestStudyValidation)
#include "test_study_validation.moc"
