// The colour bar of wear maps, shared by the workbench's 3D view and the report: a unit
// that suits the depths (so 0.2 µm deep wear no longer reads "0" at every label), nice
// ticks with at most 3 significant digits, a title naming the unit; and the one colour
// map, viridis, from deep purple to yellow with lightness rising along it.
#include <QtTest>

#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkScalarBarActor.h>

#include <cmath>

#include "ui/report/wear_colours.h"
#include "ui/report/wear_scale.h"

using jw::report::wearScale;

class TestWearScaleLabels : public QObject {
  Q_OBJECT
 private slots:
  void submicronDepthsReadInMicrometres() {
    const auto s = wearScale(0.0, 2.09e-7);
    QCOMPARE(s.unit, QStringLiteral("µm"));
    QCOMPARE(s.metresPerUnit, 1e-6);
    QVERIFY(std::abs(s.hi - 0.209) < 1e-12);
    QCOMPARE(s.labels, (QStringList{"0", "0.05", "0.1", "0.15", "0.2"}));
    QCOMPARE(s.title, QStringLiteral("wear depth (µm)"));
    QCOMPARE(s.ticks.size(), std::size_t(s.labels.size()));
    for (double t : s.ticks) QVERIFY(t >= s.lo && t <= s.hi);
  }
  void unitFollowsTheDeepestValue() {
    QCOMPARE(wearScale(0.0, 4.1e-6).unit, QStringLiteral("µm"));
    QCOMPARE(wearScale(0.0, 4.1e-6).labels, (QStringList{"0", "1", "2", "3", "4"}));
    QCOMPARE(wearScale(0.0, 3e-9).unit, QStringLiteral("nm"));
    QCOMPARE(wearScale(0.0, 3e-9).labels, (QStringList{"0", "1", "2", "3"}));
    QCOMPARE(wearScale(0.0, 2e-3).unit, QStringLiteral("mm"));
    QCOMPARE(wearScale(0.0, 2e-3).labels, (QStringList{"0", "0.5", "1", "1.5", "2"}));
    QCOMPARE(wearScale(0.0, 4.099e-6, "depth").title, QStringLiteral("depth (µm)"));
  }
  void labelsHaveAtMostThreeSignificantDigitsAndDiffer() {
    for (double max_m : {1.7e-10, 9.99e-8, 1.23456e-7, 2.421e-6, 7.4e-6, 4.099e-5, 1e-4, 3.3e-3}) {
      const auto s = wearScale(0.0, max_m);
      QVERIFY2(s.labels.size() >= 4, qPrintable(s.labels.join(' ')));
      QStringList unique = s.labels;
      QCOMPARE(unique.removeDuplicates(), qsizetype(0));
      for (const QString& l : s.labels) {
        QString digits = l;
        digits.remove('-').remove('.');
        while (digits.startsWith('0') && digits.size() > 1) digits.remove(0, 1);
        QVERIFY2(digits.size() <= 3, qPrintable(l));
      }
      QVERIFY2(s.hi >= 0.1 && s.hi < 1000.0, qPrintable(QString::number(max_m)));
    }
  }
  void emptyRangeStillHasABar() {
    const auto s = wearScale(0.0, 0.0);
    QVERIFY(s.hi > s.lo);
    QVERIFY(s.labels.size() >= 2);
    const auto n = wearScale(NAN, NAN);
    QVERIFY(n.hi > n.lo);
  }
  void lengthUnits() {
    QCOMPARE(jw::report::metresPerLengthUnit("µm"), 1e-6);
    QCOMPARE(jw::report::metresPerLengthUnit("um"), 1e-6);
    QCOMPARE(jw::report::metresPerLengthUnit("nm"), 1e-9);
    QCOMPARE(jw::report::metresPerLengthUnit("mm"), 1e-3);
    QVERIFY(std::isnan(jw::report::metresPerLengthUnit("m/s^2")));
  }
  void viridisFromPurpleToYellowWithRisingLightness() {
    const auto lut = jw::report::makeViridisLookupTable(0.0, 0.2);
    double lo[3], hi[3];
    lut->GetColor(0.0, lo);
    lut->GetColor(0.2, hi);
    QVERIFY(std::abs(lo[0] - 0x44 / 255.0) < 0.01 && std::abs(lo[1] - 0x01 / 255.0) < 0.01 && std::abs(lo[2] - 0x54 / 255.0) < 0.01);
    QVERIFY(std::abs(hi[0] - 0xfd / 255.0) < 0.01 && std::abs(hi[1] - 0xe7 / 255.0) < 0.01 && std::abs(hi[2] - 0x25 / 255.0) < 0.01);
    double previous = -1.0;
    for (int i = 0; i <= 50; ++i) {
      double c[3];
      lut->GetColor(0.2 * i / 50.0, c);
      const double luma = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
      QVERIFY2(luma > previous, qPrintable(QString::number(i)));
      previous = luma;
    }
  }
  void imagesAndTheLookupTableShareTheColours() {
    // The software-drawn images (report, unwrapped map) and the 3D view's table: one map.
    QCOMPARE(jw::report::viridisRgb(0.0), qRgb(0x44, 0x01, 0x54));
    QCOMPARE(jw::report::viridisRgb(1.0), qRgb(0xfd, 0xe7, 0x25));
    QCOMPARE(jw::report::viridisRgb(-0.5), jw::report::viridisRgb(0.0));  // clamped below the scale
    QCOMPARE(jw::report::viridisRgb(7.0), jw::report::viridisRgb(1.0));   // and above it
    const auto lut = jw::report::makeViridisLookupTable(0.0, 1.0);
    for (int i = 0; i <= 20; ++i) {
      double c[3];
      lut->GetColor(i / 20.0, c);
      const QRgb q = jw::report::viridisRgb(i / 20.0);
      // The table holds 256 steps: a step of 1/255 moves a channel by at most 3 units.
      QVERIFY2(std::abs(c[0] * 255 - qRed(q)) <= 3 && std::abs(c[1] * 255 - qGreen(q)) <= 3 &&
                   std::abs(c[2] * 255 - qBlue(q)) <= 3,
               qPrintable(QString::number(i)));
    }
  }
  void barCarriesTheScale() {
    const auto s = wearScale(0.0, 2.09e-7);
    vtkNew<vtkScalarBarActor> bar;
    jw::report::setUpWearBar(bar, s, true);
    QCOMPARE(QString::fromUtf8(bar->GetTitle()), QStringLiteral("wear depth\n(µm)"));
    QVERIFY(bar->GetUseCustomLabels());
    QCOMPARE(bar->GetCustomLabels()->GetNumberOfTuples(), vtkIdType(s.ticks.size()));
    for (vtkIdType i = 0; i < bar->GetCustomLabels()->GetNumberOfTuples(); ++i)
      QCOMPARE(QString::asprintf(bar->GetLabelFormat(), bar->GetCustomLabels()->GetValue(i)), s.labels[int(i)]);
    const double* range = bar->GetLookupTable()->GetRange();
    QCOMPARE(range[0], s.lo);
    QCOMPARE(range[1], s.hi);
  }
};

QTEST_APPLESS_MAIN(TestWearScaleLabels)
#include "test_wear_scale_labels.moc"
