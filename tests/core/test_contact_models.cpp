// The contact force models of the clearance joint against values computed by
// hand from the formulas of docs/model.md ("Normal contact laws", "The
// coating, double elastic layer", "Friction") and the papers the
// headers cite. Expected values are written out from the formula here, never
// taken from the engine; the numbers in comments are the hand arithmetic.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/contact/ambrosio_friction.h"
#include "core/contact/coating_double_layer.h"
#include "core/contact/elastic_foundation.h"
#include "core/contact/flores_damping.h"
#include "core/contact/hertz_sphere_in_socket.h"
#include "core/contact/hu_guo_damping.h"
#include "core/contact/lankarani_nikravesh_damping.h"
#include "core/contact/normal_contact_law.h"

using namespace jw::contact;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEsteel = 206e9, kNuSteel = 0.30;
constexpr double kEptfe = 0.50e9, kNuPtfe = 0.46;
constexpr double kR1 = 0.010, kC = 0.00025, kR2 = kR1 + kC;

bool closeRel(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

Material steel() { return {"steel", kEsteel, kNuSteel, 2.2e9}; }
Material ptfe() { return {"ptfe", kEptfe, kNuPtfe, 0.03e9}; }

ClearanceContactParams scheme2Params() {
  ClearanceContactParams p;
  p.ball_radius_m = kR1;
  p.radial_clearance_m = kC;
  p.ball_material = steel();
  p.shell_material = steel();
  p.elastic = ElasticModel::Hertz;
  p.damping = DampingModel::Flores;
  p.restitution = 0.9;
  p.impact_velocity_floor_mps = 1e-3;
  return p;
}

// E* of steel on steel: 1 / (2 (1 - 0.09) / 206e9) = 206e9 / 1.82 = 1.131868131868e11 Pa.
const double kEstarSteel = 1.0 / (2.0 * (1.0 - 0.09) / 206e9);
// K = 4/3 E* sqrt(R1 R2 / (R2 - R1)) = 4/3 * 1.131868e11 * sqrt(0.01 * 0.01025 / 0.00025)
//   = 4/3 * 1.131868e11 * sqrt(0.41) = 4/3 * 1.131868e11 * 0.6403124 = 9.66332e10 N/m^1.5.
const double kKsteel = 4.0 / 3.0 * kEstarSteel * std::sqrt(0.01 * 0.01025 / 0.00025);

}  // namespace

class TestContactModels : public QObject {
  Q_OBJECT
 private slots:
  void hertzEffectiveModulusSteelOnSteel() {
    QVERIFY(closeRel(kEstarSteel, 1.131868131868e11, 1e-11));  // the arithmetic above
    QVERIFY(closeRel(effectiveModulus_Pa(kEsteel, kNuSteel, kEsteel, kNuSteel), kEstarSteel, 1e-14));
    // Different materials: 1/E* = (1 - 0.09)/206e9 + (1 - 0.2116)/0.5e9 = 4.41748e-12 + 1.5768e-9
    //   = 1.581217e-9 -> E* = 6.324241e8 Pa.
    const double mixed = 1.0 / ((1.0 - 0.09) / 206e9 + (1.0 - 0.46 * 0.46) / 0.5e9);
    QVERIFY(closeRel(effectiveModulus_Pa(kEsteel, kNuSteel, kEptfe, kNuPtfe), mixed, 1e-14));
    QVERIFY(closeRel(mixed, 6.324241e8, 1e-6));
  }

  void hertzSphereInSocketStiffnessAndForce() {
    QVERIFY(closeRel(kKsteel, 9.66332302e10, 1e-8));
    QVERIFY(closeRel(hertzSphereInSocketStiffness(kEstarSteel, kR1, kR2), kKsteel, 1e-13));
    // F = K delta^1.5 at delta = 2e-7 m: delta^1.5 = 2e-7 * 4.472136e-4 = 8.944272e-11,
    // F = 9.66332e10 * 8.944272e-11 = 8.643139 N.
    const double F = hertzForce_N(kKsteel, 2e-7);
    QVERIFY(closeRel(F, kKsteel * 2e-7 * std::sqrt(2e-7), 1e-14));
    QVERIFY(closeRel(F, 8.643139, 1e-6));
    QCOMPARE(hertzForce_N(kKsteel, 0.0), 0.0);
    QCOMPARE(hertzForce_N(kKsteel, -1e-6), 0.0);  // a gap: no force
    // Energy (2/5) K delta^2.5 = 0.4 * 9.66332e10 * (2e-7)^2.5 = 0.4 * 8.643139 * 2e-7 = 6.91451e-7 J.
    QVERIFY(closeRel(hertzEnergy_J(kKsteel, 2e-7), 0.4 * 8.643139 * 2e-7, 1e-6));
  }

  void contactLawUsesHertzOfTheStudyMaterials() {
    const NormalContactLaw law(scheme2Params());
    QVERIFY(closeRel(law.effectiveModulus_Pa(), kEstarSteel, 1e-13));
    QVERIFY(closeRel(law.hertzStiffness(), kKsteel, 1e-13));
    QVERIFY(closeRel(law.elasticForce_N(2e-7), 8.643139, 1e-6));
  }

  void dampingFactorsForRestitution09() {
    // LN 3 (1 - 0.81) / 4 = 0.1425; Flores 8 * 0.1 / 4.5 = 0.177778; Hu-Guo 0.3 / 1.8 = 0.166667.
    QVERIFY(closeRel(lankaraniNikraveshFactor(0.9), 0.1425, 1e-13));
    QVERIFY(closeRel(floresFactor(0.9), 0.8 / 4.5, 1e-13));
    QVERIFY(closeRel(huGuoFactor(0.9), 0.3 / 1.8, 1e-13));
    // A perfectly elastic impact (cr = 1) has no damping in any of them.
    QCOMPARE(lankaraniNikraveshFactor(1.0), 0.0);
    QCOMPARE(floresFactor(1.0), 0.0);
    QCOMPARE(huGuoFactor(1.0), 0.0);
  }

  void contactLawPicksTheChosenDampingFactor() {
    auto p = scheme2Params();
    p.damping = DampingModel::LankaraniNikravesh;
    QVERIFY(closeRel(NormalContactLaw(p).dampingFactor(), 0.1425, 1e-13));
    p.damping = DampingModel::Flores;
    QVERIFY(closeRel(NormalContactLaw(p).dampingFactor(), 0.8 / 4.5, 1e-13));
    p.damping = DampingModel::HuGuo;
    QVERIFY(closeRel(NormalContactLaw(p).dampingFactor(), 0.3 / 1.8, 1e-13));
    p.damping = DampingModel::None;
    QCOMPARE(NormalContactLaw(p).dampingFactor(), 0.0);
  }

  void dampedForceWithImpactVelocity() {
    const NormalContactLaw law(scheme2Params());  // Flores, cr 0.9
    const double Fel = 8.643139;                   // at delta = 2e-7 (above)
    // Approach: ddelta = 0.05 m/s, v0 = 0.5 m/s: F = Fel (1 + 0.177778 * 0.1) = Fel * 1.0177778.
    QVERIFY(closeRel(law.force_N(2e-7, 0.05, 0.5), Fel * (1.0 + 0.8 / 4.5 * 0.1), 1e-6));
    // Restitution phase: ddelta = -0.05 m/s: F = Fel * (1 - 0.0177778).
    QVERIFY(closeRel(law.force_N(2e-7, -0.05, 0.5), Fel * (1.0 - 0.8 / 4.5 * 0.1), 1e-6));
    // Hu-Guo at ddelta/v0 = 0.4: Fel (1 + 0.166667 * 0.4) = Fel * 1.0666667.
    auto p = scheme2Params();
    p.damping = DampingModel::HuGuo;
    QVERIFY(closeRel(NormalContactLaw(p).force_N(2e-7, 0.2, 0.5), Fel * (1.0 + 0.3 / 1.8 * 0.4), 1e-6));
  }

  void impactVelocityIsFlooredAt1mmps() {
    const NormalContactLaw law(scheme2Params());
    // v0 = 1e-5 m/s is below the floor: the law uses 1e-3 m/s, so ddelta = 1e-4 gives
    // F = Fel (1 + 0.177778 * 0.1), not Fel (1 + 0.177778 * 10).
    QVERIFY(closeRel(law.force_N(2e-7, 1e-4, 1e-5), 8.643139 * (1.0 + 0.8 / 4.5 * 0.1), 1e-6));
    QVERIFY(closeRel(law.force_N(2e-7, 1e-4, 0.0), 8.643139 * (1.0 + 0.8 / 4.5 * 0.1), 1e-6));
    QCOMPARE(law.impactVelocity_mps(1e-5), 1e-3);
    QCOMPARE(law.impactVelocity_mps(0.2), 0.2);
  }

  void normalForceNeverPulls() {
    const NormalContactLaw law(scheme2Params());
    // Fast separation: 1 + 0.177778 * (-10 / 0.5) = -2.56 < 0: the force clamps at zero.
    QCOMPARE(law.force_N(2e-7, -10.0, 0.5), 0.0);
    // Exactly at the zero crossing 1 + chi ddelta / v0 = 0: ddelta = -v0 / chi = -2.8125 m/s.
    QVERIFY(law.force_N(2e-7, -0.5 / (0.8 / 4.5) * 0.999, 0.5) > 0.0);
    QCOMPARE(law.force_N(2e-7, -0.5 / (0.8 / 4.5) * 1.001, 0.5), 0.0);
    // A gap never produces a force, whatever the velocity.
    QCOMPARE(law.force_N(-1e-6, 1.0, 0.5), 0.0);
    QCOMPARE(law.force_N(0.0, 1.0, 0.5), 0.0);
  }

  void elasticFoundationForceIsTheIntegralOfThePressureOverTheCap() {
    const double kf = 5.0e13, c = kC, R2 = kR2;
    for (double delta : {1e-8, 1e-7, 1e-6, 1e-5, 1e-4}) {
      // Composite Simpson over phi in [0, phi_max] of p cos(phi) 2 pi R2^2 sin(phi),
      // p = kf ((c + delta) cos(phi) - c), cos(phi_max) = c / (c + delta).
      const double phiMax = std::acos(c / (c + delta));
      const int n = 2000;
      const double h = phiMax / n;
      auto f = [&](double phi) {
        const double u = std::max(0.0, (c + delta) * std::cos(phi) - c);
        return kf * u * std::cos(phi) * 2.0 * kPi * R2 * R2 * std::sin(phi);
      };
      double s = f(0.0) + f(phiMax);
      for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
      const double Fnum = s * h / 3.0;
      const double F = elasticFoundationForce_N(kf, R2, c, delta);
      QVERIFY2(closeRel(F, Fnum, 1e-9), qPrintable(QString("delta %1: %2 vs %3").arg(delta).arg(F).arg(Fnum)));
      QVERIFY(closeRel(elasticFoundationCapAngle_rad(c, delta), phiMax, 1e-12));
      // The pressure at the cap centre is kf delta, and zero at and beyond the cap edge.
      QVERIFY(closeRel(elasticFoundationPressure_Pa(kf, c, delta, 0.0), kf * delta, 1e-9));
      QCOMPARE(elasticFoundationPressure_Pa(kf, c, delta, 1.01 * phiMax), 0.0);
    }
    QCOMPARE(elasticFoundationForce_N(kf, R2, c, 0.0), 0.0);
    QCOMPARE(elasticFoundationForce_N(kf, R2, c, -1e-6), 0.0);
  }

  void elasticFoundationSmallPenetrationLimit() {
    // delta << c: F -> pi R2^2 kf delta^2 / c. Exactly, the bracket of docs/model.md's formula
    // simplifies (c = a x0, a = c + delta) to a (1 - x0)(2 + x0) / 6, so
    //   F = pi R2^2 kf delta^2 (2 + x0) / (3 (c + delta)),
    // whose relative distance to the limit is about (4/3) delta / c.
    const double kf = 5.0e13, c = kC, R2 = kR2;
    for (double delta : {1e-11, 1e-10, 1e-9}) {
      const double limit = kPi * R2 * R2 * kf * delta * delta / c;
      const double F = elasticFoundationForce_N(kf, R2, c, delta);
      QVERIFY2(closeRel(F, limit, 2.0 * delta / c + 2e-7), qPrintable(QString("delta %1").arg(delta)));
      QVERIFY(F < limit);  // the cap grows slower than the limit assumes
    }
    // delta = 1e-10: pi * 0.01025^2 * 5e13 * 1e-20 / 2.5e-4 = 6.601272e-7 N.
    QVERIFY(closeRel(elasticFoundationForce_N(kf, R2, c, 1e-10), 6.601272e-7, 1e-5));
  }

  void elasticFoundationKeepsPrecisionForTinyPenetration() {
    // The engine's comment promises precision for delta << c; compare with the
    // cancellation-free exact form above at delta = 1e-13 .. 1e-6 m.
    const double kf = 5.0e13, c = kC, R2 = kR2;
    for (double delta : {1e-13, 1e-12, 1e-10, 1e-8, 1e-6}) {
      const double x0 = c / (c + delta);
      const double exact = kPi * R2 * R2 * kf * delta * delta * (2.0 + x0) / (3.0 * (c + delta));
      const double F = elasticFoundationForce_N(kf, R2, c, delta);
      QVERIFY2(closeRel(F, exact, 1e-10), qPrintable(QString("delta %1: relative error %2").arg(delta).arg(F / exact - 1)));
    }
  }

  void elasticFoundationEnergyIsTheIntegralOfTheForce() {
    // Trapezoid with Richardson-free fine grid: integral of F over [0, delta].
    const double kf = 5.0e13, c = kC, R2 = kR2, delta = 2e-6;
    const int n = 20000;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double d = delta * i / n;
      s += (i == 0 || i == n ? 0.5 : 1.0) * elasticFoundationForce_N(kf, R2, c, d);
    }
    QVERIFY(closeRel(elasticFoundationEnergy_J(kf, R2, c, delta), s * delta / n, 1e-7));
  }

  void coatingLayerModulus() {
    // Steel: 206e9 * 0.7 / (1.3 * 0.4) = 2.773077e11 Pa; PTFE: 0.5e9 * 0.54 / (1.46 * 0.08) = 2.311644e9 Pa.
    QVERIFY(closeRel(layerModulus_Pa(kEsteel, kNuSteel), 206e9 * 0.7 / 0.52, 1e-14));
    QVERIFY(closeRel(layerModulus_Pa(kEptfe, kNuPtfe), 0.5e9 * 0.54 / (1.46 * 0.08), 1e-14));
    QVERIFY(closeRel(layerModulus_Pa(kEptfe, kNuPtfe), 2.311644e9, 1e-6));
  }

  void layeredFoundationStiffnessOfPtfeOnSteel() {
    // kf = Ec Es / (Es lc + Ec ls) = 2.311644e9 * 2.773077e11 / (2.773077e11 * 1e-4 + 2.311644e9 * 5e-3)
    //    = 6.410386e20 / (2.773077e7 + 1.155822e7) = 6.410386e20 / 3.928899e7 = 1.631594e13 N/m^3.
    const double Ec = 0.5e9 * 0.54 / (1.46 * 0.08), Es = 206e9 * 0.7 / 0.52;
    const double kf = Ec * Es / (Es * 1e-4 + Ec * 5e-3);
    QVERIFY(closeRel(kf, 1.631594e13, 1e-6));
    QVERIFY(closeRel(layeredFoundationStiffness_Npm3(kEptfe, kNuPtfe, 1e-4, kEsteel, kNuSteel, 5e-3), kf, 1e-13));
    // No coating thickness: the substrate alone, Es / ls.
    QVERIFY(closeRel(layeredFoundationStiffness_Npm3(kEptfe, kNuPtfe, 0.0, kEsteel, kNuSteel, 5e-3), Es / 5e-3, 1e-13));
  }

  void publishedEquivalentModulusOfPtfeCoatingIsAbout19GPa() {
    // As published (lengths in mm): kf_mm = 6.410386e20 / (2.773077e11 * 0.1 + 2.311644e9 * 5)
    //   = 6.410386e20 / 3.928899e10 = 1.631594e10; 1/E*_w = (1 - 0.2116) / 1.631594e10 + 0.91 / 206e9
    //   = 4.832085e-11 + 4.417476e-12 = 5.273833e-11 -> E*_w = 1.896154e10 Pa (about 19 GPa).
    const double Ec = 0.5e9 * 0.54 / (1.46 * 0.08), Es = 206e9 * 0.7 / 0.52;
    const double kfmm = Ec * Es / (Es * 0.1 + Ec * 5.0);
    const double Ew = 1.0 / ((1.0 - 0.46 * 0.46) / kfmm + (1.0 - 0.09) / 206e9);
    QVERIFY(closeRel(Ew, 1.896154e10, 1e-6));
    QVERIFY(closeRel(publishedEquivalentModulus_Pa(kEptfe, kNuPtfe, 1e-4, kEsteel, kNuSteel, 5e-3, kEsteel, kNuSteel), Ew,
                     1e-12));
    // The contact law of Scheme 3 uses it in place of E* in Hertz's K.
    auto p = scheme2Params();
    p.coating = Coating{ptfe(), 1e-4};
    p.elastic = ElasticModel::CoatingPublished;
    const NormalContactLaw law(p);
    QVERIFY(closeRel(law.effectiveModulus_Pa(), Ew, 1e-12));
    QVERIFY(closeRel(law.hertzStiffness(), 4.0 / 3.0 * Ew * std::sqrt(0.41), 1e-12));
  }

  void foundationModelsPutTheBallInSeries() {
    // Uncoated: shell kf = Es / ls = 2.773077e11 / 5e-3 = 5.546154e13; ball Es / R1 = 2.773077e13 (the
    // engine's documented depth R1); series 1 / (1/5.546154e13 + 1/2.773077e13) = 1.848718e13 N/m^3.
    const double Es = 206e9 * 0.7 / 0.52;
    auto p = scheme2Params();
    p.elastic = ElasticModel::ElasticFoundation;
    QVERIFY(closeRel(NormalContactLaw(p).foundationStiffness_Npm3(), 1.0 / (5e-3 / Es + kR1 / Es), 1e-12));
    QVERIFY(closeRel(NormalContactLaw(p).foundationStiffness_Npm3(), 1.848718e13, 1e-6));
    // Coated: 1 / (1/1.631594e13 + 1/2.773077e13) = 1.027204e13 N/m^3.
    p.coating = Coating{ptfe(), 1e-4};
    p.elastic = ElasticModel::CoatingFoundation;
    const NormalContactLaw law(p);
    QVERIFY(closeRel(law.foundationStiffness_Npm3(), 1.0 / (1.0 / 1.631594e13 + kR1 / Es), 1e-6));
    // And its force is the foundation integral with that kf.
    const double kf = law.foundationStiffness_Npm3(), d = 1e-6, x0 = kC / (kC + d);
    const double Fhand = 2.0 * kPi * kR2 * kR2 * kf * ((kC + d) * (1 - x0 * x0 * x0) / 3.0 - kC * (1 - x0 * x0) / 2.0);
    QVERIFY(closeRel(law.elasticForce_N(d), Fhand, 1e-7));
  }

  void ambrosioBlendBelowBetweenAndAboveTheThresholds() {
    const double v0 = 1e-4, v1 = 1e-3;
    QCOMPARE(ambrosioBlend(5e-5, v0, v1), 0.0);   // stick: below v0
    QCOMPARE(ambrosioBlend(1e-4, v0, v1), 0.0);   // at v0
    QCOMPARE(ambrosioBlend(2e-3, v0, v1), 1.0);   // full Coulomb above v1
    // s = (5.5e-4 - 1e-4) / 9e-4 = 0.5: 0.25 * 2 = 0.5.
    QVERIFY(closeRel(ambrosioBlend(5.5e-4, v0, v1), 0.5, 1e-12));
    // s = 0.25: 0.0625 * 2.5 = 0.15625; s = 0.75: 0.5625 * 1.5 = 0.84375.
    QVERIFY(closeRel(ambrosioBlend(3.25e-4, v0, v1), 0.15625, 1e-12));
    QVERIFY(closeRel(ambrosioBlend(7.75e-4, v0, v1), 0.84375, 1e-12));
  }

  void ambrosioFrictionOpposesTheSlip() {
    FrictionParams p;
    p.coefficient = 0.15;
    // |v_t| = 5e-3 > v1: F = -0.15 * 10 * (3, 4, 0) / 5 = (-0.9, -1.2, 0) N.
    const auto F = ambrosioFrictionForce_N(p, 10.0, {3e-3, 4e-3, 0.0});
    QVERIFY(std::abs(F.x() + 0.9) < 1e-14 && std::abs(F.y() + 1.2) < 1e-14 && F.z() == 0.0);
    // |v_t| = 3.25e-4 in the blend: -0.15 * 0.15625 * 10 = -0.234375 N along the slip.
    const auto G = ambrosioFrictionForce_N(p, 10.0, {0.0, 0.0, 3.25e-4});
    QVERIFY(std::abs(G.z() + 0.234375) < 1e-13 && G.x() == 0.0 && G.y() == 0.0);
    // No normal force, or sticking: no friction.
    QVERIFY(ambrosioFrictionForce_N(p, 0.0, {3e-3, 4e-3, 0.0}).norm() == 0.0);
    QVERIFY(ambrosioFrictionForce_N(p, 10.0, {5e-5, 0.0, 0.0}).norm() == 0.0);
    p.enabled = false;
    QVERIFY(ambrosioFrictionForce_N(p, 10.0, {3e-3, 4e-3, 0.0}).norm() == 0.0);
  }

  void hertzContactRadius() {
    // a = (3 F R / (4 E*))^(1/3), R = R1 R2 / (R2 - R1) = 0.41 m, F = 10 N:
    // 3 * 10 * 0.41 / (4 * 1.131868e11) = 2.716990e-11 -> a = 3.006190e-4 m.
    const double a = hertzContactRadius_m(10.0, kEstarSteel, kR1, kR2);
    QVERIFY(closeRel(a, 3.006190e-4, 1e-6));
    // Hertz's own consistency: a^2 = R delta with delta = (F / K)^(2/3) (Johnson eq. 4.23).
    const double delta = std::pow(10.0 / kKsteel, 2.0 / 3.0);
    QVERIFY(closeRel(a * a, 0.41 * delta, 1e-12));
    QCOMPARE(hertzContactRadius_m(0.0, kEstarSteel, kR1, kR2), 0.0);
  }
};

QTEST_APPLESS_MAIN(TestContactModels)
#include "test_contact_models.moc"
