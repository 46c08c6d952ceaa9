// Wear-measurement layouts: region table, x/y/z height map and grid height map,
// with the worn depth below the fitted reference plane checked by hand.
#include <QtTest>

#include <cmath>

#include "core/io/wear_measurement.h"

using jw::io::parseWearMeasurement;
using jw::io::WearMeasurement;

class TestIoWear : public QObject {
  Q_OBJECT
 private slots:
  void regionTableInMillimetres() {
    const auto w = parseWearMeasurement(
        "# scheme: 2\n# instrument: 3D profilometer\nregion_deg_from,region_deg_to,max_depth[mm]\n0,90,0.0073\n90,180,0.0068\n",
        "w.csv");
    QCOMPARE(w.kind, WearMeasurement::Kind::Regions);
    QCOMPARE(w.meta("instrument"), std::string("3D profilometer"));
    QCOMPARE(w.regions.size(), std::size_t(2));
    QCOMPARE(w.regions[1].from_deg, 90.0);
    QCOMPARE(w.regions[0].max_depth_m, 0.0073e-3);
    QCOMPARE(w.max_depth_m, 0.0073e-3);
  }
  void xyzHeightMapOnTiltedPlane() {
    // Plane z = 1 + 0.01 x + 0.02 y (mm) on a 9 x 9 grid, with one point 5 um
    // deep and its 4 neighbours 2 um deep: the deepest point is 5 um below.
    std::string text = "x[mm],y[mm],z[mm]\n";
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        double z = 1 + 0.01 * i + 0.02 * j;
        if (i == 4 && j == 4) z -= 0.005;
        if ((std::abs(i - 4) + std::abs(j - 4)) == 1) z -= 0.002;
        text += std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(z) + "\n";
      }
    const auto w = parseWearMeasurement(text, "map.csv");
    QCOMPARE(w.kind, WearMeasurement::Kind::HeightMap);
    QCOMPARE(w.height_map.z_m.size(), std::size_t(81));
    QVERIFY(std::abs(w.max_depth_m - 5e-6) < 1e-12);
  }
  void gridHeightMapWithXPositionsInHeader() {
    // Flat surface at 2.0 um with one cell at 0.5 um: 1.5 um worn.
    const auto w = parseWearMeasurement("# unit: um\ny\\x;0;10;20;30\n0;2,0;2,0;2,0;2,0\n10;2,0;0,5;2,0;2,0\n20;2,0;2,0;2,0;2,0\n",
                                        "grid.csv");
    QCOMPARE(w.kind, WearMeasurement::Kind::HeightMap);
    QCOMPARE(w.height_map.x_m.size(), std::size_t(12));
    QCOMPARE(w.height_map.x_m[3], 30e-6);
    QCOMPARE(w.height_map.y_m[5], 10e-6);
    QVERIFY(std::abs(w.max_depth_m - 1.5e-6) < 1e-15);
  }
  void badRegionDepthNotANumber() {
    try {
      parseWearMeasurement("region_deg_from,region_deg_to,max_depth[mm]\n0,90,deep\n", "w.csv");
      QFAIL("no error");
    } catch (const jw::io::ParseError& e) {
      QCOMPARE(e.line, std::size_t(2));
      QCOMPARE(e.column, std::size_t(6));
      QVERIFY(e.reason.find("'deep' is not a number") == 0);
    }
  }
  void badRegionDepthUnknownUnit() {
    try {
      parseWearMeasurement("region_deg_from,region_deg_to,max_depth[inch]\n0,90,1\n", "w.csv");
      QFAIL("no error");
    } catch (const jw::io::ParseError& e) {
      QCOMPARE(e.line, std::size_t(1));
      QCOMPARE(e.column, std::size_t(31));
      QVERIFY(e.reason.find("unknown length unit 'inch'") == 0);
    }
  }
};

QTEST_APPLESS_MAIN(TestIoWear)
#include "test_io_wear.moc"
