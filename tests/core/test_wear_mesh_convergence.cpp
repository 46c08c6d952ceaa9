// The wear map of one steady Scheme 2 cycle converges as the shell mesh is
// refined: the maximum depth changes by less and less between successive
// refinements (each halving the spacing), within 2 % between the two finest;
// and the worn volume on the mesh tends to the global Archard form over the
// same cycle, V = k integral F_n |v_t| dt at the contact point (computed from
// the engine's contact samples without the mesh). The contact sampling rate is
// converged too (5 kHz against 20 kHz).
#include <QtTest>

#include <cmath>

#include "core/study/study.h"
#include "core/wear/wear_prediction.h"

using namespace jw;

class TestWearMeshConvergence : public QObject {
  Q_OBJECT
 private:
  study::Study st_;
  wear::WearResult runOnce(int nodes, double rate_hz) {
    wear::WearOptions o;
    o.cycles = 1;
    o.mesh_nodes = nodes;
    o.sample_rate_hz = rate_hz;
    return wear::predictWear(st_, o);
  }

 private slots:
  void initTestCase() { st_ = study::loadStudyFile(JW_SOURCE_DIR "/resources/studies/rssp-reference.json", 2); }

  void maxDepthConvergesWithTheMesh() {
    std::vector<double> dmax, vol;
    double globalV = 0.0;
    const int cells[] = {48, 96, 192, 384};  // 13.8k, 55k, 221k, 885k nodes
    for (int N : cells) {
      const wear::WearResult r = runOnce(6 * N * N, 10000.0);
      dmax.push_back(r.max_depth_m);
      vol.push_back(r.worn_volume_m3);
      globalV = r.wear_coefficient_m2_per_N * r.sliding_work_per_cycle_J;
      qInfo("N %d: %d nodes, spacing %.4f mm: max depth %.5e m, worn volume %.5e m^3 (global k int F v dt %.5e)", N,
            r.mesh.nodeCount(), r.mesh.meanSpacing_m() * 1e3, r.max_depth_m, r.worn_volume_m3, globalV);
    }
    const double d01 = std::abs(dmax[1] - dmax[0]) / dmax[3], d12 = std::abs(dmax[2] - dmax[1]) / dmax[3],
                 d23 = std::abs(dmax[3] - dmax[2]) / dmax[3];
    qInfo("successive changes of the max depth: %.2f %%, %.2f %%, %.2f %%", 100 * d01, 100 * d12, 100 * d23);
    QVERIFY(d23 < 0.02);
    QVERIFY(d23 < d01);
    QVERIFY(dmax[3] > 0.0);
    // Worn volume: the local form on the finest mesh equals the global form within 2 %.
    QVERIFY2(std::abs(vol[3] - globalV) < 0.02 * globalV, qPrintable(QString("%1 vs %2").arg(vol[3]).arg(globalV)));
    QVERIFY(std::abs(vol[3] - globalV) <= std::abs(vol[0] - globalV) + 1e-3 * globalV);
  }

  void sampleRateIsConverged() {
    const wear::WearResult a = runOnce(221184, 5000.0), b = runOnce(221184, 20000.0);
    qInfo("max depth %.5e m at 5 kHz, %.5e m at 20 kHz", a.max_depth_m, b.max_depth_m);
    QVERIFY(std::abs(a.max_depth_m - b.max_depth_m) < 0.01 * b.max_depth_m);
    QVERIFY(std::abs(a.worn_volume_m3 - b.worn_volume_m3) < 0.01 * b.worn_volume_m3);
  }
};

QTEST_APPLESS_MAIN(TestWearMeshConvergence)
#include "test_wear_mesh_convergence.moc"
