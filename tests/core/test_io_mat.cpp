// MATLAB .mat import: a file written here with libmatio, holding the same
// channels as a rig CSV, reads back in SI; a NaN is located by element.
#include <QTemporaryDir>
#include <QtTest>

#include <matio.h>

#include <cmath>
#include <numbers>

#include "core/io/mat_reader.h"

namespace {
void writeVector(mat_t* mat, const char* name, std::vector<double> v) {
  size_t dims[2] = {v.size(), 1};
  matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0);
  Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
}
void writeString(mat_t* mat, const char* name, std::string s) {
  size_t dims[2] = {1, s.size()};
  matvar_t* var = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, s.data(), 0);
  Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
}
}  // namespace

class TestIoMat : public QObject {
  Q_OBJECT
 private slots:
  void readsChannelsAndMetadata() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("rig.mat").toStdString();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    QVERIFY(mat);
    writeString(mat, "rig", "RSSP-1");
    writeString(mat, "scheme", "3");
    writeVector(mat, "sample_rate_hz", {1000.0});
    writeVector(mat, "time_s", {0.0, 0.001, 0.002});
    writeVector(mat, "crank_angle_deg", {0.0, 180.0, 360.0});
    writeVector(mat, "accel_x_mps2", {1.0, -2.0, 3.0});
    writeVector(mat, "disp_x_mm", {280.0, 281.0, 282.0});
    Mat_Close(mat);

    QVERIFY(jw::io::looksLikeMatFile(path));
    const auto rec = jw::io::readMatFile(path);
    QCOMPARE(rec.format, std::string("MATLAB .mat"));
    QCOMPARE(rec.meta("rig"), std::string("RSSP-1"));
    QCOMPARE(rec.meta("scheme"), std::string("3"));
    const auto& t = rec.trials.at(0);
    QCOMPARE(t.find("time_s")->sample_rate_hz, 1000.0);
    QCOMPARE(t.find("crank_angle_rad")->values[1], std::numbers::pi);
    QCOMPARE(t.find("accel_x_mps2")->values, (std::vector<double>{1.0, -2.0, 3.0}));
    QCOMPARE(t.find("disp_x_m")->values[2], 0.282);
  }
  void badNaNIsLocatedByElementAndVariable() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("nan.mat").toStdString();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    writeVector(mat, "time_s", {0.0, 0.001, 0.002});
    writeVector(mat, "accel_x_mps2", {1.0, NAN, 3.0});
    Mat_Close(mat);
    try {
      jw::io::readMatFile(path);
      QFAIL("no error");
    } catch (const jw::io::ParseError& e) {
      QCOMPARE(e.line, std::size_t(2));    // element 2
      QCOMPARE(e.column, std::size_t(2));  // second variable
      QVERIFY(e.reason.find("NaN or infinite value in variable 'accel_x_mps2'") == 0);
    }
  }
  void badVariablesOfDifferentLength() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("len.mat").toStdString();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    writeVector(mat, "time_s", {0.0, 0.001, 0.002});
    writeVector(mat, "accel_x_mps2", {1.0, 2.0});
    Mat_Close(mat);
    QVERIFY_THROWS_EXCEPTION(jw::io::ParseError, jw::io::readMatFile(path));
  }
};

QTEST_APPLESS_MAIN(TestIoMat)
#include "test_io_mat.moc"
