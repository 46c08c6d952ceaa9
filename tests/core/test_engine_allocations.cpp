// The engine allocates nothing per right-hand-side evaluation (issue 16): a
// counting global operator new sees zero allocations across many evaluations
// after a warm-up, for Scheme 2 (clearance contact with friction) and the
// IFToMM free mechanism, with and without the contact samples the outputs ask
// for; and integration allocates nothing per step beyond rare projections.
#include <QtTest>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/multibody/integrator.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

namespace {
std::atomic<long> gAllocations{0};
}

// Replaces the global allocation functions for this executable: every new counts.
void* operator new(std::size_t n) {
  gAllocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  gAllocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace jw;

namespace {
const std::string kReference = std::string(JW_SOURCE_DIR) + "/resources/studies/rssp-reference.json";
const std::string kIftomm = std::string(JW_SOURCE_DIR) + "/resources/studies/iftomm-spatial-slider-crank.json";

// Allocations in n evaluations (with the contact samples and the sensor signal,
// an output sample's work) at states along a short integration, after a warm-up.
long allocationsPerEvaluations(const study::Study& st, int n, bool withContacts) {
  mb::System sys(st.model);
  mb::State y = sim::consistentInitialState(st, sys);
  mb::Integrator integ(sys, st.run.integrator);
  double t = 0.0;
  integ.integrate(y, t, 0.05, {}, {});  // into the motion (and, for Scheme 2, into contact)
  mb::State dydt(y.size());
  std::vector<mb::ContactSample> contacts;
  for (int k = 0; k < 10; ++k) sys.evaluate(y, dydt, t, withContacts ? &contacts : nullptr);  // warm-up
  const long before = gAllocations.load();
  for (int k = 0; k < n; ++k) {
    y[sys.uOffset(0)] += 1e-9;  // a different state each time
    sys.evaluate(y, dydt, t + 1e-6 * k, withContacts ? &contacts : nullptr);
    if (withContacts) (void)sys.sensorSignal_mps2(y, dydt, t);  // what an output sample asks for too
  }
  return gAllocations.load() - before;
}
}  // namespace

class TestEngineAllocations : public QObject {
  Q_OBJECT

 private slots:
  void noAllocationPerEvaluation() {
    const study::Study s2 = study::loadStudyFile(kReference, 2);
    const study::Study iftomm = study::loadStudyFile(kIftomm, std::nullopt);
    QCOMPARE(allocationsPerEvaluations(s2, 1000, false), 0L);
    QCOMPARE(allocationsPerEvaluations(s2, 1000, true), 0L);
    QCOMPARE(allocationsPerEvaluations(iftomm, 1000, false), 0L);
  }

  void integrationAllocatesOnlyPerCall() {
    // A steady stretch of Scheme 2: what allocates is the call's own setup (the
    // stepper's state vectors), events (amortised growth of the list) and the
    // rare coordinate projections; nothing per step or per evaluation.
    const study::Study st = study::loadStudyFile(kReference, 2);
    mb::System sys(st.model);
    mb::State y = sim::consistentInitialState(st, sys);
    mb::Integrator integ(sys, st.run.integrator);
    double t = 0.0;
    integ.integrate(y, t, 0.5, {}, {});
    const mb::IntegrationStats s0 = integ.stats();
    const long before = gAllocations.load();
    integ.integrate(y, t, 1.0, {}, {});
    const long allocations = gAllocations.load() - before;
    const long steps = integ.stats().steps - s0.steps, evaluations = integ.stats().rhs_evaluations - s0.rhs_evaluations;
    const long projections = integ.stats().projections - s0.projections;
    qInfo("0.5 s of Scheme 2: %ld steps, %ld evaluations, %ld projections, %ld allocations (%.2g per evaluation)", steps,
          evaluations, projections, allocations, static_cast<double>(allocations) / static_cast<double>(evaluations));
    QVERIFY(steps > 1000);
    QCOMPARE_LE(allocations, 40 + 30 * projections);
  }
};

QTEST_APPLESS_MAIN(TestEngineAllocations)
#include "test_engine_allocations.moc"
