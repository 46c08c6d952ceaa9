// The mechanism drawn by the 3D view (core/rssp/mechanism_pose.h), against
// hand-computed positions: for the reference rig and for a rig of other
// dimensions (crank 0.07 m, rod 0.28 m, pivot (0, 0.09, 0.11) m, written into
// the reference study with withRsspGeometry) the crank pin is a crank length
// from A, the rod end a rod length from the pin, joint C on the guide line at
// the closed form's x (and at x = sqrt(L^2 - yB^2 - zB^2) worked out by hand at
// a few angles); with a stored sample the slider is the sample's and the ball
// sits factor * e from the socket; the sensor rides on the slider.
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/rssp/mechanism_pose.h"
#include "core/rssp/rssp_closed_form.h"
#include "core/study/mechanism_layout.h"
#include "core/study/rssp_geometry_edit.h"
#include "core/study/study.h"
#include "tests/core/other_rig.h"

using namespace jw;
using math::Vec3;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kReference = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";

nlohmann::json referenceResolved(int scheme) { return study::loadStudyFile(kReference, scheme).resolved; }

nlohmann::json otherRigResolved() {
  const rssp::RsspGeometry g = testing::otherRigGeometry();
  const nlohmann::json doc = study::withRsspGeometry(study::parseStudyJson(
      [] {
        std::ifstream in(kReference);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      }(),
      kReference), g);
  return study::buildStudy(doc, 2).resolved;
}

void checkIdealLoop(const rssp::MechanismLayout& l, double r_m, double L_m, const Vec3& A) {
  for (int k = 0; k < 360; k += 7) {
    const double th = k * kDeg;
    const rssp::MechanismPose p = rssp::mechanismPose(l, th, std::nullopt, 100.0);
    QVERIFY((p.pivot_A - A).norm() < 1e-12);
    QCOMPARE_LE(std::abs((p.crank_pin_B - p.pivot_A).norm() - r_m), 1e-12);
    QCOMPARE_LE(std::abs((p.rod_C - p.rod_B).norm() - L_m), 1e-12);
    QVERIFY((p.rod_B - p.crank_pin_B).norm() < 1e-15);
    // Joint C on the guide line (along x through (0, 0, 0) for both rigs).
    QCOMPARE_LE(std::hypot(p.slider_C.y(), p.slider_C.z()), 1e-15);
    QCOMPARE_LE(std::abs(p.slider_x_m - rssp::sliderKinematics(l.geometry, th, 0.0).x_m), 1e-15);
    QCOMPARE_LE(std::abs(p.slider_C.x() - p.slider_x_m), 1e-15);
    // Ideal: no gap however magnified.
    QVERIFY((p.ball_centre - p.socket_centre).norm() < 1e-15);
    QVERIFY(p.guide_from.x() < p.slider_x_m && p.slider_x_m < p.guide_to.x());
  }
}
}  // namespace

class TestMechanismPose : public QObject {
  Q_OBJECT
 private slots:
  void referenceRigClosesAtHandValues() {
    const rssp::MechanismLayout l = study::readMechanismLayout(referenceResolved(2));
    checkIdealLoop(l, 0.08, 0.30, Vec3(0.0, 0.10, 0.12));
    // theta 0: B = (0, 0.10, 0.20), x = sqrt(0.09 - 0.01 - 0.04) = 0.2 (the study's joint C).
    rssp::MechanismPose p = rssp::mechanismPose(l, 0.0);
    QVERIFY((p.crank_pin_B - Vec3(0.0, 0.10, 0.20)).norm() < 1e-12);
    QCOMPARE_LE(std::abs(p.slider_x_m - 0.2), 1e-12);
    // theta 90: B = (0, 0.02, 0.12), x = sqrt(0.09 - 0.0004 - 0.0144) = sqrt(0.0752).
    p = rssp::mechanismPose(l, 90.0 * kDeg);
    QVERIFY((p.crank_pin_B - Vec3(0.0, 0.02, 0.12)).norm() < 1e-12);
    QCOMPARE_LE(std::abs(p.slider_x_m - std::sqrt(0.0752)), 1e-12);
  }

  void otherRigClosesAtHandValues() {
    const rssp::MechanismLayout l = study::readMechanismLayout(otherRigResolved());
    QCOMPARE_LE(std::abs(l.geometry.crank_length_m - 0.07), 1e-12);
    checkIdealLoop(l, 0.07, 0.28, Vec3(0.0, 0.09, 0.11));
    // theta 0: B = (0, 0.09, 0.18), x = sqrt(0.0784 - 0.0081 - 0.0324) = sqrt(0.0379).
    rssp::MechanismPose p = rssp::mechanismPose(l, 0.0);
    QVERIFY((p.crank_pin_B - Vec3(0.0, 0.09, 0.18)).norm() < 1e-12);
    QCOMPARE_LE(std::abs(p.slider_x_m - std::sqrt(0.0379)), 1e-12);
    // theta 180: B = (0, 0.09, 0.04), x = sqrt(0.0784 - 0.0081 - 0.0016) = sqrt(0.0687).
    p = rssp::mechanismPose(l, 180.0 * kDeg);
    QVERIFY((p.crank_pin_B - Vec3(0.0, 0.09, 0.04)).norm() < 1e-12);
    QCOMPARE_LE(std::abs(p.slider_x_m - std::sqrt(0.0687)), 1e-12);
  }

  void storedSampleMagnifiesTheGap() {
    const rssp::MechanismLayout l = study::readMechanismLayout(referenceResolved(2));
    QCOMPARE(l.clearance.joint, 'C');
    QVERIFY(l.clearance.ball_on_rod);
    const rssp::RunSample s{0.2345, Vec3(1.0e-4, -5.0e-5, 2.0e-5)};
    for (double factor : {1.0, 10.0, 100.0}) {
      const rssp::MechanismPose p = rssp::mechanismPose(l, 30.0 * kDeg, s, factor);
      QCOMPARE(p.clearance_joint, 'C');
      QCOMPARE(p.slider_x_m, 0.2345);
      QVERIFY((p.socket_centre - Vec3(0.2345, 0.0, 0.0)).norm() < 1e-15);  // on the slider, at C
      QVERIFY((p.ball_centre - p.socket_centre - factor * s.e_m).norm() < 1e-15);
      QVERIFY((p.rod_C - p.ball_centre).norm() < 1e-15);  // the rod carries the ball
      // Socket drawn as ball radius 10 mm plus the 0.25 mm clearance magnified.
      QCOMPARE_LE(std::abs(p.socket_radius_m - (0.010 + factor * 0.00025)), 1e-15);
      QCOMPARE_LE(std::abs(p.ball_radius_m - 0.010), 1e-15);
    }
  }

  void idealSchemeHasNoClearanceJoint() {
    const rssp::MechanismLayout l = study::readMechanismLayout(referenceResolved(0));
    QCOMPARE(l.clearance.joint, char(0));
    const rssp::MechanismPose p = rssp::mechanismPose(l, 1.0, rssp::RunSample{0.25, Vec3(1e-3, 0, 0)}, 100.0);
    QVERIFY((p.rod_C - p.slider_C).norm() < 1e-15);
  }

  void sensorRidesOnTheSliderAlongTheGuide() {
    const rssp::MechanismLayout l = study::readMechanismLayout(referenceResolved(2));
    QVERIFY(l.sensor.present);
    QVERIFY(l.sensor.body == rssp::LinkBody::Slider);
    const rssp::MechanismPose p = rssp::mechanismPose(l, 90.0 * kDeg);
    QVERIFY(p.has_sensor);
    QVERIFY((p.sensor_point - Vec3(std::sqrt(0.0752), 0.0, 0.0)).norm() < 1e-12);
    QVERIFY((p.sensor_axis - Vec3::UnitX()).norm() < 1e-15);
  }
};

QTEST_APPLESS_MAIN(TestMechanismPose)
#include "test_mechanism_pose.moc"
