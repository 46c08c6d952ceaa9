// Headers mapped by hand (core/io/column_mapping.h): a DAQ file with its own
// column names, mapped with units, reads into the same SI channels as the
// equivalent standard rig CSV; the values are checked against hand conversions.
#include <QtTest>

#include <cmath>
#include <numbers>

#include "core/io/column_mapping.h"
#include "core/io/rig_recording.h"

using namespace jw::io;

namespace {
// Semicolon file with decimal commas, a BOM, CRLF and metadata, as a German DAQ writes it.
const std::string kRows = "0;0;0,5\r\n10;90;-1\r\n20;180;2\r\n";
const std::string kMapped = "\xEF\xBB\xBF# rig: RSSP-1\r\n# scheme: 2\r\nZeit;Winkel;Kanal 1\r\n" + kRows;
const std::string kStandard = "\xEF\xBB\xBF# rig: RSSP-1\r\n# scheme: 2\r\ntime[ms];crank_angle[deg];accel_x[g]\r\n" + kRows;

ColumnMapping zeitWinkelKanal() {
  return {{{ColumnRole::Time, "ms"}, {ColumnRole::Angle, "deg"}, {ColumnRole::Acceleration, "g"}}};
}

void compareNear(const std::vector<double>& got, const std::vector<double>& want) {
  QCOMPARE(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    QVERIFY2(std::abs(got[i] - want[i]) <= 1e-12 * (1 + std::abs(want[i])),
             qPrintable(QString("%1: %2 vs %3").arg(i).arg(got[i]).arg(want[i])));
}
}  // namespace

class TestIoColumnMapping : public QObject {
  Q_OBJECT
 private slots:
  void findsTheHeaderAfterBomAndMetadata() {
    const HeaderLine h = findHeader(kMapped, "daq.csv", 2);
    QCOMPARE(h.text, std::string("Zeit;Winkel;Kanal 1"));  // the stored key: no BOM, no CR
    QCOMPARE(h.line, std::size_t(3));
    QCOMPARE(h.cells, (std::vector<std::string>{"Zeit", "Winkel", "Kanal 1"}));
    QVERIFY(h.delimiter == Delimiter::Semicolon);
    QCOMPARE(h.rows.size(), std::size_t(2));
    QCOMPARE(h.rows[0], (std::vector<double>{0, 0, 0.5}));  // decimal comma read
    QCOMPARE(h.rows[1], (std::vector<double>{10, 90, -1}));
  }

  void renamesOnlyTheHeader() {
    const std::string out = applyColumnMapping(kMapped, "daq.csv", zeitWinkelKanal());
    QCOMPARE(out, kStandard);  // same bytes as the standard file: metadata, CRLF and rows untouched
  }

  void mappedFileReadsAsTheStandardOne() {
    const RigRecording mapped = parseRigCsv(applyColumnMapping(kMapped, "daq.csv", zeitWinkelKanal()), "daq.csv");
    const RigRecording standard = parseRigCsv(kStandard, "std.csv");
    QCOMPARE(mapped.meta("rig"), std::string("RSSP-1"));
    QCOMPARE(mapped.trials.size(), std::size_t(1));
    QCOMPARE(mapped.trials[0].channels.size(), standard.trials[0].channels.size());
    for (std::size_t c = 0; c < standard.trials[0].channels.size(); ++c) {
      QCOMPARE(mapped.trials[0].channels[c].name, standard.trials[0].channels[c].name);
      QCOMPARE(mapped.trials[0].channels[c].unit, standard.trials[0].channels[c].unit);
      QCOMPARE(mapped.trials[0].channels[c].values, standard.trials[0].channels[c].values);
    }
    const RigTrial& t = mapped.trials[0];
    QCOMPARE(t.angle_source, standard.trials[0].angle_source);
    // By hand: 10 ms steps, 90° = pi/2, 1 g = 9.80665 m/s^2.
    compareNear(t.find("time_s")->values, {0.0, 0.010, 0.020});
    compareNear(t.find("crank_angle_rad")->values, {0.0, std::numbers::pi / 2, std::numbers::pi});
    QVERIFY(t.find("accel_x_mps2"));
    compareNear(t.find("accel_x_mps2")->values, {0.5 * 9.80665, -9.80665, 2 * 9.80665});
  }

  void pulseTwoAxesAndAnUnusedColumn() {
    // t,ang,a1,a2 style: comma file, a pulse instead of an angle, an extra column left unused.
    const ColumnMapping m{{{ColumnRole::Time, "s"}, {ColumnRole::Acceleration, "m/s^2"},
                           {ColumnRole::Acceleration, "mm/s^2"}, {ColumnRole::Unused, ""}, {ColumnRole::Pulse, ""}}};
    QCOMPARE(mappedHeaderNames(m),
             (std::vector<std::string>{"time[s]", "accel_x[m/s^2]", "accel_y[mm/s^2]", "unused_4", "tach"}));
    const std::string text = "t,a1,a2,temp,p\n0,1,1000,20,0\n0.25,2,2000,20,1\n0.5,3,3000,20,0\n0.75,4,4000,20,1\n"
                             "1.0,5,5000,20,0\n1.25,6,6000,20,1\n";
    const RigRecording r = parseRigCsv(applyColumnMapping(text, "t.csv", m), "t.csv");
    const RigTrial& t = r.trials.at(0);
    QVERIFY2(t.angle_source.find("pulse") != std::string::npos, t.angle_source.c_str());
    compareNear(t.find("accel_y_mps2")->values, {1, 2, 3, 4, 5, 6});  // mm/s^2 to m/s^2 by hand
    compareNear(t.find("accel_x_mps2")->values, {1, 2, 3, 4, 5, 6});
    QVERIFY(t.find("unused_4"));
  }

  void refusesIncompleteMappings() {
    using R = ColumnRole;
    QVERIFY(checkColumnMapping(zeitWinkelKanal(), 3).empty());
    QVERIFY(!checkColumnMapping(zeitWinkelKanal(), 4).empty());  // header of another width
    QVERIFY(!checkColumnMapping({{{R::Unused, ""}, {R::Angle, "deg"}, {R::Acceleration, "g"}}}, 3).empty());  // no time
    QVERIFY(!checkColumnMapping({{{R::Time, "s"}, {R::Unused, ""}, {R::Acceleration, "g"}}}, 3).empty());  // no angle/pulse
    QVERIFY(!checkColumnMapping({{{R::Time, "s"}, {R::Angle, "deg"}, {R::Unused, ""}}}, 3).empty());  // no acceleration
    QVERIFY(!checkColumnMapping({{{R::Time, "deg"}, {R::Angle, "deg"}, {R::Acceleration, "g"}}}, 3).empty());  // unit
    try {
      applyColumnMapping(kMapped, "daq.csv", {{{R::Time, "s"}, {R::Angle, "deg"}}});
      QFAIL("no ParseError");
    } catch (const ParseError& e) {
      QCOMPARE(e.line, std::size_t(3));  // at the header
    }
  }

  void roleNamesRoundTrip() {
    for (ColumnRole r : {ColumnRole::Unused, ColumnRole::Time, ColumnRole::Angle, ColumnRole::Pulse, ColumnRole::Trial,
                         ColumnRole::Acceleration}) {
      ColumnRole back = ColumnRole::Unused;
      QVERIFY(roleFromName(roleName(r), back));
      QVERIFY(back == r);
    }
  }
};

QTEST_APPLESS_MAIN(TestIoColumnMapping)
#include "test_io_column_mapping.moc"
