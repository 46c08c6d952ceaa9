// The wear-map images of reports and of the workbench's unwrapped map, drawn in software
// (no VTK, no X display): this test runs with QT_QPA_PLATFORM=offscreen and DISPLAY unset.
// A hand-made map with a Gaussian patch of 4 µm at psi = 225 deg, 100 deg from +x: the
// unwrapped map has its deepest colour there and the unworn colour opposite; the rig's
// quadrant depths are discs of their colour on the same scale in their quadrant; the
// colour bar's labels differ; the shell view looks at the patch (its centre pixel is the
// deepest colour).
#include <QDir>
#include <QGuiApplication>
#include <QtTest>

#include <cmath>

#include "image_checks.h"
#include "synthetic_wear_map.h"
#include "ui/report/wear_render.h"

using namespace jw;

namespace {
// Viridis as published (matplotlib): the bottom, the top, and at 1/4 between the samples
// at 2/9 (0x3e4989) and 3/9 (0x31688e): x = 2.25, so 3/4 of the first and 1/4 of the second.
constexpr QRgb kUnworn = 0xff440154, kDeepest = 0xfffde725;
const QRgb kQuarter = qRgb(int(std::lround(0.75 * 0x3e + 0.25 * 0x31)), int(std::lround(0.75 * 0x49 + 0.25 * 0x68)),
                           int(std::lround(0.75 * 0x89 + 0.25 * 0x8e)));
constexpr double kPsi_deg = 225.0, kPolar_deg = 100.0, kPeak_m = 4e-6;

QPointF plotPixel(const QRect& plot, double psi_deg, double polar_deg) {
  return {plot.left() + psi_deg / 360.0 * plot.width(), plot.top() + polar_deg / 180.0 * plot.height()};
}
}  // namespace

class TestWearImages : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QCOMPARE(QGuiApplication::platformName(), QStringLiteral("offscreen"));
    QVERIFY(qEnvironmentVariableIsEmpty("DISPLAY"));
    QDir().mkpath("screenshots");
    map_ = test::gaussianWearMap(kPeak_m, test::socketDirection(kPsi_deg, kPolar_deg), 12.0);
  }

  void maxDepthIsTheDeepestNode() {
    double top = 0;
    for (double d : map_.depth_m) top = std::max(top, d);
    QCOMPARE(report::maxDepth_m(map_), top);
    QVERIFY(top > 0.98 * kPeak_m && top <= kPeak_m);  // a 1-degree grid lies within 1 degree of the centre
  }

  void unwrappedMapPutsTheDeepestColourAtThePatch() {
    const int w = 900, h = 420;
    const QImage img = report::renderUnwrappedMap(map_, {}, w, h).convertToFormat(QImage::Format_RGB32);
    QCOMPARE(img.size(), QSize(w, h));
    img.save("screenshots/wear_unwrapped_patch.png");
    const QRect plot = report::unwrappedPlotRect(w, h);
    QVERIFY(img.rect().contains(plot));
    // The centroid of the plot's deepest-coloured pixels sits at the patch's centre.
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = plot.top(); y <= plot.bottom(); ++y)
      for (int x = plot.left(); x <= plot.right(); ++x)
        if (test::colourDistance(img.pixel(x, y), kDeepest) <= 6) {
          sx += x + 0.5;
          sy += y + 0.5;
          ++n;
        }
    QVERIFY2(n > 0, "no pixel of the deepest colour");
    const QPointF expected = plotPixel(plot, kPsi_deg, kPolar_deg);
    const QPointF found(sx / n, sy / n);
    QVERIFY2(std::hypot(found.x() - expected.x(), found.y() - expected.y()) < 4.0,
             qPrintable(QString("deepest at (%1, %2), expected (%3, %4)")
                            .arg(found.x()).arg(found.y()).arg(expected.x()).arg(expected.y())));
    // Opposite the patch (psi + 180, 180 - polar) the shell is unworn: the bottom colour.
    const QPointF away = plotPixel(plot, kPsi_deg - 180.0, 180.0 - kPolar_deg);
    const QRgb there = img.pixel(away.toPoint());
    QVERIFY2(test::colourDistance(there, kUnworn) <= 3, qPrintable(QString::number(there, 16)));
  }

  void measuredQuadrantsAreDiscsOfTheirColour() {
    const int w = 900, h = 420;
    report::WearImageOptions o;
    o.scaleMax_m = kPeak_m;  // so 1 µm is a quarter of the scale
    o.measuredQuadrantMax_m = {NAN, NAN, 3.5e-6, 1e-6};
    o.title = "Scheme 2 (sim 5)";
    const QImage img = report::renderUnwrappedMap(map_, o, w, h).convertToFormat(QImage::Format_RGB32);
    img.save("screenshots/wear_unwrapped_map.png");
    const QRect plot = report::unwrappedPlotRect(w, h);
    // Pixels of the quarter colour in each quadrant: only quadrant 270-360 holds its disc
    // (the map there is unworn; the patch's flank in 180-270 barely reaches that colour).
    auto count = [&](int q, QRgb c) {
      int k = 0;
      const int x0 = int(plotPixel(plot, 90.0 * q, 0).x()) + 2, x1 = int(plotPixel(plot, 90.0 * (q + 1), 0).x()) - 2;
      for (int y = plot.top(); y <= plot.bottom(); ++y)
        for (int x = x0; x <= x1; ++x) k += test::colourDistance(img.pixel(x, y), c) <= 3;
      return k;
    };
    QVERIFY2(count(3, kQuarter) > 60, qPrintable(QString::number(count(3, kQuarter))));
    QCOMPARE(count(0, kQuarter), 0);
    QCOMPARE(count(1, kQuarter), 0);
    // Not measured in 0-90 and unworn there: nothing but the unworn colour.
    const auto q0 = jw::test::imageStats(img.copy(QRect(plotPixel(plot, 10, 30).toPoint(), plotPixel(plot, 80, 150).toPoint())));
    QVERIFY2(q0.nonBackgroundFraction < 0.001, qPrintable(QString::number(q0.nonBackgroundFraction)));
  }

  void colourBarLabelsDiffer() {
    const int w = 900, h = 420;
    const QImage img = report::renderUnwrappedMap(map_, {}, w, h).convertToFormat(QImage::Format_RGB32);
    const QRect plot = report::unwrappedPlotRect(w, h);
    // The bar spans the plot's height from 0 (bottom) to the map's deepest value (top). Its
    // labels are text in ink (grey) beside it: the grey pixels of a band around each tick
    // differ from tick to tick. The ticks: 0, 1, 2, 3 µm (the top is 3.9x µm).
    const double top_um = report::maxDepth_m(map_) * 1e6;
    QStringList masks;
    for (int t = 0; t <= 3; ++t) {
      const int yc = int(std::lround(plot.bottom() - t / top_um * plot.height()));
      QString mask;
      for (int y = yc - 7; y <= yc + 7; ++y)
        for (int x = plot.right() + 1; x < plot.right() + (w - plot.right()) / 2; ++x) {
          const QRgb p = img.pixel(x, std::clamp(y, 0, h - 1));
          const bool ink = qRed(p) < 160 && std::abs(qRed(p) - qGreen(p)) < 16 && std::abs(qGreen(p) - qBlue(p)) < 16;
          mask += ink ? '#' : '.';
        }
      QVERIFY2(mask.count('#') > 5, qPrintable(QString("no label at tick %1").arg(t)));
      masks << mask;
    }
    masks.removeDuplicates();
    QCOMPARE(masks.size(), qsizetype(4));
  }

  void shellViewFacesThePatch() {
    const int w = 640, h = 520;
    report::WearImageOptions o;
    o.title = "Scheme 2 (sim 5)";
    const QImage img = report::renderShellView(map_, o, w, h).convertToFormat(QImage::Format_RGB32);
    QCOMPARE(img.size(), QSize(w, h));
    img.save("screenshots/wear_shell_view.png");
    const QRect disc = report::shellDiscRect(w, h);
    QVERIFY(img.rect().contains(disc));
    QVERIFY(disc.width() > 200);
    const QRgb centre = img.pixel(disc.center());
    QVERIFY2(test::colourDistance(centre, kDeepest) <= 8, qPrintable(QString::number(centre, 16)));
    // Towards the rim the shell is unworn (and shaded darker than the bottom colour).
    const QRgb rim = img.pixel(disc.center() + QPoint(0, int(0.8 * disc.height() / 2)));
    QVERIFY2(qGreen(rim) < 40 && qRed(rim) < 0x50, qPrintable(QString::number(rim, 16)));
    QVERIFY(img.pixel(2, h - 2) == qRgb(255, 255, 255));  // outside the disc: paper
    QVERIFY(jw::test::imageStats(img.copy(disc)).distinctColours > 200);
  }

  void invalidMapGivesANoteNotACrash() {
    results::WearMap bad;
    bad.rows = 3;
    bad.columns = 4;  // but no depths
    QVERIFY(!report::renderUnwrappedMap(bad, {}, 300, 200).isNull());
    QVERIFY(!report::renderShellView(bad, {}, 300, 200).isNull());
    QCOMPARE(report::maxDepth_m(bad), 0.0);
  }

 private:
  results::WearMap map_;
};

int main(int argc, char** argv) {
  // No X: what a report made headless (jointwear-cli report over ssh, CI) has.
  qunsetenv("DISPLAY");
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);
  TestWearImages t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_wear_images.moc"
