// Every input the fuzzers found (fuzz/regressions/<target>/) and every seed
// (fuzz/corpus/<target>/) replayed through the fuzz targets' own harnesses,
// compiled here without libFuzzer: a harness aborts when an importer crashes,
// lets an undocumented exception escape or accepts non-finite data, which
// fails this test. The targets' checks are the contract; nothing is compared
// with a stored output.
#include <QDir>
#include <QFile>
#include <QtTest>

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#define LLVMFuzzerTestOneInput jwFuzzRigCsv
#include "fuzz/fuzz_rig_csv.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput jwFuzzWear
#include "fuzz/fuzz_wear.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput jwFuzzStudyJson
#include "fuzz/fuzz_study_json.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput jwFuzzMat
#include "fuzz/fuzz_mat.cpp"
#undef LLVMFuzzerTestOneInput

namespace {
using Harness = int (*)(const std::uint8_t*, std::size_t);
const std::map<QString, Harness> kTargets = {
    {"rig_csv", jwFuzzRigCsv}, {"wear", jwFuzzWear}, {"study_json", jwFuzzStudyJson}, {"mat", jwFuzzMat}};

// Runs every file of fuzz/<kind>/<target>; returns how many.
int replay(const QString& kind, const QString& target) {
  const QDir dir(QStringLiteral(JW_SOURCE_DIR "/fuzz/") + kind + "/" + target);
  int n = 0;
  for (const QString& name : dir.entryList(QDir::Files)) {
    QFile f(dir.filePath(name));
    if (!f.open(QIODevice::ReadOnly)) continue;
    const QByteArray bytes = f.readAll();
    qInfo("%s/%s/%s (%lld bytes)", qPrintable(kind), qPrintable(target), qPrintable(name),
          static_cast<long long>(bytes.size()));
    kTargets.at(target)(reinterpret_cast<const std::uint8_t*>(bytes.constData()),
                        static_cast<std::size_t>(bytes.size()));
    ++n;
  }
  return n;
}
}  // namespace

class TestFuzzRegressions : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { qputenv("JW_FUZZ_TMPDIR", QDir::tempPath().toUtf8()); }
  void regressionsReplayWithoutCrash_data() {
    QTest::addColumn<QString>("target");
    QTest::addColumn<int>("at_least");  // inputs kept so far: a lost file shows
    QTest::newRow("rig_csv") << "rig_csv" << 1;
    QTest::newRow("study_json") << "study_json" << 1;
    QTest::newRow("mat") << "mat" << 8;
  }
  void regressionsReplayWithoutCrash() {
    QFETCH(QString, target);
    QFETCH(int, at_least);
    QVERIFY(replay("regressions", target) >= at_least);
  }
  void seedsReplayWithoutCrash() {
    for (const auto& [target, harness] : kTargets) QVERIFY2(replay("corpus", target) > 0, qPrintable(target));
  }
  void cleanupTestCase() {  // fuzz_mat's file, left after inputs that read
    QFile::remove(QDir::temp().filePath(QStringLiteral("jw-fuzz-mat-%1.mat").arg(QCoreApplication::applicationPid())));
  }
};

QTEST_GUILESS_MAIN(TestFuzzRegressions)
#include "test_fuzz_regressions.moc"
