// MATLAB .mat import: a file written here with libmatio, holding the same
// channels as a rig CSV, reads back in SI; a NaN is located by element.
// Damaged files (found by fuzz/fuzz_mat) are refused with a clear error before
// libmatio trusts their declared sizes.
#include <QTemporaryDir>
#include <QtTest>

#include <matio.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "core/io/mat_reader.h"

namespace {
void writeVector(mat_t* mat, const char* name, std::vector<double> v) {
  size_t dims[2] = {v.size(), 1};
  matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0);
  Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
}
void writeVector(mat_t* mat, const char* name, std::vector<double> v, matio_compression z) {
  size_t dims[2] = {v.size(), 1};
  matvar_t* var = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0);
  Mat_VarWrite(mat, var, z);
  Mat_VarFree(var);
}
std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}
// A v5 file by hand: 116 bytes of text, 8 of subsystem offset, version 0x0100
// and "IM" (little endian), then `body`.
std::string v5File(const std::string& text, const std::string& body) {
  std::string h = text;
  h.resize(124, ' ');
  h += std::string("\x00\x01IM", 4);
  return h + body;
}
std::string le32(std::uint32_t v) {
  return {char(v & 0xff), char(v >> 8 & 0xff), char(v >> 16 & 0xff), char(v >> 24 & 0xff)};
}
std::string reasonOf(const std::string& path) {
  try {
    (void)jw::io::readMatFile(path);
  } catch (const jw::io::ParseError& e) {
    return e.reason;
  }
  return "(no error)";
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
  void compressedVariablesReadBack() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("z.mat").toStdString();
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    QVERIFY(mat);
    std::vector<double> t(2000), c(2000), a(2000);
    for (std::size_t i = 0; i < t.size(); ++i)
      t[i] = 0.001 * double(i), c[i] = 3.6 * double(i), a[i] = std::sin(0.01 * double(i));
    writeVector(mat, "time_s", t, MAT_COMPRESSION_ZLIB);
    writeVector(mat, "crank_angle_deg", c, MAT_COMPRESSION_ZLIB);
    writeVector(mat, "accel_x_mps2", a, MAT_COMPRESSION_ZLIB);
    std::string rig = "RSSP-1";
    size_t dims[2] = {1, rig.size()};
    matvar_t* var = Mat_VarCreate("rig", MAT_C_CHAR, MAT_T_UINT8, 2, dims, rig.data(), 0);
    Mat_VarWrite(mat, var, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(var);
    Mat_Close(mat);
    const auto rec = jw::io::readMatFile(path);
    QCOMPARE(rec.meta("rig"), rig);
    QCOMPARE(rec.trials.at(0).find("accel_x_mps2")->values, a);
  }
  // libmatio picks its reader from bytes 124..127 only: a file whose text
  // starts like HDF5 but carries the v5 mark is read as v5, so it is checked
  // as v5 (fuzz/regressions/mat/mat-oom-6612950a...: libmatio malloc'd 7.5 GB).
  void hdf5TextWithV5MarkIsCheckedAsV5() {
    QTemporaryDir dir;
    const std::string ok = dir.filePath("ok.mat").toStdString();
    mat_t* mat = Mat_CreateVer(ok.c_str(), nullptr, MAT_FT_MAT5);
    writeVector(mat, "time_s", {0.0, 0.001, 0.002});
    writeVector(mat, "crank_angle_deg", {0.0, 180.0, 360.0});
    writeVector(mat, "accel_x_mps2", {1.0, 2.0, 3.0});
    Mat_Close(mat);
    std::string bytes = readBytes(ok);
    bytes.replace(0, 4, "\x89HDF");
    writeBytes(ok, bytes);
    QCOMPARE(jw::io::readMatFile(ok).trials.at(0).find("accel_x_mps2")->values, (std::vector<double>{1, 2, 3}));

    // miMATRIX (14) declaring 4096 bytes with 8 following: element at byte 128.
    const std::string bad = dir.filePath("bad.mat").toStdString();
    writeBytes(bad, v5File("\x89HDF MATLAB 5.0 MAT-file", le32(14) + le32(4096) + std::string(8, '\0')));
    QCOMPARE(reasonOf(bad), std::string("not a readable MATLAB .mat file: element at byte 128 declares 4096 bytes, "
                                        "only 8 follow"));
    const std::string found = JW_SOURCE_DIR "/fuzz/regressions/mat/mat-oom-6612950a92553f19635fcd27fc5cfdf1fb9b767b";
    QVERIFY(reasonOf(found).rfind("not a readable MATLAB .mat file: ", 0) == 0);
  }
  // A struct's field pointers are allocated by libmatio as the dimensions
  // declare: a metadata struct reads; one declaring 1 x 2^31 elements of 2
  // fields in a few bytes is refused (fuzz: a 1 x 4e9 struct, calloc of 68 GB).
  void structArraysAreCountedBeforeLibmatio() {
    QTemporaryDir dir;
    const std::string ok = dir.filePath("meta.mat").toStdString();
    mat_t* mat = Mat_CreateVer(ok.c_str(), nullptr, MAT_FT_MAT5);
    const char* names[] = {"rig", "operator"};
    size_t one[2] = {1, 1};
    matvar_t* st = Mat_VarCreateStruct("metadata", 2, one, names, 2);
    std::string rig = "RSSP-1", op = "AB";
    size_t d1[2] = {1, rig.size()}, d2[2] = {1, op.size()};
    Mat_VarSetStructFieldByName(st, "rig", 0, Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, d1, rig.data(), 0));
    Mat_VarSetStructFieldByName(st, "operator", 0, Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, d2, op.data(), 0));
    // Uncompressed: libmatio 1.5.23 miscounts char fields in compressed
    // structs (its own reader then loses the second field).
    Mat_VarWrite(mat, st, MAT_COMPRESSION_NONE);
    Mat_VarFree(st);
    writeVector(mat, "time_s", {0.0, 0.001, 0.002});
    writeVector(mat, "crank_angle_deg", {0.0, 180.0, 360.0});
    writeVector(mat, "accel_x_mps2", {1.0, 2.0, 3.0});
    Mat_Close(mat);
    const auto rec = jw::io::readMatFile(ok);
    QCOMPARE(rec.meta("rig"), std::string("RSSP-1"));
    QCOMPARE(rec.meta("operator"), std::string("AB"));

    // miMATRIX of 64 bytes: flags (mxSTRUCT = 2), dims 1 x 2^31, name "m"
    // (small element), field name length 4 (small), names "a\0\0\0b\0\0\0".
    std::string m = le32(6) + le32(8) + le32(2) + le32(0);
    m += le32(5) + le32(8) + le32(1) + le32(0x80000000u);
    m += le32(1 << 16 | 1) + std::string("m\0\0\0", 4);
    m += le32(4 << 16 | 5) + le32(4);
    m += le32(1) + le32(8) + std::string("a\0\0\0b\0\0\0", 8);
    const std::string bad = dir.filePath("huge_struct.mat").toStdString();
    writeBytes(bad, v5File("MATLAB 5.0 MAT-file", le32(14) + le32(std::uint32_t(m.size())) + m));
    QCOMPARE(reasonOf(bad), std::string("not a readable MATLAB .mat file: the array at byte 128 declares "
                                        "more elements than the file holds"));
  }
  // libmatio reads array flags and dimensions at fixed offsets: a header in
  // another layout is refused, and so is a double array declaring 1 x 2^32-1
  // elements in 24 bytes of data (fuzz: libmatio malloc'd 4 GB).
  void arrayHeadersAreCheckedBeforeLibmatio() {
    QTemporaryDir dir;
    const std::string dims = le32(5) + le32(8) + le32(1) + le32(0xFFFFFFFFu);
    const std::string name = le32(1 << 16 | 1) + std::string("x\0\0\0", 4);
    const std::string data = le32(9) + le32(24) + std::string(24, '\0');
    const std::string big = le32(6) + le32(8) + le32(6) + le32(0) + dims + name + data;  // mxDOUBLE = 6
    const std::string bad = dir.filePath("big.mat").toStdString();
    writeBytes(bad, v5File("MATLAB 5.0 MAT-file", le32(14) + le32(std::uint32_t(big.size())) + big));
    QCOMPARE(reasonOf(bad), std::string("not a readable MATLAB .mat file: the array at byte 128 declares more "
                                        "elements than the file holds"));
    // Array flags as a small element (4 bytes in the tag): not what libmatio reads.
    const std::string odd = le32(4 << 16 | 6) + le32(6) + dims + name + data;
    writeBytes(bad, v5File("MATLAB 5.0 MAT-file", le32(14) + le32(std::uint32_t(odd.size())) + odd));
    QCOMPARE(reasonOf(bad), std::string("not a readable MATLAB .mat file: the array at byte 128 has a malformed "
                                        "header (array flags and dimensions)"));
  }
  // A compressed variable's inflated elements are checked like the file's: a
  // stream that is not zlib, and one whose inflated miMATRIX declares more
  // than it holds, are refused before libmatio allocates what they declare.
  void damagedCompressedVariablesAreRefused() {
    QTemporaryDir dir;
    const std::string junk = dir.filePath("junk.mat").toStdString();
    writeBytes(junk, v5File("MATLAB 5.0 MAT-file", le32(15) + le32(8) + "notzlib!"));
    QCOMPARE(reasonOf(junk), std::string("not a readable MATLAB .mat file: compressed element at byte 128: damaged "
                                         "zlib stream"));
    // zlib "stored" block (no compression) holding miMATRIX, 0xFFFFFF00 bytes declared, 8 present.
    const std::string inner = le32(14) + le32(0xFFFFFF00u) + std::string(8, '\0');
    std::string z = "\x78\x01";  // zlib header, no dictionary
    const auto n = static_cast<std::uint16_t>(inner.size());
    z += std::string{'\x01', char(n & 0xff), char(n >> 8), char(~n & 0xff), char((~n >> 8) & 0xff)};
    z += inner;
    std::uint32_t a = 1, b = 0;  // Adler-32 of `inner`, big endian
    for (unsigned char c : inner) a = (a + c) % 65521, b = (b + a) % 65521;
    const std::uint32_t adler = b << 16 | a;
    z += std::string{char(adler >> 24), char(adler >> 16 & 0xff), char(adler >> 8 & 0xff), char(adler & 0xff)};
    const std::string bomb = dir.filePath("bomb.mat").toStdString();
    writeBytes(bomb, v5File("MATLAB 5.0 MAT-file", le32(15) + le32(std::uint32_t(z.size())) + z));
    QCOMPARE(reasonOf(bomb), std::string("not a readable MATLAB .mat file: in the compressed element at byte 128: "
                                         "element at byte 0 declares 4294967040 bytes, only 8 follow"));
    // The same stream inflating past the memory limit is refused too.
    jw::io::ReadOptions small;
    small.max_file_bytes = 1000;
    std::vector<double> big(4000, 0.0);
    const std::string zeros = dir.filePath("zeros.mat").toStdString();
    mat_t* mat = Mat_CreateVer(zeros.c_str(), nullptr, MAT_FT_MAT5);
    writeVector(mat, "time_s", big, MAT_COMPRESSION_ZLIB);
    Mat_Close(mat);
    try {
      (void)jw::io::readMatFile(zeros, small);
      QFAIL("no error");
    } catch (const jw::io::ParseError& e) {
      QCOMPARE(e.reason, std::string("not a readable MATLAB .mat file: compressed element at byte 128: inflates to "
                                     "more than the memory limit"));
    }
  }
};

QTEST_APPLESS_MAIN(TestIoMat)
#include "test_io_mat.moc"
