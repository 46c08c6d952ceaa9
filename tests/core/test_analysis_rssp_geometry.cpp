// core/study/rssp_geometry: regenerating the RSSP assembly for the nominal
// geometry reproduces the reference study exactly; a changed crank length
// gives an assembly the engine accepts, with the closed-form slider position.
#include <QtTest>

#include <fstream>

#include "core/rssp/rssp_closed_form.h"
#include "core/study/rssp_geometry.h"
#include "core/study/study.h"

using nlohmann::json;

class TestRsspGeometry : public QObject {
  Q_OBJECT
  json doc() {
    std::ifstream in(std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return jw::study::parseStudyJson(text);
  }
  static void same(const json& a, const json& b, const std::string& path) {
    if (a.is_number() && b.is_number()) {
      if (std::abs(a.get<double>() - b.get<double>()) > 1e-12) QFAIL(("differs at " + path).c_str());
      return;
    }
    if (a.is_object()) {
      QVERIFY2(b.is_object() && a.size() == b.size(), path.c_str());
      for (auto it = a.begin(); it != a.end(); ++it) same(it.value(), b.at(it.key()), path + "." + it.key());
      return;
    }
    if (a.is_array()) {
      QVERIFY2(b.is_array() && a.size() == b.size(), path.c_str());
      for (std::size_t i = 0; i < a.size(); ++i) same(a[i], b[i], path + "[" + std::to_string(i) + "]");
      return;
    }
    QVERIFY2(a == b, path.c_str());
  }
 private slots:
  void nominalReproducesReference() {
    const json s = doc();
    const auto g = jw::study::readRsspGeometry(s);
    QCOMPARE(g.crank_length_m, 0.08);
    QCOMPARE(g.rod_length_m, 0.30);
    same(s, jw::study::applyRsspAssembly(s, g), "study");
  }
  void longerCrankMatchesClosedForm() {
    const json s = doc();
    auto g = jw::study::readRsspGeometry(s);
    g.crank_length_m += 1e-3;
    const json t = jw::study::applyRsspAssembly(s, g);
    const auto st = jw::study::buildStudy(t, 0);  // validates
    QVERIFY(std::abs(t["joints"]["C"]["point_m"][0].get<double>() - jw::rssp::sliderKinematics(g, 0.0, 0.0).x_m) < 1e-12);
    // read back: the same geometry
    const auto back = jw::study::readRsspGeometry(st.resolved);
    QVERIFY(std::abs(back.crank_length_m - g.crank_length_m) < 1e-12);
    QVERIFY(std::abs(back.crank_angle_offset_rad) < 1e-12);
  }
};

QTEST_GUILESS_MAIN(TestRsspGeometry)
#include "test_analysis_rssp_geometry.moc"
