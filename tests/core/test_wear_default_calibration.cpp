// The default study's wear coefficients are calibrated to the paper's own
// simulation (docs/model.md, "Calibration"): its 7.5 h predictions must give the
// paper's simulated maximum depths, 4.099e-3 mm without the coating (Scheme 2)
// and 2.421e-3 mm with it (Scheme 3), and so the coating's published cut of
// 41 % in maximum depth. The numbers are the paper's, not this engine's output.
#include <QtTest>

#include <cmath>

#include "core/study/study.h"
#include "core/wear/wear_prediction.h"

using namespace jw;

class TestWearDefaultCalibration : public QObject {
  Q_OBJECT

  static double maxDepthAfter7_5h_m(int scheme) {
    const study::Study st = study::loadStudyFile(JW_SOURCE_DIR "/resources/studies/rssp-reference.json", scheme);
    wear::WearOptions o;
    o.hours = 7.5;
    const wear::WearResult r = wear::predictWear(st, o);
    qInfo("scheme %d: %ld cycles, max depth %.5e m, k %.4e m^2/N", scheme, r.cycles, r.max_depth_m,
          r.wear_coefficient_m2_per_N);
    return r.max_depth_m;
  }

 private slots:
  void schemesTwoAndThreeGiveThePapersSimulatedMaxima() {
    const double uncoated = maxDepthAfter7_5h_m(2), coated = maxDepthAfter7_5h_m(3);
    // 1 %: the calibration's own tolerance in k, and the cycle jump's in depth.
    QVERIFY2(std::abs(uncoated / 4.099e-6 - 1.0) < 0.01, qPrintable(QString::number(uncoated)));
    QVERIFY2(std::abs(coated / 2.421e-6 - 1.0) < 0.01, qPrintable(QString::number(coated)));
    // The paper's coating effect: 1 - 2.421 / 4.099 = 40.9 % less maximum depth.
    QVERIFY(std::abs((1.0 - coated / uncoated) - (1.0 - 2.421 / 4.099)) < 0.01);
  }
};

QTEST_APPLESS_MAIN(TestWearDefaultCalibration)
#include "test_wear_default_calibration.moc"
