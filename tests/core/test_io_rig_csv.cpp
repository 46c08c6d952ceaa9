// The rig-CSV reader: every layout variant of docs/measured-data.md and
// one test per bad-input case, each checking file, line, column and reason.
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/io/rig_recording.h"

using jw::io::ParseError;
using jw::io::parseRigCsv;
using jw::io::readRigCsv;

namespace {
const char* kHeader = "# rig: RSSP-1\n# scheme: 2\n# crank_speed_rpm: 60\n# sample_rate_hz: 4\n# sensor: DYTRAN 3097A2\n";

// Expects parse to throw a ParseError at (line, column) whose reason contains `reason`.
void expectError(const std::string& text, std::size_t line, std::size_t column, const char* reason) {
  try {
    parseRigCsv(text, "bad.csv");
    QFAIL("no ParseError");
  } catch (const ParseError& e) {
    QCOMPARE(e.file, std::string("bad.csv"));
    QCOMPARE(e.line, line);
    QCOMPARE(e.column, column);
    if (e.reason.find(reason) == std::string::npos) QFAIL(("reason was: " + e.reason).c_str());
    QVERIFY(std::string(e.what()).rfind("bad.csv:" + std::to_string(line) + ":" + std::to_string(column) + ": ", 0) == 0);
  }
}
}  // namespace

class TestIoRigCsv : public QObject {
  Q_OBJECT
 private slots:
  void metadataAndUnitsConvertToSi() {
    const auto rec = parseRigCsv(std::string(kHeader) +
                                     "time[ms],crank_angle_deg,accel_x[g],accel_y[mm/s^2],disp_x[mm],vel_x[mm/s]\n"
                                     "0,0,1,1000,280,5\n250,90,-0.5,2000,281,6\n",
                                 "a.csv");
    QCOMPARE(rec.meta("rig"), std::string("RSSP-1"));
    QCOMPARE(rec.meta("sensor"), std::string("DYTRAN 3097A2"));  // unknown keys are kept
    QCOMPARE(rec.trials.size(), std::size_t(1));
    const auto& t = rec.trials[0];
    QCOMPARE(t.angle_source, std::string("crank_angle column"));
    QCOMPARE(t.find("time_s")->values[1], 0.25);
    QCOMPARE(t.find("time_s")->sample_rate_hz, 4.0);
    QCOMPARE(t.find("crank_angle_rad")->values[1], std::numbers::pi / 2);
    QCOMPARE(t.find("accel_x_mps2")->values[0], 9.80665);
    QCOMPARE(t.find("accel_x_mps2")->values[1], -0.5 * 9.80665);
    QCOMPARE(t.find("accel_x_mps2")->unit, std::string("m/s^2"));
    QCOMPARE(t.find("accel_y_mps2")->values[1], 2.0);
    QCOMPARE(t.find("disp_x_m")->values[0], 0.28);
    QCOMPARE(t.find("vel_x_mps")->values[1], 0.006);
  }
  void semicolonDecimalCommaBomCrlf() {
    const std::string text = "\xEF\xBB\xBF# scheme: 3\r\ntime_s;crank_angle[rad];accel_x[m/s^2]\r\n0,0;0,5;1,25\r\n0,5;1,0;-2,5\r\n";
    const auto rec = parseRigCsv(text, "a.csv");
    QCOMPARE(rec.meta("scheme"), std::string("3"));
    const auto& t = rec.trials[0];
    QCOMPARE(t.find("accel_x_mps2")->values[0], 1.25);
    QCOMPARE(t.find("accel_x_mps2")->values[1], -2.5);
    QCOMPARE(t.find("crank_angle_rad")->values[1], 1.0);
    QCOMPARE(t.find("time_s")->sample_rate_hz, 2.0);  // no metadata: (n-1)/duration
  }
  void tabAndSpaceDelimiters() {
    for (const std::string sep : {"\t", "   "}) {
      const auto rec = parseRigCsv("time_s" + sep + "crank_angle_deg" + sep + "accel_x[m/s^2]\n0" + sep + "0" + sep +
                                       "1.5\n  0.1" + sep + "36" + sep + "-1e-3\n",
                                   "a.csv");
      QCOMPARE(rec.trials[0].find("accel_x_mps2")->values[1], -1e-3);
      QCOMPARE(rec.trials[0].find("time_s")->values[1], 0.1);
    }
  }
  void trialColumnKeepsTrialsApart() {
    const auto rec = parseRigCsv("trial,time_s,crank_angle_deg,accel_x[m/s^2]\n1,0,0,1\n1,0.1,36,2\n2,0,0,3\n2,0.1,36,4\n2,0.2,72,5\n",
                                 "a.csv");
    QCOMPARE(rec.trials.size(), std::size_t(2));
    QCOMPARE(rec.trials[0].number, 1);
    QCOMPARE(rec.trials[1].number, 2);
    QCOMPARE(rec.trials[1].find("accel_x_mps2")->values, (std::vector<double>{3, 4, 5}));
    QCOMPARE(rec.trials[0].find("time_s")->values.size(), std::size_t(2));
  }
  void trialFromMetadata() {
    const auto rec = parseRigCsv("# trial: 4\ntime_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n1,1,1\n", "a.csv");
    QCOMPARE(rec.trials[0].number, 4);
  }
  void angleFromOncePerRevolutionPulse() {
    // Pulses rise between samples 2-3 and 6-7 (t = 0.25 and 0.65 s at the mid
    // threshold 2.5 V): 0.4 s per revolution; at t = 0.45 s the angle is pi.
    std::string text = "time_s,tach,accel_x[m/s^2]\n";
    const double v[] = {0, 0, 0, 5, 0, 0, 0, 5, 0, 0};
    for (int i = 0; i < 10; ++i) text += std::to_string(0.1 * i) + "," + std::to_string(v[i]) + ",0\n";
    const auto rec = parseRigCsv(text, "a.csv");
    const auto& t = rec.trials[0];
    QVERIFY(t.angle_source.find("tach pulse (2 pulses") == 0);
    const auto& a = t.find("crank_angle_rad")->values;
    // Sample 4 is t = 0.4: (0.4 - 0.25) / 0.4 rev = 0.375 rev.
    QVERIFY(std::abs(a[4] - 2 * std::numbers::pi * 0.375) < 1e-12);
    // Sample 0 (t = 0) extrapolates back: -0.25 / 0.4 rev.
    QVERIFY(std::abs(a[0] + 2 * std::numbers::pi * 0.625) < 1e-12);
    // Sample 9 (t = 0.9) after the last edge: 1 + 0.25 / 0.4 rev.
    QVERIFY(std::abs(a[9] - 2 * std::numbers::pi * 1.625) < 1e-12);
  }
  void angleFromNominalSpeedWithoutAngleOrPulse() {
    const auto rec = parseRigCsv("# crank_speed_rpm: 30\ntime_s,accel_x[m/s^2]\n0,1\n0.5,1\n", "a.csv");
    const auto& t = rec.trials[0];
    QVERIFY(t.angle_source.find("nominal crank speed") == 0);
    QCOMPARE(t.find("crank_angle_rad")->values[1], std::numbers::pi / 2);  // 30 rpm = pi rad/s, 0.5 s
  }
  void readsFromFile() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("r.csv").toStdString();
    std::ofstream(path) << "time_s,crank_angle_deg,accel_z[m/s^2]\n0,0,1\n1,1,2\n";
    QCOMPARE(readRigCsv(path).trials[0].find("accel_z_mps2")->values[1], 2.0);
  }

  // ---- what spreadsheets and DAQ software (LabVIEW) write ----
  void spreadsheetAllFieldsQuotedUnitsInRoundBrackets() {
    // Every cell quoted, metadata as one quoted cell padded with empty cells,
    // names with spaces and units in round brackets.
    const auto rec = parseRigCsv("\"# rig: RSSP-1\",,\n"
                                 "\"# sensor: DYTRAN 3097A2, axis x along the guide\",,\n"
                                 "\"Time (s)\",\"Crank angle (deg)\",\"Accel X (g)\"\n"
                                 "\"0\",\"0\",\"1\"\n"
                                 "\"0.25\",\"90\",\"-0.5\"\n",
                                 "a.csv");
    QCOMPARE(rec.meta("rig"), std::string("RSSP-1"));
    QCOMPARE(rec.meta("sensor"), std::string("DYTRAN 3097A2, axis x along the guide"));  // the comma is text
    const auto& t = rec.trials[0];
    QCOMPARE(t.angle_source, std::string("crank_angle column"));
    QCOMPARE(t.find("time_s")->values[1], 0.25);
    QCOMPARE(t.find("crank_angle_rad")->values[1], std::numbers::pi / 2);
    QCOMPARE(t.find("accel_x_mps2")->values[0], 9.80665);  // "Accel X (g)" is accel_x in m/s^2
    QCOMPARE(t.find("accel_x_mps2")->values[1], -0.5 * 9.80665);
    QCOMPARE(t.channels.size(), std::size_t(3));
  }
  void unquotedUnitsInRoundBracketsAndAfterASpace() {
    const auto rec = parseRigCsv("Time (ms),crank angle (rad),accel_x m/s^2,Accel Y ( mm/s^2 ),disp x mm,Accel Z\n"
                                 "0,0,1,1000,280,7\n500,2,2,3000,281,8\n",
                                 "a.csv");
    const auto& t = rec.trials[0];
    QCOMPARE(t.find("time_s")->values[1], 0.5);
    QCOMPARE(t.find("crank_angle_rad")->values[1], 2.0);
    QCOMPARE(t.find("accel_x_mps2")->values[1], 2.0);
    QCOMPARE(t.find("accel_y_mps2")->values[1], 3.0);
    QCOMPARE(t.find("disp_x_m")->values[0], 0.28);
    QCOMPARE(t.find("accel_z")->values[1], 8.0);  // "Z" is no unit: a channel without one, named as ours
  }
  void quotedCellsWithDelimitersDoubledQuotesAndLineBreaks() {
    // A doubled quote is one quote; a comma or a line break inside quotes is text
    // (the line break counts as a line: the error below is on line 5).
    const std::string head = "\"# operator: J. \"\"Jo\"\" O'Brien, lab 2\"\n"
                             "time_s,crank_angle_deg,\"disp x, along the guide [mm]\",\"Accel X\n(g)\"\n";
    const auto rec = parseRigCsv(head + "0,0,280,\"1\"\n0.5,\"180\",281,2\n", "a.csv");
    QCOMPARE(rec.meta("operator"), std::string("J. \"Jo\" O'Brien, lab 2"));
    QCOMPARE(rec.trials[0].find("accel_x_mps2")->values[1], 2 * 9.80665);
    QCOMPARE(rec.trials[0].find("disp_x,_along_the_guide_m")->values[1], 0.281);
    QCOMPARE(rec.trials[0].find("crank_angle_rad")->values[1], std::numbers::pi);
    expectError(head + "0,0,280,1\n0.5,180,281,\"2x\"\n", 5, 13, "'2x' is not a number");
  }
  void quotedSemicolonDecimalCommaBomCrlf() {
    const std::string text = "\xEF\xBB\xBF\"time [s]\";\"crank_angle [deg]\";\"accel_x [m/s^2]\"\r\n"
                             "\"0,0\";\"0\";\"1,25\"\r\n\"0,5\";\"90\";\"-2,5\"\r\n";
    const auto rec = parseRigCsv(text, "a.csv");
    const auto& t = rec.trials[0];
    QCOMPARE(t.find("accel_x_mps2")->values[0], 1.25);
    QCOMPARE(t.find("accel_x_mps2")->values[1], -2.5);
    QCOMPARE(t.find("time_s")->values[1], 0.5);
    QCOMPARE(t.find("crank_angle_rad")->values[1], std::numbers::pi / 2);
  }
  void quotedTabAndSpaceDelimited() {
    for (const std::string sep : {"\t", "  "}) {
      const auto rec = parseRigCsv("\"Time (s)\"" + sep + "\"Crank angle (deg)\"" + sep + "\"Accel X (m/s^2)\"\r\n\"0\"" +
                                       sep + "\"0\"" + sep + "\"1.5\"\r\n0.1" + sep + "36" + sep + "\" -1e-3 \"\r\n",
                                   "a.csv");
      QCOMPARE(rec.trials[0].find("accel_x_mps2")->values[1], -1e-3);
      QCOMPARE(rec.trials[0].find("time_s")->values[1], 0.1);
    }
  }
  void unquotedFileWithAQuoteInAComment() {
    // '#' lines are kept as written: a lone '"' there opens nothing.
    const auto rec = parseRigCsv("# stylus: 0.5\" tip\ntime_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n# 12\" cable\n1,1,2\n",
                                 "a.csv");
    QCOMPARE(rec.meta("stylus"), std::string("0.5\" tip"));
    QCOMPARE(rec.trials[0].find("accel_x_mps2")->values, (std::vector<double>{1, 2}));
  }

  // ---- bad input: one test per case of docs/measured-data.md ----
  void badQuoteNotClosed() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,3,\"1.2\n0.2,6,1\n", 3, 7, "quote not closed");
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n\"", 3, 1, "quote not closed");  // a lone quote at the end
    expectError("\"time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n", 1, 1, "quote not closed");
  }
  void badTimeNotIncreasingAfterALineBreakInQuotes() {
    // Found after parsing (by the locator): the line counts the break inside the header's quotes.
    expectError("\"Time\n(s)\",\"Crank angle (deg)\",\"Accel X (g)\"\n\"0\",\"0\",\"1\"\n \"0\",\"1\",\"1\"\n", 4, 2,
                "time is not strictly increasing");
  }
  void badTextAfterClosingQuote() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,\"1\"2\n", 2, 8, "text after the closing quote");
  }
  void badEmptyQuotedCell() { expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,\"\",1\n", 2, 3, "empty cell"); }
  void badQuotedRowWithTooFewCells() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n\"0\",\"0\",\"1\"\n\"0.1\",\"3\"\n", 3, 10, "row has 2 cells, the header has 3");
  }
  void badUnknownUnitInRoundBrackets() {
    expectError("\"time_s\",\"accel_x (furlong/s^2)\"\n0,1\n", 1, 11, "unknown unit 'furlong/s^2'");
  }

  void badNonNumericCell() { expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,3,1.2x\n", 3, 7, "'1.2x' is not a number"); }
  void badEmptyCell() { expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,,1\n", 2, 3, "empty cell"); }
  void badRowWithTooManyCells() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,3,1,7\n", 3, 9, "row has 4 cells, the header has 3");
  }
  void badRowWithTooFewCells() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,3\n", 3, 6, "row has 2 cells, the header has 3");
  }
  void badTimeNotIncreasing() {
    expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n0.1,3,1\n0.1,6,1\n", 4, 1, "time is not strictly increasing");
  }
  void badNaN() { expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,nan\n", 2, 5, "NaN or infinite value"); }
  void badInfinite() { expectError("time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n1,-inf,1\n", 3, 3, "NaN or infinite value"); }
  void badUnknownUnit() {
    expectError("# scheme: 1\ntime_s,crank_angle_deg,accel_x[furlong/s^2]\n0,0,1\n", 2, 24, "unknown unit 'furlong/s^2'");
  }
  void badEmptyFile() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("empty.csv").toStdString();
    std::ofstream{path};
    try {
      readRigCsv(path);
      QFAIL("no error");
    } catch (const ParseError& e) {
      QCOMPARE(e.file, path);
      QCOMPARE(e.line, std::size_t(1));
      QCOMPARE(e.column, std::size_t(1));
      QCOMPARE(e.reason, std::string("empty file"));
    }
    expectError("# only metadata\n\n", 2, 1, "empty file: no header line");
  }
  void badNotText() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("binary.csv").toStdString();
    std::ofstream(path, std::ios::binary) << std::string("time_s\nab\0\x01\x02", 12);
    try {
      readRigCsv(path);
      QFAIL("no error");
    } catch (const ParseError& e) {
      QCOMPARE(e.line, std::size_t(2));
      QCOMPARE(e.column, std::size_t(3));
      QCOMPARE(e.reason, std::string("the file is not text (NUL byte)"));
    }
  }
  void badTooLargeForMemoryLimit() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("big.csv").toStdString();
    std::ofstream(path) << "time_s,crank_angle_deg,accel_x[m/s^2]\n0,0,1\n1,1,1\n";  // 38 + 6 + 6 = 50 bytes
    jw::io::ReadOptions opts;
    opts.max_file_bytes = 49;
    try {
      readRigCsv(path, opts);
      QFAIL("no error");
    } catch (const ParseError& e) {
      QCOMPARE(e.file, path);
      QVERIFY(e.reason.find("file of 50 bytes exceeds the memory limit of 49 bytes") == 0);
    }
    opts.max_file_bytes = 50;
    QCOMPARE(readRigCsv(path, opts).trials.size(), std::size_t(1));
  }
  void badNoTimeColumn() { expectError("crank_angle_deg,accel_x[m/s^2]\n0,1\n", 1, 0, "no time column"); }
  void badNoAccelerationChannel() { expectError("time_s,crank_angle_deg,disp_x[m]\n0,0,1\n", 1, 0, "no acceleration channel"); }
  void cancelFromProgressCallback() {
    std::string text = "time_s,crank_angle_deg,accel_x[m/s^2]\n";
    for (int i = 0; i < 70000; ++i) text += std::to_string(i) + ",0,1\n";
    jw::io::ReadOptions opts;
    double last = 0;
    opts.progress = [&](double f) { last = f; return false; };
    QVERIFY_THROWS_EXCEPTION(jw::io::Cancelled, parseRigCsv(text, "a.csv", opts));
    QVERIFY(last > 0.5 && last < 1.0);
  }
};

QTEST_APPLESS_MAIN(TestIoRigCsv)
#include "test_io_rig_csv.moc"
