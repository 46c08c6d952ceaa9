#include "core/analysis/explain.h"

#include <fftw3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <numbers>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <ceres/ceres.h>

#include "core/analysis/effect_library.h"
#include "core/analysis/explain_internal.h"
#include "core/signal/crank_resampling.h"
#include "core/signal/crank_trimming.h"
#include "core/signal/phase_averaging.h"
#include "core/sim/driven_run.h"
#include "core/study/study.h"

namespace jw::analysis {

using nlohmann::json;
using detail::cd;
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

namespace detail {

std::mutex& fftwMutex() {
  static std::mutex m;
  return m;
}

std::vector<cd> rfft(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<cd> out(n / 2 + 1);
  if (n == 0) return out;
  std::vector<double> in(x);
  std::lock_guard<std::mutex> lock(fftwMutex());
  fftw_plan p = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);
  for (auto& c : out) c /= static_cast<double>(n);
  return out;
}

std::vector<double> irfft(std::vector<cd> X, int n) {
  std::vector<double> out(n);
  if (n == 0) return out;
  X.resize(n / 2 + 1);
  std::lock_guard<std::mutex> lock(fftwMutex());
  fftw_plan p = fftw_plan_dft_c2r_1d(n, reinterpret_cast<fftw_complex*>(X.data()), out.data(), FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);
  return out;
}

double periodicSample(const std::vector<double>& th, const std::vector<double>& v, double phi) {
  const std::size_t n = th.size();
  if (n == 0) return 0.0;
  if (n == 1) return v[0];
  double u = th[0] + std::fmod(std::fmod(phi - th[0], kTwoPi) + kTwoPi, kTwoPi);
  if (u >= th[n - 1]) {
    // wrap: between the last sample and the first one a revolution later
    const double t1 = th[0] + kTwoPi;
    if (u > t1) u -= kTwoPi;
    if (u >= th[n - 1]) {
      const double s = t1 > th[n - 1] ? (u - th[n - 1]) / (t1 - th[n - 1]) : 0.0;
      return v[n - 1] + s * (v[0] - v[n - 1]);
    }
  }
  const auto it = std::upper_bound(th.begin(), th.end(), u);
  const std::size_t j = std::max<std::size_t>(1, static_cast<std::size_t>(it - th.begin())) - 1;
  const std::size_t k = std::min(j + 1, n - 1);
  const double d = th[k] - th[j];
  const double s = d > 0 ? (u - th[j]) / d : 0.0;
  return v[j] + s * (v[k] - v[j]);
}

int harmonicBand(int k) {
 if (k == 0) return 0;
  if (k < 64) return 1 + k / 8;
  return 9 + static_cast<int>(std::floor(4.0 * std::log2(k / 64.0)));
}

}  // namespace detail

using detail::harmonicBand;
using detail::periodicSample;
using detail::rfft;

namespace {

// The phase-locked fit is kept when its chi^2 per degree of freedom is at most this.
constexpr double kLockChi2PerDof = 2.0;

double chi2Quantile(double dof, double p) {
  boost::math::chi_squared d(std::max(dof, 1e-3));
  return boost::math::quantile(d, p);
}
double chi2Survival(double dof, double x) {
  if (x <= 0) return 1.0;
  boost::math::chi_squared d(std::max(dof, 1e-3));
  return boost::math::cdf(boost::math::complement(d, x));
}

std::string fmtNum(double v, int prec = 3) {
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

// One engine run reduced to what the analysis needs.
struct Sim {
  bool ok = false;
  std::string error;
  std::vector<double> th, s, v, a, fc, t;  // angle (unwrapped, or nominal speed x time), sensor, slider v/a, contact force
  std::vector<cd> S;                        // crank harmonics of s
  std::size_t events = 0;
};

Sim runSim(const json& studyJson, int cycles, bool pseudo, double omega) {
  Sim out;
  try {
    json doc = studyJson;
    doc.erase("schemes");
    const study::Study st = study::buildStudy(doc, std::nullopt);
    sim::RunOptions ro;
    ro.cycles = cycles;
    const sim::RunResult r = sim::runStudy(st, ro);
    const std::size_t n = r.time_s.size();
    out.t = r.time_s;
    out.th.resize(n);
    std::vector<double> raw(n);
    for (std::size_t i = 0; i < n; ++i) raw[i] = r.crank_angle_deg[i] * kPi / 180.0;
    raw = signal::unwrapAngle(raw);
    // pseudo angle: the simulation's own mean crank speed times time (as the
    // measured trials' angle is their own estimated mean speed times time)
    double w = omega;
    if (pseudo && n > 1 && r.time_s.back() > r.time_s.front())
      w = std::abs(raw.back() - raw.front()) / (r.time_s.back() - r.time_s.front());
    for (std::size_t i = 0; i < n; ++i) out.th[i] = pseudo ? raw.front() + w * (r.time_s[i] - r.time_s.front()) : raw[i];
    out.s = r.sensor_a_mps2.size() == n ? r.sensor_a_mps2 : r.slider_a_mps2;
    out.v = r.slider_v_mps;
    out.a = r.slider_a_mps2;
    out.fc = r.contact_force_N;
    out.events = r.events.size();
    // keep at most one revolution plus a sample for the periodic interpolation when cycles == 1
    out.ok = n > 4;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

// The mean crank frequency of a trial whose angle comes from the nominal speed:
// the frequency f at which the record's cycles are most coherent, i.e. the
// cycles of length 1/f (linear interpolation on a phase grid) differ least from
// their average (the non-synchronous remainder is smallest). Unlike a spectral
// peak this is unbiased for any periodic signal, however few cycles the record
// has. Grid over +-searchRel of the nominal, then finer grids and a golden
// section. Returns the nominal frequency when the record has no content that
// repeats from cycle to cycle (nothing to lock onto).
double estimateCrankFrequency(const std::vector<double>& t, const std::vector<double>& a, double fNom, double fs,
                              double searchRel, double* relSigma) {
  const std::size_t L = a.size();
  if (relSigma) *relSigma = 0.0;
  if (L < 64 || !(fNom > 0) || !(fs > 0)) return fNom;
  const double T = t.back() - t.front();
  const double dt = T / static_cast<double>(L - 1);
  const int C = static_cast<int>(std::floor(T * fNom * (1.0 - searchRel)));
  if (C < 2) return fNom;  // one cycle: no cycle-to-cycle coherence to use
  const int N = std::max(16, static_cast<int>(std::lround(fs / fNom)));
  // linear interpolation; g: the factor by which it scales white noise's variance
  // ((1-s)^2 + s^2), which depends on f: without normalising by it the noise
  // alone would prefer frequencies whose samples fall between the recorded ones
  auto value = [&](double tt, double& g) {
    const double x = tt / dt;
    const std::size_t i = std::min<std::size_t>(L - 2, static_cast<std::size_t>(std::max(0.0, std::floor(x))));
    const double s = x - static_cast<double>(i);
    g = (1 - s) * (1 - s) + s * s;
    return a[i] + s * (a[i + 1] - a[i]);
  };
  // remainder variance and synchronous variance per sample
  auto coherence = [&](double f, double* syncVar) {
    std::vector<double> mean(N, 0.0), sq(N, 0.0);
    double gsum = 0, g = 1;
    for (int c = 0; c < C; ++c)
      for (int j = 0; j < N; ++j) {
        const double v = value((c + static_cast<double>(j) / N) / f, g);
        mean[j] += v / C;
        sq[j] += v * v;
        gsum += g;
      }
    double rem = 0, mu = 0, sv = 0;
    for (int j = 0; j < N; ++j) rem += sq[j] - C * mean[j] * mean[j], mu += mean[j] / N;
    for (int j = 0; j < N; ++j) sv += (mean[j] - mu) * (mean[j] - mu) / N;
    if (syncVar) *syncVar = sv;
    return rem / (gsum * (C - 1) / C);
  };
  auto search = [&](double lo, double hi, int grid) {
    double best = lo, bj = 1e300;
    for (int i = 0; i <= grid; ++i) {
      const double f = lo + (hi - lo) * i / grid;
      const double j = coherence(f, nullptr);
      if (j < bj) bj = j, best = f;
    }
    double l = best - (hi - lo) / grid, h = best + (hi - lo) / grid;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 30; ++it) {
      const double x1 = h - g * (h - l), x2 = l + g * (h - l);
      if (coherence(x1, nullptr) < coherence(x2, nullptr)) h = x2;
      else l = x1;
    }
    return 0.5 * (l + h);
  };
  double f = search(fNom * (1 - searchRel), fNom * (1 + searchRel), 120);
  f = search(f * (1 - 2 * searchRel / 120), f * (1 + 2 * searchRel / 120), 20);
  double syncVar = 0;
  const double rem = coherence(f, &syncVar);
  // nothing coherent: the synchronous variance is what averaging C cycles of the remainder leaves
  if (!(syncVar > 10.0 * rem / C)) return fNom;
  if (relSigma) {
    // curvature of the remainder at the minimum: sigma_f^2 = 2 var(J) / J'' with var(J) ~ 2 J^2 / (N (C - 1))
    const double h = 1e-4 * f;
    const double jp = coherence(f + h, nullptr), jm = coherence(f - h, nullptr);
    const double curv = (jp + jm - 2 * rem) / (h * h);
    if (curv > 0) *relSigma = std::sqrt(2.0 * 2.0 * rem * rem / (static_cast<double>(N) * (C - 1)) / curv) / f;
  }
  return f;
}

struct Trial {
  std::string name;
  std::vector<double> t, th, a;  // complete revolutions only; th aligned
  int cycles = 0;
  double rev0 = 0.0;  // angle of the first complete revolution boundary
  // every steady sample, for the resampling on the crank angle: the samples
  // just outside the complete revolutions let it interpolate their ends
  std::vector<double> thAll, aAll;
};

// The complete revolutions of a trial on the crank-angle grid.
signal::CycleSet trialCycles(const Trial& tr, int N) { return signal::resampleOnCrankAngle(tr.thAll, tr.aAll, N); }

}  // namespace

std::vector<std::string> candidateIds() {
  return {"drive_speed_ripple", "guide_friction", "sensor_resonance", "base_vibration",
          "sensor_misalignment", "geometry_error", "mass_error"};
}

std::vector<MeasuredTrial> trialsFromRecording(const io::RigRecording& rec, const std::string& channel) {
  std::vector<MeasuredTrial> out;
  for (const auto& tr : rec.trials) {
    MeasuredTrial m;
    m.name = rec.file + " trial " + std::to_string(tr.number);
    const auto* t = tr.find("time_s");
    const auto* th = tr.find("crank_angle_rad");
    const results::Channel* a = tr.find(channel);
    if (!a)
      for (const auto& c : tr.channels)
        if (c.name.rfind("accel", 0) == 0) {
          a = &c;
          break;
        }
    if (!t || !th || !a) throw std::runtime_error(rec.file + ": no time, crank angle or acceleration channel");
    m.time_s = t->values;
    m.angle_rad = signal::unwrapAngle(th->values);
    m.accel_mps2 = a->values;
    m.angle_source = tr.angle_source;
    m.angle_measured = tr.angle_source.rfind("nominal", 0) != 0;
    // a tach pulse gives the speed, not where on the crank the pulse sits
    m.phase_known = m.angle_measured && tr.angle_source.rfind("tach", 0) != 0;
    out.push_back(std::move(m));
  }
  return out;
}

namespace {

// The whole analysis state.
class Analysis {
 public:
  Analysis(const json& base, const ExplainOptions& o) : base_(base), opt_(o) {}

  json base_;
  ExplainOptions opt_;
  bool pseudo_ = false;     // some trial's angle is the nominal speed times time
  bool phaseFree_ = false;  // some trial's angle is known up to a constant (nominal speed, or a tach pulse at an unknown crank angle)
  double omega_ = 0, fcrank_ = 0, fs_ = 0;
  int N_ = 0;
  std::vector<Trial> trials_;
  std::vector<cd> M_;                     // measured grand mean harmonics
  std::vector<double> Mgrid_;             // grand mean on the grid
  std::vector<double> noiseVar_, modelVar_, w2_;  // per harmonic (per element) variances, weights^2
  // variance of a one-revolution prediction from cycle-to-cycle variation of
  // the simulated response (impacts in a clearance joint are not periodic)
  std::vector<double> predVar_;
  // Bands of crank harmonics whose phase the model cannot predict (the
  // uncertain parameters and the cycle-to-cycle variation move the content by
  // more than half its amplitude: the sliding and impacts of a clearance
  // joint). There the fit compares the band's power per revolution (the
  // envelope), on a log scale with sigma envSigma_, instead of complex harmonics.
  std::vector<std::vector<int>> bandKs_;
  std::vector<char> coherent_;
  std::vector<double> envSigma_, envNoise_, envMeas_;  // per band: log sigma, noise power per revolution, measured power per revolution
  // false: an incoherent band too close to the Nyquist frequency to compare (the
  // resampling of the measurement on the crank angle attenuates it, the simulation not)
  std::vector<char> envUsed_;
  // per harmonic: 1/(noise + simulated cycle-to-cycle variance), 0 where not
  // compared (no noise estimate, or too close to the Nyquist frequency)
  std::vector<double> lockW2_;
  // Each plausible variation's change of the whitened residual (whitened(perturbed) - whitened(nominal)) and the
  // effect that varies that very parameter ("id/variant", or empty): propagated through a fit, the systematic
  // part of its parameters' uncertainty.
  std::vector<std::pair<std::vector<double>, std::string>> pertDeltas_;
  std::atomic<int> sims_{0};
  std::vector<std::string> notes_;

  void log(const std::string& s) const {
    if (opt_.log) opt_.log(s);
  }

  std::vector<double> grid() const {
    std::vector<double> g(N_);
    for (int k = 0; k < N_; ++k) g[k] = kTwoPi * k / N_;
    return g;
  }

  void harmonics(Sim& s) const {
    if (!s.ok) return;
    std::vector<double> g(N_);
    for (int k = 0; k < N_; ++k) g[k] = periodicSample(s.th, s.s, kTwoPi * k / N_);
    s.S = rfft(g);
  }

  // Runs studies in parallel (opt_.threads workers).
  std::vector<Sim> batch(const std::vector<json>& studies, int cycles = 1) {
    std::vector<Sim> out(studies.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next++) < studies.size();) {
        if (opt_.cancelled && opt_.cancelled()) break;
        out[i] = runSim(studies[i], cycles, pseudo_, omega_);
      }
    };
    const int nt = std::max(1, std::min<int>(opt_.threads, static_cast<int>(studies.size())));
    std::vector<std::thread> pool;
    for (int i = 1; i < nt; ++i) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    if (opt_.cancelled && opt_.cancelled()) throw ExplainCancelled();
    sims_ += static_cast<int>(studies.size());
    for (auto& s : out) harmonics(s);
    return out;
  }

  double elemFactor(int k) const { return (k == 0 || 2 * k == N_) ? 1.0 : 2.0; }

  // Best angle shift d with S(theta + d) ~ M(theta), weighted.
  double bestShift(const std::vector<cd>& M, const std::vector<cd>& S, const std::vector<double>& w2) const {
    const int K = static_cast<int>(M.size());
    auto score = [&](double d, int kmax) {
      double acc = 0;
      for (int k = 0; k < std::min(K, kmax); ++k)
        acc += elemFactor(k) * w2[k] * std::real(M[k] * std::conj(S[k] * std::polar(1.0, k * d)));
      return acc;
    };
    const int coarse = 720;
    double best = 0, bs = -1e300;
    for (int i = 0; i < coarse; ++i) {
      const double d = kTwoPi * i / coarse;
      const double sc = score(d, 96);
      if (sc > bs) bs = sc, best = d;
    }
    double lo = best - kTwoPi / coarse, hi = best + kTwoPi / coarse;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 40; ++it) {
      const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
      if (score(a, K) > score(b, K)) hi = b;
      else lo = a;
    }
    double d = 0.5 * (lo + hi);
    if (d > kPi) d -= kTwoPi;
    return d;
  }

  // Whitened residual elements of the grand mean against harmonics S.
  std::vector<double> whitened(const std::vector<cd>& S, double* shiftOut = nullptr) const {
    double d = 0;
    if (phaseFree_) d = bestShift(M_, S, w2_);
    if (shiftOut) *shiftOut = d;
    std::vector<double> r;
    r.reserve(N_);
    for (int k = 0; k <= N_ / 2; ++k) {
      if (!coherent_.empty() && !coherent_[harmonicBand(k)]) {
        const int b = harmonicBand(k);
        if (k == bandKs_[b].front() && envUsed_[b]) r.push_back(envelopeResidual(S, b) / envSigma_[b]);
        continue;
      }
      const cd R = M_[k] - S[k] * std::polar(1.0, k * d);
      const double w = std::sqrt(w2_[k]);
      if (k == 0 || 2 * k == N_) r.push_back(w * R.real());
      else {
        r.push_back(w * std::sqrt(2.0) * R.real());
        r.push_back(w * std::sqrt(2.0) * R.imag());
      }
    }
    return r;
  }
  // Whitened residual of every crank harmonic, phase included, against the
  // noise alone (no model-form allowance): the residual of a model that
  // reproduces the measured response sample by sample.
  std::vector<double> lockResidual(const std::vector<cd>& S, double* shiftOut = nullptr) const {
    const double d = phaseFree_ ? bestShift(M_, S, lockW2_) : 0.0;
    if (shiftOut) *shiftOut = d;
    std::vector<double> r;
    for (int k = 0; k <= N_ / 2; ++k) {
      if (!(lockW2_[k] > 0)) continue;
      const cd R = M_[k] - S[k] * std::polar(1.0, k * d);
      const double w = std::sqrt(lockW2_[k] * elemFactor(k));
      r.push_back(w * R.real());
      if (k != 0 && 2 * k != N_) r.push_back(w * R.imag());
    }
    return r;
  }
  // chi^2 of band b's harmonics in lockResidual, and its degrees of freedom.
  double lockChi2(const std::vector<cd>& S, int b, int* dof) const {
    const double d = phaseFree_ ? bestShift(M_, S, lockW2_) : 0.0;
    double c2 = 0;
    *dof = 0;
    for (int k : bandKs_[b]) {
      if (!(lockW2_[k] > 0)) continue;
      c2 += elemFactor(k) * std::norm(M_[k] - S[k] * std::polar(1.0, k * d)) * lockW2_[k];
      *dof += (k == 0 || 2 * k == N_) ? 1 : 2;
    }
    return c2;
  }
  // Mean-square content of band b of harmonics S (one revolution).
  double bandPower(const std::vector<cd>& S, int b) const {
    double p = 0;
    for (int k : bandKs_[b]) p += elemFactor(k) * std::norm(S[k]);
    return p;
  }
  // log(measured power per revolution) - log(predicted power + noise).
  double envelopeResidual(const std::vector<cd>& S, int b) const {
    return std::log(std::max(envMeas_[b], 1e-30)) - std::log(bandPower(S, b) + envNoise_[b] + 1e-30);
  }
  // Cycle-averaged residual in the features the model predicts: complex
  // harmonics in the coherent bands, the amplitude envelope in the others.
  double robustMs(const std::vector<cd>& S, double d) const {
    double ms = 0;
    for (int k = 0; k <= N_ / 2; ++k)
      if (coherent_[harmonicBand(k)]) ms += elemFactor(k) * std::norm(M_[k] - S[k] * std::polar(1.0, k * d));
    for (std::size_t b = 0; b < coherent_.size(); ++b)
      if (!coherent_[b] && envUsed_[b]) ms += std::pow(std::sqrt(envMeas_[b]) - std::sqrt(bandPower(S, b) + envNoise_[b]), 2);
    return ms;
  }
  // The prediction on the crank-angle grid: the coherent bands as simulated;
  // an incoherent band scaled by its least-squares gain on the measured cycle
  // average, in [0, 1] (content of unknown phase is best predicted by little
  // or none of it: the minimum-error prediction of the samples).
  std::vector<double> predictionGrid(const std::vector<cd>& S, double d) const;
  double predictionAt(const std::vector<double>& g, double th) const {
    const double ph = std::fmod(std::fmod(th, kTwoPi) + kTwoPi, kTwoPi) * N_ / kTwoPi;
    const int j = static_cast<int>(std::floor(ph)) % N_;
    const double s = ph - std::floor(ph);
    return g[j] + s * (g[(j + 1) % N_] - g[j]);
  }

  static double sumsq(const std::vector<double>& r) {
    double s = 0;
    for (double x : r) s += x * x;
    return s;
  }

  // Raw residual of every trial against a synchronous prediction.
  std::vector<std::vector<double>> rawResidual(const Sim& p, double shift) const {
    std::vector<std::vector<double>> out;
    const auto g = predictionGrid(p.S, shift);
    for (const auto& tr : trials_) {
      std::vector<double> r(tr.a.size());
      for (std::size_t i = 0; i < r.size(); ++i) r[i] = tr.a[i] - predictionAt(g, tr.th[i]);
      out.push_back(std::move(r));
    }
    return out;
  }
  static double meanSquare(const std::vector<std::vector<double>>& r) {
    double s = 0;
    std::size_t n = 0;
    for (const auto& v : r)
      for (double x : v) s += x * x, ++n;
    return n ? s / n : 0.0;
  }
};

std::vector<double> Analysis::predictionGrid(const std::vector<cd>& S, double d) const {
  const int K = N_ / 2 + 1;
  std::vector<cd> X(K);
  for (int k = 0; k < K && k < static_cast<int>(S.size()); ++k) X[k] = S[k] * std::polar(1.0, k * d);
  for (std::size_t b = 0; b < coherent_.size(); ++b) {
    if (coherent_[b]) continue;
    double num = 0, den = 0;
    for (int k : bandKs_[b]) num += elemFactor(k) * std::real(M_[k] * std::conj(X[k])), den += elemFactor(k) * std::norm(X[k]);
    const double g = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    for (int k : bandKs_[b]) X[k] *= g;
  }
  return detail::irfft(std::move(X), N_);
}

// ---------------------------------------------------------------- fitting

struct Spec {  // a set of effect variants fitted together
  std::vector<const EffectVariant*> v;
  int nparams() const {
    int n = 0;
    for (auto* e : v) n += static_cast<int>(e->params.size());
    return n;
  }
  const EffectParam& param(int i) const {
    for (auto* e : v) {
      if (i < static_cast<int>(e->params.size())) return e->params[i];
      i -= static_cast<int>(e->params.size());
    }
    throw std::out_of_range("param");
  }
  std::string name() const {
    std::string s;
    for (auto* e : v) s += (s.empty() ? "" : " + ") + e->id + (e->variant.empty() ? "" : " (" + e->variant + ")");
    return s;
  }
};

double refOf(const EffectParam& p) { return std::isnan(p.null_value) ? 0.0 : p.null_value; }
double toPhys(const EffectParam& p, double z) { return p.log_scale ? std::exp(z * p.step) : refOf(p) + z * p.step; }
double toZ(const EffectParam& p, double x) { return p.log_scale ? std::log(x) / p.step : (x - refOf(p)) / p.step; }

struct Eval {
  bool ok = false;
  Sim sim;
  std::vector<double> r;
  double chi2 = 1e300, shift = 0;
};

class Fitter {
 public:
  Fitter(Analysis& a, const json& start) : A(a), start_(start) {}
  Analysis& A;
  json start_;  // the study the spec is applied to
  std::map<std::pair<std::string, std::vector<long long>>, Eval> memo;
  bool lock = false;    // residual: lockResidual (every harmonic against the noise) instead of whitened
  double fdStep = 1.0;  // finite-difference step, in scale units

  json studyFor(const Spec& sp, const std::vector<double>& z) const {
    json s = start_;
    int i = 0;
    for (auto* e : sp.v) {
      std::vector<double> x;
      for (auto& p : e->params) x.push_back(toPhys(p, z[i++]));
      s = applyEffect(s, *e, x);
    }
    return s;
  }
  static std::vector<long long> key(const std::vector<double>& z) {
    std::vector<long long> k;
    for (double x : z) k.push_back(std::llround(x * 1e9));
    return k;
  }
  // Evaluates many points (parallel engine runs), memoised.
  std::vector<const Eval*> evaluate(const Spec& sp, const std::vector<std::vector<double>>& zs) {
    std::vector<json> todo;
    std::vector<std::pair<std::string, std::vector<long long>>> keys;
    for (const auto& z : zs) {
      auto k = std::make_pair(sp.name(), key(z));
      if (memo.count(k) || std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
      try {
        todo.push_back(studyFor(sp, z));
        keys.push_back(k);
      } catch (const std::exception&) {
        memo[k] = Eval{};
      }
    }
    if (!todo.empty()) {
      auto sims = A.batch(todo);
      for (std::size_t i = 0; i < sims.size(); ++i) {
        Eval e;
        e.ok = sims[i].ok;
        if (e.ok) {
          e.r = lock ? A.lockResidual(sims[i].S, &e.shift) : A.whitened(sims[i].S, &e.shift);
          e.chi2 = Analysis::sumsq(e.r);
        }
        e.sim = std::move(sims[i]);
        memo[keys[i]] = std::move(e);
      }
    }
    std::vector<const Eval*> out;
    for (const auto& z : zs) out.push_back(&memo[std::make_pair(sp.name(), key(z))]);
    return out;
  }

  // Forward-difference Jacobian at z (steps of one scale unit, inward at bounds).
  bool jacobian(const Spec& sp, const std::vector<double>& z, const std::vector<double>& lo, const std::vector<double>& hi,
                Eigen::MatrixXd& J, const Eval** base) {
    const int p = static_cast<int>(z.size());
    std::vector<std::vector<double>> pts{z};
    std::vector<double> h(p);
    for (int j = 0; j < p; ++j) {
      auto zz = z;
      h[j] = (z[j] + fdStep <= hi[j]) ? fdStep : -fdStep;
      if (h[j] < 0 && z[j] - fdStep < lo[j]) h[j] = 0.5 * (hi[j] - lo[j]);
      zz[j] += h[j];
      pts.push_back(zz);
    }
    auto ev = evaluate(sp, pts);
    *base = ev[0];
    if (!ev[0]->ok) return false;
    J.resize(static_cast<int>(ev[0]->r.size()), p);
    for (int j = 0; j < p; ++j) {
      if (!ev[j + 1]->ok) return false;
      for (int i = 0; i < J.rows(); ++i) J(i, j) = (ev[j + 1]->r[i] - ev[0]->r[i]) / h[j];
    }
    return true;
  }
};

class EngineCost : public ceres::CostFunction {
 public:
  EngineCost(Fitter& f, const Spec& sp, std::vector<double> lo, std::vector<double> hi, int nres)
      : f_(f), sp_(sp), lo_(std::move(lo)), hi_(std::move(hi)) {
    set_num_residuals(nres);
    mutable_parameter_block_sizes()->push_back(sp.nparams());
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const int p = sp_.nparams();
    std::vector<double> z(params[0], params[0] + p);
    if (jacobians && jacobians[0]) {
      Eigen::MatrixXd J;
      const Eval* b = nullptr;
      if (!f_.jacobian(sp_, z, lo_, hi_, J, &b)) return false;
      std::copy(b->r.begin(), b->r.end(), residuals);
      for (int i = 0; i < J.rows(); ++i)
        for (int j = 0; j < p; ++j) jacobians[0][i * p + j] = J(i, j);
      return true;
    }
    const Eval* e = f_.evaluate(sp_, {z})[0];
    if (!e->ok) return false;
    std::copy(e->r.begin(), e->r.end(), residuals);
    return true;
  }

 private:
  Fitter& f_;
  const Spec& sp_;
  std::vector<double> lo_, hi_;
};

struct FitResult {
  Spec spec;
  std::vector<double> z, x, sx;  // scaled, physical, one-sigma physical
  double chi2 = 1e300, screen_chi2 = 1e300;
  const Eval* eval = nullptr;
  bool ok = false, refined = false;
};

void bounds(const Spec& sp, std::vector<double>& lo, std::vector<double>& hi) {
  for (int i = 0; i < sp.nparams(); ++i) {
    const auto& p = sp.param(i);
    lo.push_back(toZ(p, p.lower));
    hi.push_back(toZ(p, p.upper));
  }
}

// Linearised screening about z0 (the model without the new effect): one
// Gauss-Newton step, box-clipped; for effects without a null, the best start.
FitResult screen(Fitter& f, const Spec& sp, std::vector<double> z0, const std::vector<double>& chi2ref_r, int newFrom) {
  FitResult fr;
  fr.spec = sp;
  std::vector<double> lo, hi;
  bounds(sp, lo, hi);
  const EffectVariant* nv = sp.v.back();
  if (std::isnan(nv->params[0].null_value)) {
    std::vector<std::vector<double>> pts;
    for (const auto& s : nv->starts) {
      auto z = z0;
      for (std::size_t j = 0; j < s.size(); ++j) z[newFrom + j] = toZ(nv->params[j], s[j]);
      pts.push_back(z);
    }
    auto ev = f.evaluate(sp, pts);
    for (std::size_t i = 0; i < ev.size(); ++i)
      if (ev[i]->ok && ev[i]->chi2 < fr.screen_chi2) fr.screen_chi2 = ev[i]->chi2, fr.z = pts[i], fr.ok = true;
    return fr;
  }
  // Jacobian in the new parameters only, at z0.
  const int p = sp.nparams();
  std::vector<std::vector<double>> pts{z0};
  for (int j = newFrom; j < p; ++j) {
    auto z = z0;
    z[j] += 1.0;
    pts.push_back(z);
  }
  auto ev = f.evaluate(sp, pts);
  if (!ev[0]->ok) return fr;
  const auto& r0 = chi2ref_r.empty() ? ev[0]->r : chi2ref_r;
  const int m = static_cast<int>(r0.size()), q = p - newFrom;
  Eigen::MatrixXd J(m, q);
  Eigen::VectorXd r(m);
  for (int i = 0; i < m; ++i) r(i) = r0[i];
  for (int j = 0; j < q; ++j) {
    if (!ev[j + 1]->ok) return fr;
    for (int i = 0; i < m; ++i) J(i, j) = ev[j + 1]->r[i] - ev[0]->r[i];
  }
  Eigen::VectorXd dz = (J.transpose() * J + 1e-9 * Eigen::MatrixXd::Identity(q, q)).ldlt().solve(-J.transpose() * r);
  fr.z = z0;
  for (int j = 0; j < q; ++j) fr.z[newFrom + j] = std::clamp(z0[newFrom + j] + dz(j), lo[newFrom + j], hi[newFrom + j]);
  Eigen::VectorXd d(q);
  for (int j = 0; j < q; ++j) d(j) = fr.z[newFrom + j] - z0[newFrom + j];
  fr.screen_chi2 = (r + J * d).squaredNorm();
  fr.ok = true;
  if (!nv->starts.empty()) {
    // A response that is not smooth in the parameter (impacts in a clearance
    // joint move with it) defeats the linearisation: evaluate the step and a
    // few start points spread over the bounds, keep the best evaluated one.
    std::vector<std::vector<double>> cand{fr.z};
    for (const auto& st : nv->starts) {
      auto z = z0;
      for (std::size_t j = 0; j < st.size(); ++j) z[newFrom + j] = toZ(nv->params[j], st[j]);
      cand.push_back(z);
    }
    auto ce = f.evaluate(sp, cand);
    double bestChi2 = 1e300;
    for (std::size_t i = 0; i < ce.size(); ++i)
      if (ce[i]->ok && ce[i]->chi2 < bestChi2) bestChi2 = ce[i]->chi2, fr.z = cand[i];
    if (bestChi2 < 1e300) fr.screen_chi2 = bestChi2;
  }
  return fr;
}

// Stops a fit whose chi^2 is still above a limit after three iterations (a
// phase-lock attempt that is not converging onto the noise).
class StopAbove : public ceres::IterationCallback {
 public:
  StopAbove(const Analysis& a, double chi2Limit) : A(a), limit_(chi2Limit) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    A.log("explain:   iteration " + std::to_string(s.iteration) + ": chi2 " + fmtNum(2.0 * s.cost, 6));
    return s.iteration >= 3 && 2.0 * s.cost > limit_ ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const Analysis& A;
  double limit_;
};

void refine(Fitter& f, FitResult& fr, int maxIter, ceres::IterationCallback* stop = nullptr) {
  std::vector<double> lo, hi;
  bounds(fr.spec, lo, hi);
  const int p = fr.spec.nparams();
  auto e0 = f.evaluate(fr.spec, {fr.z})[0];
  if (!e0->ok) return;
  std::vector<double> z = fr.z;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new EngineCost(f, fr.spec, lo, hi, static_cast<int>(e0->r.size())), nullptr, z.data());
  for (int j = 0; j < p; ++j) {
    problem.SetParameterLowerBound(z.data(), j, lo[j]);
    problem.SetParameterUpperBound(z.data(), j, hi[j]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = maxIter;
  so.function_tolerance = 1e-4;
  so.parameter_tolerance = 1e-4;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  if (stop) so.callbacks.push_back(stop);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  if (sum.termination_type == ceres::USER_FAILURE) return;
  const Eval* e = f.evaluate(fr.spec, {z})[0];
  if (!e->ok) return;
  fr.z = z;
  fr.chi2 = e->chi2;
  fr.eval = e;
  fr.ok = true;
  fr.refined = true;
  // Uncertainty from the Jacobian at the solution, scaled by the reduced chi^2 when above 1.
  Eigen::MatrixXd J;
  const Eval* b = nullptr;
  fr.x.clear();
  fr.sx.assign(p, 0.0);
  for (int j = 0; j < p; ++j) fr.x.push_back(toPhys(fr.spec.param(j), z[j]));
  if (f.jacobian(fr.spec, z, lo, hi, J, &b)) {
    const double dof = std::max(1.0, static_cast<double>(J.rows() - p));
    const double s2 = std::max(1.0, fr.chi2 / dof);
    const Eigen::MatrixXd JtJinv = (J.transpose() * J + 1e-12 * Eigen::MatrixXd::Identity(p, p)).inverse();
    Eigen::MatrixXd cov = JtJinv * s2;
    // The plausible variations of the parameters not fitted move the solution
    // systematically (they act on every band at once, unlike noise): each
    // one's linearised shift of the fit adds to the covariance. A variation of
    // a fitted parameter itself is absorbed by the fit and left out.
    if (!f.lock) {
      std::set<std::string> fitted;
      for (const auto* v : fr.spec.v) fitted.insert(v->id + "/" + v->variant);
      for (const auto& [d, sameAs] : f.A.pertDeltas_) {
        if (fitted.count(sameAs) || static_cast<int>(d.size()) != J.rows()) continue;
        const Eigen::VectorXd dz = JtJinv * (J.transpose() * Eigen::Map<const Eigen::VectorXd>(d.data(), d.size()));
        cov += dz * dz.transpose();
      }
    }
    for (int j = 0; j < p; ++j) {
      const auto& prm = fr.spec.param(j);
      const double sz = std::sqrt(std::max(0.0, cov(j, j)));
      fr.sx[j] = prm.log_scale ? fr.x[j] * prm.step * sz : prm.step * sz;
    }
  }
}

// ---------------------------------------------------------------- spectra

// x with every frequency farther than halfWidth from f + k fh (|k| <= sidebands)
// removed (FFT of the record), and the bins at the crank harmonics fh, 2 fh, ...
// too unless f is one.
std::vector<double> bandpass(const std::vector<double>& x, double fs, double f, double halfWidth, double fh, int sidebands) {
  const int n = static_cast<int>(x.size());
  if (n < 2) return x;
  auto X = rfft(x);
  const double df = fs / n;
  const double offHarmonic = std::abs(f / fh - std::round(f / fh)) * fh;
  for (std::size_t j = 0; j < X.size(); ++j) {
    const double fj = j * df, dh = std::abs(fj / fh - std::round(fj / fh)) * fh;
    const double k = std::clamp(std::round((fj - f) / fh), -double(sidebands), double(sidebands));
    if (std::abs(fj - f - k * fh) > std::max(halfWidth, df) || (offHarmonic > df && dh < 0.5 * df)) X[j] = 0;
  }
  return detail::irfft(std::move(X), n);
}

// Amplitude of the part of a simulated response that does not repeat from
// revolution to revolution (an equivalent sinusoid over a band +-halfWidth
// wide): the largest such band within +-search of f. The non-synchronous
// content of impacts and sliding in a clearance joint moves in frequency with
// the parameters, so a peak of it need not sit where the measurement has one.
double nonSynchronousAmplitude(const Sim& sim, int N, double f, double halfWidth, double search) {
  if (sim.t.size() < 16 || sim.th.size() != sim.s.size()) return 0.0;
  const auto cs = signal::resampleOnCrankAngle(sim.th, sim.s, N);
  if (cs.cycles.size() < 2) return 0.0;
  const auto mean = signal::averageCycles(cs).mean;
  if (static_cast<int>(mean.size()) != N) return 0.0;
  std::vector<double> x(sim.s.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ph = std::fmod(std::fmod(sim.th[i], kTwoPi) + kTwoPi, kTwoPi) * N / kTwoPi;
    const int j = static_cast<int>(std::floor(ph)) % N;
    const double u = ph - std::floor(ph);
    x[i] = sim.s[i] - (mean[j] + u * (mean[(j + 1) % N] - mean[j]));
  }
  const auto X = rfft(x);
  const double dfs = (x.size() - 1) / (sim.t.back() - sim.t.front()) / x.size();
  const double hw = std::max(halfWidth, 2 * dfs);
  double best = 0;
  for (double fc = f - search; fc <= f + search + 0.5 * dfs; fc += dfs) {
    double ms = 0;
    for (std::size_t j = std::max<std::size_t>(1, static_cast<std::size_t>(std::max(0.0, (fc - hw) / dfs)));
         j < X.size() && j * dfs <= fc + hw; ++j)
      if (std::abs(j * dfs - fc) <= hw) ms += 2.0 * std::norm(X[j]);
    best = std::max(best, ms);
  }
  return std::sqrt(2.0 * best);
}

struct Tone {
  double f = 0, amp = 0, ratio = 0;
};

// ---------------------------------------------------------------- curves

constexpr int kCurvePoints = 720;      // points of the crank cycle kept for the pictures (at most)
constexpr int kSpectrumPoints = 800;   // logarithmic frequency steps of the stored spectrum (at most)

// Amplitude spectrum of residuals r (one per trial, their first L samples): Hann
// window, amplitude-corrected (a sinusoid of amplitude A gives A at its bin),
// power-averaged over the trials. Bins 0..L/2.
std::vector<double> residualAmplitudeSpectrum(const std::vector<std::vector<double>>& r, std::size_t L) {
  std::vector<double> hann(L);
  double sw = 0;
  for (std::size_t i = 0; i < L; ++i) sw += hann[i] = 0.5 - 0.5 * std::cos(kTwoPi * i / L);
  std::vector<double> p(L / 2 + 1, 0.0);
  for (const auto& x : r) {
    std::vector<double> y(L);
    for (std::size_t i = 0; i < L; ++i) y[i] = x[i] * hann[i];
    const auto X = rfft(y);  // scaled by 1/L
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double f = (j == 0 || 2 * j == L) ? 1.0 : 2.0;
      p[j] += std::pow(f * std::abs(X[j]) * static_cast<double>(L) / sw, 2) / static_cast<double>(r.size());
    }
  }
  for (double& v : p) v = std::sqrt(v);
  return p;
}

// What the analysis shows as pictures, from what it holds: the grand mean and the
// trial means on its crank-angle grid, the nominal and the final model's
// prediction (predictionGrid: the very model whose residual rms_before/after and
// cycle_rms_before/after measure), and the raw residuals of all samples before
// and after (after: the final model, base vibration removed when fitted).
LoopClosureCurves buildCurves(const Analysis& A, const std::vector<std::vector<double>>& trialMeans, const Sim& nominal,
                              double shift0, const Sim& finalSim, double finalShift,
                              const std::vector<std::vector<double>>& rawBefore,
                              const std::vector<std::vector<double>>& rawAfter, const ExplainReport& rep) {
  LoopClosureCurves c;
  const int N = A.N_;
  if (N < 2 || static_cast<int>(A.Mgrid_.size()) != N) return c;
  const auto gNom = A.predictionGrid(nominal.S, shift0);
  const auto gFin = A.predictionGrid(finalSim.S, finalShift);
  // The spread: between the trials' cycle averages; with one trial, between its revolutions.
  std::vector<std::vector<double>> spreadOf = trialMeans;
  if (spreadOf.size() < 2 && !A.trials_.empty()) spreadOf = signal::resampleOnCrankAngle(A.trials_[0].thAll, A.trials_[0].aAll, N).cycles;
  const int M = std::min(N, kCurvePoints);
  for (int i = 0; i < M; ++i) {
    const int j = static_cast<int>(std::lround(static_cast<double>(i) * N / M)) % N;
    c.angle_deg.push_back(360.0 * j / N);
    c.measured_mean_mps2.push_back(A.Mgrid_[j]);
    double var = 0;
    int n = 0;
    for (const auto& g : spreadOf)
      if (static_cast<int>(g.size()) == N) var += std::pow(g[j] - A.Mgrid_[j], 2), ++n;
    c.measured_spread_mps2.push_back(n >= 2 ? std::sqrt(var / (n - 1)) : 0.0);
    c.nominal_mps2.push_back(gNom[j]);
    c.refitted_mps2.push_back(gFin[j]);
  }

  std::size_t L = SIZE_MAX;
  for (const auto& r : rawBefore) L = std::min(L, r.size());
  for (const auto& r : rawAfter) L = std::min(L, r.size());
  if (L != SIZE_MAX && L >= 16 && A.fs_ > 0) {
    const auto before = residualAmplitudeSpectrum(rawBefore, L), after = residualAmplitudeSpectrum(rawAfter, L);
    const double df = A.fs_ / static_cast<double>(L);
    const std::size_t nb = before.size();
    // Peak-held on logarithmic steps: every bin where the steps are finer than
    // the bins (the low crank orders), the largest of a step above.
    const double ratio = std::pow(static_cast<double>(nb - 1), 1.0 / kSpectrumPoints);
    for (std::size_t j = 1; j < nb;) {
      const double upper = static_cast<double>(j) * df * ratio;
      std::size_t best = j;
      double b = 0, a = 0;
      std::size_t k = j;
      do {
        b = std::max(b, before[k]);
        a = std::max(a, after[k]);
        if (before[k] * before[k] + after[k] * after[k] > before[best] * before[best] + after[best] * after[best]) best = k;
        ++k;
      } while (k < nb && static_cast<double>(k) * df < upper);
      c.frequency_hz.push_back(static_cast<double>(best) * df);
      c.spectrum_before_mps2.push_back(b);
      c.spectrum_after_mps2.push_back(a);
      j = k;
    }
  }

  // The claimed effects that sit at one frequency, and what is left unexplained.
  for (const auto& e : rep.effects) {
    const auto num = [&](const char* k) { return e.patch.contains(k) && e.patch[k].is_number() ? e.patch[k].get<double>() : 0.0; };
    MarkedLine l;
    l.found = true;
    if (e.id == "drive_speed_ripple") {
      const double order = num("order");
      l.frequency_hz = order * A.fcrank_;
      l.label = "speed ripple, order " + fmtNum(order);
    } else if (e.id == "sensor_resonance") {
      l.frequency_hz = num("natural_frequency_hz");
      l.label = "sensor resonance " + fmtNum(l.frequency_hz, 4) + " Hz";
    } else if (e.id == "base_vibration") {
      l.frequency_hz = num("frequency_hz");
      l.label = "base vibration " + fmtNum(l.frequency_hz, 4) + " Hz";
    }
    if (l.frequency_hz > 0) c.lines.push_back(l);
  }
  for (const auto& u : rep.unexplained)
    if (u.frequency_hz > 0) c.lines.push_back({u.frequency_hz, "unexplained " + fmtNum(u.frequency_hz, 4) + " Hz", false});
  return c;
}

}  // namespace

ExplainReport explain(const json& studyDoc, int scheme, const std::vector<MeasuredTrial>& inTrials,
                      const ExplainOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  ExplainReport rep;
  if (inTrials.empty()) throw std::invalid_argument("explain: no trials");
  const study::Study st0 = study::buildStudy(studyDoc, scheme);
  json base = st0.resolved;
  base.erase("schemes");
  if (!st0.model.driver) throw std::invalid_argument("explain: the study has no crank driver");
  Analysis A(base, options);
  A.omega_ = std::abs(st0.model.driver->speed_radps);
  A.fcrank_ = A.omega_ / kTwoPi;
  for (const auto& t : inTrials)
    if (!t.angle_measured) A.pseudo_ = true;
  for (const auto& t : inTrials)
    if (!t.angle_measured || !t.phase_known) A.phaseFree_ = true;

  // ---- angle from the nominal speed: the actual mean crank period from the data.
  // A drive never runs exactly at its nominal speed (and a speed ripple changes
  // the mean speed too): an angle from the nominal speed drifts against the
  // mechanism, smearing the cycle average and leaving crank-harmonic content in
  // the non-synchronous part. Each such trial gets the angle 2 pi f t with f the
  // frequency at which its cycles are most coherent.
  std::vector<MeasuredTrial> ownTrials;
  if (A.pseudo_) {
    ownTrials = inTrials;
    double fsum = 0;
    int nf = 0;
    for (auto& mt : ownTrials) {
      if (mt.angle_measured || mt.time_s.size() < 16 || mt.accel_mps2.size() != mt.time_s.size()) continue;
      const double fsT = (mt.time_s.size() - 1) / (mt.time_s.back() - mt.time_s.front());
      double rel = 0;
      const double f = estimateCrankFrequency(mt.time_s, mt.accel_mps2, A.fcrank_, fsT, 0.03, &rel);
      for (std::size_t i = 0; i < mt.time_s.size(); ++i) mt.angle_rad[i] = kTwoPi * f * (mt.time_s[i] - mt.time_s.front());
      fsum += f, ++nf;
      rep.notes.push_back(mt.name + ": mean crank frequency estimated from the data " + fmtNum(f, 8) + " Hz (nominal " +
                          fmtNum(A.fcrank_, 6) + " Hz, " + fmtNum(100.0 * (f / A.fcrank_ - 1.0), 3) + " %, +- " +
                          fmtNum(100.0 * rel, 2) + " %)");
      A.log("explain: " + rep.notes.back());
    }
    if (nf > 0) {
      A.fcrank_ = fsum / nf;
      A.omega_ = kTwoPi * A.fcrank_;
    }
  }
  const std::vector<MeasuredTrial>& trialsIn = A.pseudo_ ? ownTrials : inTrials;

  // ---- trials: steady part, complete revolutions
  for (const auto& mt : trialsIn) {
    if (mt.time_s.size() < 16 || mt.angle_rad.size() != mt.time_s.size() || mt.accel_mps2.size() != mt.time_s.size())
      throw std::invalid_argument("explain: trial " + mt.name + " is too short or inconsistent");
    std::size_t b = 0, e = mt.time_s.size();
    if (mt.angle_measured) {
      const auto tr = signal::detectSteadyCrank(mt.time_s, mt.angle_rad);
      b = tr.begin, e = tr.end;
    }
    const double r0 = kTwoPi * std::ceil(mt.angle_rad[b] / kTwoPi - 1e-9);
    const double r1 = kTwoPi * std::floor(mt.angle_rad[e - 1] / kTwoPi + 1e-9);
    Trial tr;
    tr.name = mt.name;
    tr.cycles = static_cast<int>(std::lround((r1 - r0) / kTwoPi));
    tr.rev0 = r0;
    tr.thAll.assign(mt.angle_rad.begin() + b, mt.angle_rad.begin() + e);
    tr.aAll.assign(mt.accel_mps2.begin() + b, mt.accel_mps2.begin() + e);
    for (std::size_t i = b; i < e; ++i)
      if (mt.angle_rad[i] >= r0 && mt.angle_rad[i] < r1) {
        tr.t.push_back(mt.time_s[i]);
        tr.th.push_back(mt.angle_rad[i]);
        tr.a.push_back(mt.accel_mps2[i]);
      }
    if (tr.cycles < 1 || tr.t.size() < 16) throw std::invalid_argument("explain: trial " + mt.name + " has no complete crank revolution");
    A.trials_.push_back(std::move(tr));
  }
  {
    const auto& t = A.trials_[0].t;
    A.fs_ = (t.size() - 1) / (t.back() - t.front());
  }
  const double spr = A.fs_ / A.fcrank_;
  A.N_ = std::min(8192, 2 * static_cast<int>(std::floor(spr / 2)));
  const int N = A.N_, K = N / 2 + 1;
  A.log("explain: " + std::to_string(A.trials_.size()) + " trials, " + fmtNum(A.fs_, 5) + " Hz, crank " +
        fmtNum(A.fcrank_, 4) + " Hz, " + std::to_string(N) + " points per revolution" +
        (A.pseudo_ ? ", crank angle from the nominal speed (phase by correlation)"
                   : A.phaseFree_ ? ", crank angle up to a constant (phase by correlation)" : ""));
  if (A.phaseFree_ && !A.pseudo_)
    rep.notes.push_back("crank angle from a once-per-revolution pulse: its crank position is not known, the phase comes from the "
                        "correlation with the simulation (effect phases relative to it)");

  // ---- nominal simulation
  A.w2_.assign(K, 1.0);
  Sim nominal = A.batch({base})[0];
  if (!nominal.ok) throw std::runtime_error("explain: the nominal simulation failed: " + nominal.error);
  const int nb = harmonicBand(K - 1) + 1;
  std::vector<double> bandCount(nb, 0.0);
  for (int k = 0; k < K; ++k) bandCount[harmonicBand(k)] += 1;
  A.bandKs_.assign(nb, {});
  for (int k = 0; k < K; ++k) A.bandKs_[harmonicBand(k)].push_back(k);
  std::vector<double> simLogVar(nb, 0.0);  // variance of log band power from one simulated revolution to the next
  // The simulated response's own cycle-to-cycle variation: with a clearance
  // joint the impacts differ from revolution to revolution, and one simulated
  // revolution is one draw of them. Its variance per band weights the fit
  // (zero for a periodic response, e.g. ideal joints).
  A.predVar_.assign(K, 0.0);
  {
    constexpr int kVarCycles = 4;
    Sim multi = A.batch({base}, kVarCycles)[0];
    if (multi.ok) {
      const auto cs = signal::resampleOnCrankAngle(multi.th, multi.s, N);
      const int C = static_cast<int>(cs.cycles.size());
      if (C >= 2) {
        std::vector<std::vector<cd>> Cc;
        for (const auto& c : cs.cycles) Cc.push_back(rfft(c));
        std::vector<double> bv(nb, 0.0);
        for (int k = 0; k < K; ++k) {
          cd m = 0;
          for (auto& c : Cc) m += c[k] / double(C);
          for (auto& c : Cc) bv[harmonicBand(k)] += std::norm(c[k] - m) / (C - 1);
        }
        for (int k = 0; k < K; ++k) A.predVar_[k] = bv[harmonicBand(k)] / std::max(1.0, bandCount[harmonicBand(k)]);
        for (int b = 0; b < nb; ++b) {
          std::vector<double> lp;
          for (auto& c : Cc) lp.push_back(std::log(A.bandPower(c, b) + 1e-30));
          double m = 0, v = 0;
          for (double x : lp) m += x / C;
          for (double x : lp) v += (x - m) * (x - m) / (C - 1);
          simLogVar[b] = v;
        }
      }
    }
  }

  auto cycleMean = [&](const Trial& tr) {
    return signal::averageCycles(trialCycles(tr, N));
  };
  if (A.phaseFree_) {
    // each trial's phase from the correlation of its cycle average with the simulation
    for (auto& tr : A.trials_) {
      std::vector<double> g(N);
      for (int k = 0; k < N; ++k) g[k] = periodicSample(tr.th, tr.a, kTwoPi * k / N);  // first revolution
      auto T = rfft(g);
      std::vector<double> w(K, 1.0);
      w[0] = 0;
      const double d = A.bestShift(T, nominal.S, w);
      for (auto& x : tr.th) x += d;
      for (auto& x : tr.thAll) x += d;
      tr.rev0 += d;
    }
  }

  // ---- cycle averages, grand mean, noise per band
  std::vector<std::vector<cd>> T;
  std::vector<std::vector<double>> Tg;
  for (const auto& tr : A.trials_) {
    auto pa = cycleMean(tr);
    if (pa.curves == 0 || static_cast<int>(pa.mean.size()) != N) {  // no complete revolution on the grid: take the samples directly
      pa.mean.assign(N, 0.0);
      for (int k = 0; k < N; ++k) pa.mean[k] = periodicSample(tr.th, tr.a, kTwoPi * k / N);
    }
    Tg.push_back(pa.mean);
    T.push_back(rfft(pa.mean));
  }
  const int nT = static_cast<int>(T.size());
  A.Mgrid_.assign(N, 0.0);
  for (const auto& g : Tg)
    for (int k = 0; k < N; ++k) A.Mgrid_[k] += g[k] / nT;
  A.M_ = rfft(A.Mgrid_);
  std::vector<double> bandNoise(nb, 0.0), bandNoiseTT;  // TT: the trial-to-trial part alone
  double noiseUnits = nT;
  if (nT >= 2) {
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < nT; ++i) bandNoise[harmonicBand(k)] += std::norm(T[i][k] - A.M_[k]) / (nT - 1);
    // The cycle-to-cycle spread within the trials, scaled to the grand mean,
    // when larger: trials that repeat one another (the same drive, the same
    // start) can hide a cycle-to-cycle variation that the average still carries.
    bandNoiseTT = bandNoise;
    std::vector<double> bandCyc(nb, 0.0);
    double dofCyc = 0, cycTot = 0;
    for (const auto& tr : A.trials_) {
      auto cs = trialCycles(tr, N);
      const int C = static_cast<int>(cs.cycles.size());
      if (C < 2) continue;
      std::vector<std::vector<cd>> Cc;
      for (const auto& c : cs.cycles) Cc.push_back(rfft(c));
      for (int k = 0; k < K; ++k) {
        cd m = 0;
        for (auto& c : Cc) m += c[k] / double(C);
        for (auto& c : Cc) bandCyc[harmonicBand(k)] += std::norm(c[k] - m);
      }
      dofCyc += C - 1;
      cycTot += C;
    }
    if (dofCyc > 0)
      for (int b = 0; b < nb; ++b) {
        // The part of the cycle-to-cycle variation that the trial averages do
        // not show (trials that repeat one another) is variation of the
        // mechanism itself, which one simulated revolution carries as well.
        const double perCycle = bandCyc[b] / dofCyc, perCycleFromTrials = bandNoise[b] * cycTot / nT;
        const double excess = std::max(0.0, perCycle - perCycleFromTrials);
        for (int k = 0; k < K; ++k)
          if (harmonicBand(k) == b) A.predVar_[k] = std::max(A.predVar_[k], excess / std::max(1.0, bandCount[b]));
        bandNoise[b] = std::max(bandNoise[b], perCycle * nT / cycTot);
      }
    rep.notes.push_back("noise floor from the trial-to-trial spread of " + std::to_string(nT) +
                        " trial averages (or the cycle-to-cycle spread, when larger)");
  } else {
    auto cs = trialCycles(A.trials_[0], N);
    const int C = static_cast<int>(cs.cycles.size());
    noiseUnits = C;
    if (C < 2) throw std::invalid_argument("explain: one trial of one revolution gives no noise floor; record more");
    std::vector<std::vector<cd>> Cc;
    for (const auto& c : cs.cycles) Cc.push_back(rfft(c));
    for (int k = 0; k < K; ++k) {
      cd m = 0;
      for (auto& c : Cc) m += c[k] / double(C);
      for (auto& c : Cc) bandNoise[harmonicBand(k)] += std::norm(c[k] - m) / (C - 1);
    }
    rep.notes.push_back("one trial: noise floor from the cycle-to-cycle spread (trial-to-trial variation unknown)");
  }
  A.noiseVar_.assign(K, 0.0);
  for (int k = 0; k < K; ++k) A.noiseVar_[k] = bandNoise[harmonicBand(k)] / std::max(1.0, bandCount[harmonicBand(k)]) / noiseUnits;

  // ---- model-form floor
  const auto perts = modelFormPerturbations(base);
  std::vector<json> ps;
  for (const auto& p : perts) ps.push_back(p.study);
  auto psims = A.batch(ps);
  std::vector<double> bandModel(nb, 0.0);
  json mf = json::array();
  for (std::size_t j = 0; j < psims.size(); ++j) {
    if (!psims[j].ok) continue;
    double d = 0;
    if (A.phaseFree_) {
      std::vector<double> w(K, 1.0);
      d = A.bestShift(nominal.S, psims[j].S, w);
    }
    double ms = 0;
    for (int k = 0; k < K; ++k) {
      const double e = std::norm(psims[j].S[k] * std::polar(1.0, k * d) - nominal.S[k]);
      bandModel[harmonicBand(k)] += e;
      ms += A.elemFactor(k) * e;
    }
    mf.push_back({{"variation", perts[j].description}, {"rms_mps2", std::sqrt(ms)}});
  }
  A.modelVar_.assign(K, 0.0);
  A.w2_.assign(K, 0.0);
  double cycNoise2 = 0, model2 = 0, pred2 = 0;
  for (int k = 0; k < K; ++k) {
    A.modelVar_[k] = bandModel[harmonicBand(k)] / std::max(1.0, bandCount[harmonicBand(k)]);
    const double var = A.noiseVar_[k] + A.predVar_[k] + A.modelVar_[k];
    A.w2_[k] = var > 0 ? 1.0 / var : 0.0;
    cycNoise2 += A.elemFactor(k) * A.noiseVar_[k];
    model2 += A.elemFactor(k) * A.modelVar_[k];
    pred2 += A.elemFactor(k) * A.predVar_[k];
  }
  A.lockW2_.assign(K, 0.0);
  for (int k = 0; k < K; ++k) {
    const double var = A.noiseVar_[k] + A.predVar_[k];
    if (var > 0 && k * A.fcrank_ <= 0.4 * A.fs_) A.lockW2_[k] = 1.0 / var;
  }
  // ---- phase-coherent bands and the envelope of the others
  {
    if (bandNoiseTT.empty()) bandNoiseTT = bandNoise;
    int Kc = 0;
    for (const auto& tr : A.trials_) Kc += tr.cycles;
    const double cyclesPerTrial = nT >= 2 ? double(Kc) / nT : 1.0;
    A.coherent_.assign(nb, 1);
    A.envSigma_.assign(nb, 1.0);
    A.envNoise_.assign(nb, 0.0);
    A.envMeas_.assign(nb, 0.0);
    A.envUsed_.assign(nb, 1);
    // measured power per revolution: the mean over every measured revolution
    std::vector<std::vector<double>> lpMeas(nb);
    for (const auto& tr : A.trials_)
      for (const auto& c : trialCycles(tr, N).cycles) {
        const auto Cc = rfft(c);
        for (int b = 0; b < nb; ++b) lpMeas[b].push_back(A.bandPower(Cc, b));
      }
    for (int b = 1; b < nb; ++b) {
      double U = 0, Nn = 0;
      for (int k : A.bandKs_[b]) U += A.elemFactor(k) * (A.predVar_[k] + A.modelVar_[k]), Nn += A.elemFactor(k) * A.noiseVar_[k];
      const double P = A.bandPower(nominal.S, b);
      if (U <= 0.25 * P || U <= Nn || lpMeas[b].empty()) continue;
      A.coherent_[b] = 0;
      A.envUsed_[b] = A.bandKs_[b].back() * A.fcrank_ <= 0.4 * A.fs_;
      A.envNoise_[b] = 2.0 * cyclesPerTrial * bandNoiseTT[b];
      double m = 0, lv = 0;
      for (double x : lpMeas[b]) m += x / lpMeas[b].size();
      A.envMeas_[b] = m;
      for (double x : lpMeas[b]) lv += std::pow(std::log((x + 1e-30) / (m + 1e-30)), 2) / std::max<std::size_t>(1, lpMeas[b].size() - 1);
      double pv = 0;
      int np = 0;
      const double l0 = std::log(P + A.envNoise_[b] + 1e-30);
      for (const auto& ps1 : psims)
        if (ps1.ok) pv += std::pow(std::log(A.bandPower(ps1.S, b) + A.envNoise_[b] + 1e-30) - l0, 2), ++np;
      if (np) pv /= np;
      A.envSigma_[b] = std::sqrt(std::max(0.05 * 0.05, pv + simLogVar[b] + lv / lpMeas[b].size()));
      for (int k : A.bandKs_[b]) A.w2_[k] = 0.0;
    }
    // the model-form floor in the same features the fit compares
    model2 = 0;
    for (int k = 0; k < K; ++k)
      if (A.coherent_[harmonicBand(k)]) model2 += A.elemFactor(k) * A.modelVar_[k];
    for (int b = 0; b < nb; ++b) {
      if (A.coherent_[b] || !A.envUsed_[b]) continue;
      double e = 0;
      int np = 0;
      const double a0 = std::sqrt(A.bandPower(nominal.S, b) + A.envNoise_[b]);
      for (const auto& ps1 : psims)
        if (ps1.ok) e += std::pow(std::sqrt(A.bandPower(ps1.S, b) + A.envNoise_[b]) - a0, 2), ++np;
      model2 += np ? e / np : 0.0;
    }
    int firstInc = 1;
    while (firstInc < nb && A.coherent_[firstInc]) ++firstInc;
    if (firstInc < nb) {
      rep.notes.push_back("above " + fmtNum(A.bandKs_[firstInc].front() * A.fcrank_, 4) +
                          " Hz the model does not predict the phase of the response (the plausible variations and the "
                          "cycle-to-cycle variation move it by more than half its amplitude): there the fit compares the power "
                          "per revolution in bands of crank harmonics, and the sample-by-sample prediction keeps only the part "
                          "of it that matches the measurement");
      A.log("explain: " + rep.notes.back());
    }
  }
  rep.cycle_variability_mps2 = std::sqrt(pred2);
  A.log("explain: cycle-averaged noise " + fmtNum(std::sqrt(cycNoise2)) + ", simulated cycle-to-cycle variation " +
        fmtNum(std::sqrt(pred2)) + ", model-form floor " + fmtNum(std::sqrt(model2)) + " m/s^2 RMS (" +
        std::to_string(A.sims_) + " runs)");
  rep.cycle_noise_floor_mps2 = std::sqrt(cycNoise2);
  rep.model_form_floor_mps2 = std::sqrt(model2);
  rep.dof = N;

  // ---- the nominal residual
  double shift0 = 0;
  const auto r0 = A.whitened(nominal.S, &shift0);
  for (std::size_t j = 0; j < psims.size(); ++j) {
    if (!psims[j].ok) continue;
    auto d = A.whitened(psims[j].S);
    for (std::size_t i = 0; i < d.size(); ++i) d[i] -= r0[i];
    A.pertDeltas_.push_back({std::move(d), perts[j].same_as});
  }
  rep.chi2_before = Analysis::sumsq(r0);
  const double nEl = static_cast<double>(r0.size());
  const double lnN = std::log(nEl);
  auto cycleRms = [&](const std::vector<cd>& S, double d) { return std::sqrt(A.robustMs(S, d)); };
  rep.cycle_rms_before_mps2 = cycleRms(nominal.S, shift0);

  // Non-synchronous part: each trial minus the grand cycle average (model independent).
  std::vector<std::vector<double>> u;
  for (const auto& tr : A.trials_) {
    std::vector<double> x(tr.a.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ph = std::fmod(std::fmod(tr.th[i], kTwoPi) + kTwoPi, kTwoPi) * N / kTwoPi;
      const int j = static_cast<int>(std::floor(ph)) % N;
      const double s = ph - std::floor(ph);
      x[i] = tr.a[i] - (A.Mgrid_[j] + s * (A.Mgrid_[(j + 1) % N] - A.Mgrid_[j]));
    }
    u.push_back(std::move(x));
  }
  std::size_t L = u[0].size();
  for (auto& x : u) L = std::min(L, x.size());
  const int nbins = static_cast<int>(L / 2 + 1);
  std::vector<double> P(nbins, 0.0), hann(L);
  double sw = 0, sw2 = 0;
  for (std::size_t i = 0; i < L; ++i) {
    hann[i] = 0.5 - 0.5 * std::cos(kTwoPi * i / L);
    sw += hann[i];
    sw2 += hann[i] * hann[i];
  }
  for (const auto& x : u) {
    std::vector<double> y(L);
    for (std::size_t i = 0; i < L; ++i) y[i] = x[i] * hann[i];
    auto X = rfft(y);  // scaled by 1/L
    for (int j = 0; j < nbins; ++j) {
      const double f = (j == 0 || 2 * j == static_cast<int>(L)) ? 1.0 : 2.0;
      P[j] += f * std::norm(X[j]) * L * L / (L * sw2) / nT;
    }
  }
  // Running-median floor, corrected to the mean of a chi^2_{2n}/(2n) variable.
  const int W = std::max(8, nbins / 200);
  std::vector<double> floorP(nbins);
  const double dofP = 2.0 * nT;
  const double medCorr = dofP / chi2Quantile(dofP, 0.5);
  for (int j = 0; j < nbins; ++j) {
    std::vector<double> win;
    for (int i = std::max(0, j - W); i <= std::min(nbins - 1, j + W); ++i) win.push_back(P[i]);
    std::nth_element(win.begin(), win.begin() + win.size() / 2, win.end());
    floorP[j] = win[win.size() / 2] * medCorr;
  }
  int Ktot = 0;
  for (const auto& tr : A.trials_) Ktot += tr.cycles;
  double sigma2 = 0;
  for (int j = 0; j < nbins; ++j) sigma2 += floorP[j];
  sigma2 *= Ktot > 1 ? double(Ktot) / (Ktot - 1) : 1.0;
  rep.noise_floor_mps2 = std::sqrt(sigma2);
  const double df = A.fs_ / L;
  const double thr = chi2Quantile(dofP, 1.0 - options.alpha / nbins) / dofP;
  std::vector<Tone> tones;
  std::vector<std::pair<Tone, int>> harmonicTones;  // leakage of crank-harmonic content (tone, order)
  {
    std::vector<int> peaks;
    for (int j = 0; j < nbins; ++j) {
      if (!(P[j] > thr * floorP[j])) continue;
      if ((j > 0 && P[j - 1] > P[j]) || (j + 1 < nbins && P[j + 1] >= P[j])) continue;
      peaks.push_back(j);
    }
    std::sort(peaks.begin(), peaks.end(), [&](int a, int b) { return P[a] > P[b]; });
    std::vector<int> kept;
    for (int j : peaks) {
      bool near = false;
      for (int k : kept) near |= std::abs(k - j) <= 4;
      if (!near) kept.push_back(j);
    }
    for (int j : kept) {
      if (tones.size() >= 5) break;
      double e = 0;
      for (int i = std::max(0, j - 2); i <= std::min(nbins - 1, j + 2); ++i) e += std::max(0.0, P[i] - floorP[i]);
      // refine the frequency: maximise the summed periodogram over +-1 bin
      auto pw = [&](double f) {
        double acc = 0;
        for (const auto& x : u) {
          cd s = 0;
          const cd step = std::polar(1.0, -kTwoPi * f / A.fs_);
          cd ph = 1;
          for (std::size_t i = 0; i < L; ++i) s += x[i] * hann[i] * ph, ph *= step;
          acc += std::norm(s);
        }
        return acc;
      };
      double lo = std::max(0.0, (j - 1) * df), hi = (j + 1) * df;
      const double g = (std::sqrt(5.0) - 1) / 2;
      for (int it = 0; it < 24; ++it) {
        const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
        if (pw(a) > pw(b)) hi = b;
        else lo = a;
      }
      Tone tone{0.5 * (lo + hi), std::sqrt(2.0 * e), P[j] / floorP[j]};
      // A tone at a crank harmonic (within half a bin) where the cycle average
      // has stronger content at that order is that content leaking into the
      // non-synchronous part (a crank speed not constant between or within
      // trials): crank-harmonic content, not a non-synchronous tone.
      const int ko = static_cast<int>(std::lround(tone.f / A.fcrank_));
      if (ko >= 1 && ko < K && std::abs(tone.f - ko * A.fcrank_) <= 0.5 * df && 2.0 * std::abs(A.M_[ko]) > tone.amp) {
        harmonicTones.push_back({tone, ko});
        continue;
      }
      tones.push_back(tone);
    }
  }

  // ---- residual features (evidence)
  json feat;
  {
    const double d = shift0;
    std::vector<double> res(N), v(N), sv(N), as(N), fc(N);
    for (int k = 0; k < N; ++k) {
      const double ph = kTwoPi * k / N + d;
      res[k] = A.Mgrid_[k] - periodicSample(nominal.th, nominal.s, ph);
      v[k] = periodicSample(nominal.th, nominal.v, ph);
      sv[k] = v[k] > 0 ? 1.0 : (v[k] < 0 ? -1.0 : 0.0);
      as[k] = periodicSample(nominal.th, nominal.s, ph);
      fc[k] = nominal.fc.empty() ? 0.0 : periodicSample(nominal.th, nominal.fc, ph);
    }
    auto corr = [&](const std::vector<double>& x) {
      double mx = 0, my = 0;
      for (int k = 0; k < N; ++k) mx += x[k] / N, my += res[k] / N;
      double sxy = 0, sxx = 0, syy = 0;
      for (int k = 0; k < N; ++k) sxy += (x[k] - mx) * (res[k] - my), sxx += (x[k] - mx) * (x[k] - mx), syy += (res[k] - my) * (res[k] - my);
      return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
    };
    const cd R0 = A.M_[0] - nominal.S[0];
    feat["mean_offset_mps2"] = R0.real();
    feat["mean_offset_sigma_mps2"] = std::sqrt(A.noiseVar_[0] + A.modelVar_[0]);
    feat["correlation_with_slider_velocity"] = corr(v);
    feat["correlation_with_sign_of_velocity"] = corr(sv);
    feat["correlation_with_simulated_acceleration"] = corr(as);
    feat["correlation_with_contact_force"] = corr(fc);
    feat["contact_events_in_simulation"] = nominal.events;
    // harmonic content: whitened significance per order
    json harm = json::array();
    std::vector<std::pair<double, int>> hs;
    double syncExcess = 0;
    for (int k = 1; k < K; ++k) {
      const cd R = A.M_[k] - nominal.S[k] * std::polar(1.0, k * d);
      hs.push_back({A.elemFactor(k) * std::norm(R) * A.w2_[k], k});
      syncExcess += A.elemFactor(k) * (std::norm(R) - A.noiseVar_[k]);
    }
    std::sort(hs.rbegin(), hs.rend());
    for (int i = 0; i < 5 && i < static_cast<int>(hs.size()); ++i) {
      const int k = hs[i].second;
      const cd R = A.M_[k] - nominal.S[k] * std::polar(1.0, k * d);
      harm.push_back({{"order", k}, {"frequency_hz", k * A.fcrank_}, {"amplitude_mps2", 2 * std::abs(R)},
                      {"chi2", hs[i].first}});
    }
    feat["strongest_crank_harmonics"] = harm;
    feat["crank_harmonic_excess_rms_mps2"] = std::sqrt(std::max(0.0, syncExcess));
    const double msU = Analysis::meanSquare(u);
    feat["non_harmonic_excess_rms_mps2"] = std::sqrt(std::max(0.0, msU - sigma2));
    json tj = json::array();
    for (const auto& t : tones) tj.push_back({{"frequency_hz", t.f}, {"amplitude_mps2", t.amp}, {"power_over_floor", t.ratio}});
    feat["non_harmonic_tones"] = tj;
    json hj = json::array();
    for (const auto& [t, k] : harmonicTones)
      hj.push_back({{"order", k}, {"frequency_hz", t.f}, {"amplitude_mps2", t.amp}, {"power_over_floor", t.ratio}});
    feat["non_repeatable_crank_harmonic_content"] = hj;
    // ringing: the strongest whitened residual band above 20 crank orders, its half-power width
    int kr = -1;
    double best = 0;
    for (int k = 20; k < K; ++k) {
      const double c = std::norm(A.M_[k] - nominal.S[k] * std::polar(1.0, k * d)) * A.w2_[k];
      if (c > best) best = c, kr = k;
    }
    if (kr > 0 && best > chi2Quantile(2, 1 - options.alpha / K) / 2) {
      auto mag = [&](int k) { return std::abs(A.M_[k] - nominal.S[k] * std::polar(1.0, k * d)); };
      const double m0 = mag(kr);
      int a = kr, b = kr;
      while (a > 1 && mag(a - 1) > m0 / std::sqrt(2.0)) --a;
      while (b < K - 1 && mag(b + 1) > m0 / std::sqrt(2.0)) ++b;
      const double f0 = kr * A.fcrank_, bw = std::max(1, b - a) * A.fcrank_;
      feat["ringing"] = {{"frequency_hz", f0}, {"damping_ratio", bw / (2 * f0)}, {"decay_rate_per_s", kPi * bw}};
    }
    feat["model_form_variations"] = mf;
    feat["angle_shift_deg"] = shift0 * 180 / kPi;
  }
  rep.features = feat;

  // ---- candidates
  const auto lib = effectLibrary(base, A.fcrank_, A.fs_);
  std::set<std::string> ids;
  for (const auto& v : lib) ids.insert(v.id);
  ids.insert("base_vibration");
  const double alphaC = options.alpha / std::max<std::size_t>(1, ids.size());
  Fitter fitter(A, base);
  std::vector<FitResult> screened;
  for (const auto& v : lib) {
    Spec sp;
    sp.v.push_back(&v);
    std::vector<double> z0;
    for (auto& p : v.params) z0.push_back(std::isnan(p.null_value) ? 0.0 : toZ(p, p.null_value));
    auto fr = screen(fitter, sp, z0, r0, 0);
    A.log("explain: screening " + sp.name() + (fr.ok ? ": chi2 -> " + fmtNum(fr.screen_chi2, 6) : ": failed"));
    if (fr.ok) screened.push_back(fr);
  }
  auto bicGain = [&](double dchi2, int k) { return dchi2 - k * lnN; };
  std::sort(screened.begin(), screened.end(), [&](const FitResult& a, const FitResult& b) {
    return bicGain(rep.chi2_before - a.screen_chi2, a.spec.nparams()) > bicGain(rep.chi2_before - b.screen_chi2, b.spec.nparams());
  });
  A.log("explain: screened " + std::to_string(screened.size()) + " candidate variants (" + std::to_string(A.sims_) + " runs)");
  std::vector<FitResult> refined;
  std::set<std::string> refinedIds;
  for (auto& fr : screened) {
    if (static_cast<int>(refined.size()) >= options.refine_top) break;
    if (refinedIds.count(fr.spec.v[0]->id)) continue;
    refinedIds.insert(fr.spec.v[0]->id);
    refine(fitter, fr, options.max_iterations);
    if (fr.ok && fr.refined) refined.push_back(fr);
    A.log("explain: fitted " + fr.spec.name() + ": chi2 " + fmtNum(rep.chi2_before, 6) + " -> " + fmtNum(fr.chi2, 6));
  }
  // scores of every candidate id (refined, else screened)
  std::map<std::string, CandidateScore> scores;
  std::vector<std::string> belowFloor;  // significant by the likelihood ratio, but refused (why)
  // mean square of the residual of all samples: nominal, and for a fit
  auto rawMs = [&](const Eval& e) { return Analysis::meanSquare(A.rawResidual(e.sim, e.shift)); };
  const double msBefore = Analysis::meanSquare(A.rawResidual(nominal, shift0));
  auto scoreOf = [&](const FitResult& fr, double chi2, bool isRef) {
    CandidateScore c;
    c.id = fr.spec.v[0]->id;
    c.variant = fr.spec.v[0]->variant;
    const int k = fr.spec.nparams() + (c.id == "drive_speed_ripple" || c.id == "geometry_error" || c.id == "mass_error" ? 1 : 0);
    c.delta_chi2 = rep.chi2_before - chi2;
    c.score = bicGain(c.delta_chi2, k);
    c.p_value = chi2Survival(k, c.delta_chi2);
    c.significant = isRef && c.p_value < alphaC && c.score > 0;
    // An effect must change the cycle-averaged prediction by more than the
    // plausible variations of the uncertain parameters do: below the model-form
    // floor its improvement cannot be told from the model's own uncertainty.
    if (c.significant && fr.eval && fr.eval->ok) {
      const double after = cycleRms(fr.eval->sim.S, fr.eval->shift);
      const double gain2 = rep.cycle_rms_before_mps2 * rep.cycle_rms_before_mps2 - after * after;
      if (!(gain2 > model2)) {
        c.significant = false;
        belowFloor.push_back("refused (below the model-form floor): " + c.id + (c.variant.empty() ? "" : " (" + c.variant + ")") +
                             " improves the cycle-averaged residual by " +
                             fmtNum(std::sqrt(std::max(0.0, gain2)), 3) + " m/s^2 RMS, below the model-form floor " +
                             fmtNum(std::sqrt(model2), 3) + " m/s^2");
      }
      // Nor may it make the sample-by-sample residual worse: a fit to the
      // robust features that the time series contradicts has found something
      // else in them (another effect's leakage, the sliding it changes).
      if (c.significant && rawMs(*fr.eval) >= msBefore) {
        c.significant = false;
        belowFloor.push_back("refused: " + c.id + (c.variant.empty() ? "" : " (" + c.variant + ")") +
                             " improves the cycle-averaged residual but makes the residual of all samples worse");
      }
    }
    std::vector<double> x;
    for (int j = 0; j < fr.spec.nparams(); ++j) x.push_back(toPhys(fr.spec.param(j), fr.z[j]));
    c.parameters = effectParametersJson(*fr.spec.v[0], x, isRef ? fr.sx : std::vector<double>{});
    if (!isRef) c.parameters["screening_only"] = true;
    return c;
  };
  for (const auto& fr : refined) scores[fr.spec.v[0]->id] = scoreOf(fr, fr.chi2, true);
  for (const auto& fr : screened)
    if (!scores.count(fr.spec.v[0]->id)) scores[fr.spec.v[0]->id] = scoreOf(fr, fr.screen_chi2, false);

  // ---- selection: best single, then a second effect on top of it
  std::vector<FitResult*> chosenSingles;
  FitResult* best = nullptr;
  for (auto& fr : refined)
    if (scores[fr.spec.v[0]->id].significant && (!best || scores[fr.spec.v[0]->id].score > scores[best->spec.v[0]->id].score))
      best = &fr;
  FitResult finalFit;
  bool haveFinal = false;
  if (best) {
    finalFit = *best;
    haveFinal = true;
    if (options.max_effects >= 2) {
      Fitter f2(A, base);
      std::vector<FitResult> scr2;
      for (const auto& v : lib) {
        if (v.id == best->spec.v[0]->id) continue;
        Spec sp = best->spec;
        sp.v.push_back(&v);
        std::vector<double> z0 = best->z;
        for (auto& p : v.params) z0.push_back(std::isnan(p.null_value) ? 0.0 : toZ(p, p.null_value));
        auto fr = screen(f2, sp, z0, {}, best->spec.nparams());
        if (fr.ok) scr2.push_back(fr);
      }
      std::sort(scr2.begin(), scr2.end(), [](const FitResult& a, const FitResult& b) { return a.screen_chi2 < b.screen_chi2; });
      std::set<std::string> seen;
      int tried = 0;
      FitResult* bestPair = nullptr;
      std::vector<FitResult> pairs;
      pairs.reserve(4);
      for (auto& fr : scr2) {
        if (tried >= 2) break;
        if (seen.count(fr.spec.v[1]->id)) continue;
        seen.insert(fr.spec.v[1]->id);
        const int k2 = static_cast<int>(fr.spec.v[1]->params.size());
        if (bicGain(best->chi2 - fr.screen_chi2, k2) < -10 * lnN) continue;  // hopeless even linearised
        ++tried;
        refine(f2, fr, options.max_iterations);
        A.log("explain: fitted " + fr.spec.name() + ": chi2 " + fmtNum(best->chi2, 6) + " -> " + fmtNum(fr.chi2, 6));
        if (fr.ok && fr.refined) pairs.push_back(fr);
      }
      const double msBest = best->eval && best->eval->ok ? rawMs(*best->eval) : 0.0;
      for (auto& pr : pairs) {
        const int k2 = static_cast<int>(pr.spec.v[1]->params.size()) + (pr.spec.v[1]->id == "drive_speed_ripple" ? 1 : 0);
        const double d = best->chi2 - pr.chi2;
        bool aboveFloor = true;
        if (pr.eval && pr.eval->ok && best->eval && best->eval->ok) {
          const double b1 = cycleRms(best->eval->sim.S, best->eval->shift), b2 = cycleRms(pr.eval->sim.S, pr.eval->shift);
          const bool floorOk = b1 * b1 - b2 * b2 > model2, rawOk = rawMs(*pr.eval) < msBest;
          aboveFloor = floorOk && rawOk;
          if (!aboveFloor && chi2Survival(k2, d) < alphaC && bicGain(d, k2) > 0)
            belowFloor.push_back(!floorOk ? "refused (below the model-form floor): " + pr.spec.name() +
                                                ": the second effect improves the cycle-averaged residual by less than the model-form floor"
                                          : "refused: " + pr.spec.name() + ": the second effect makes the residual of all samples worse");
        }
        if (aboveFloor && chi2Survival(k2, d) < alphaC && bicGain(d, k2) > 0 && (!bestPair || pr.chi2 < bestPair->chi2)) bestPair = &pr;
      }
      if (bestPair) finalFit = *bestPair;
      finalFit.eval = nullptr;  // owned by f2
    }
  }
  // ---- phase lock: a deterministic model with the right parameters reproduces
  // the response sample by sample (docs/model.md, "The reference rig": converged runs
  // agree to 1e-5 m/s^2), phase included, where the robust features above only
  // bracket the parameters. Refit on every crank harmonic against the noise
  // alone, from the robust solution, and keep it only if it locks on: the
  // cycle average then matches to within the noise, which no wrong parameter
  // set does over thousands of samples.
  Fitter fx(A, base);  // the chosen effects at their robust fit
  const Eval* robust = haveFinal ? fx.evaluate(finalFit.spec, {finalFit.z})[0] : nullptr;
  bool phaseLocked = false;
  Sim lockedSim;
  if (haveFinal && robust->ok && options.lock_iterations > 0) {
    Fitter fl(A, base);
    fl.lock = true;
    fl.fdStep = 0.02;
    FitResult lk = finalFit;
    lk.refined = false;
    const Eval* start = fl.evaluate(lk.spec, {lk.z})[0];
    const double dof = start->ok ? std::max<double>(1.0, static_cast<double>(start->r.size()) - lk.spec.nparams()) : 1.0;
    StopAbove stop(A, 10.0 * kLockChi2PerDof * dof);
    if (start->ok) refine(fl, lk, options.lock_iterations, &stop);
    phaseLocked = lk.refined && lk.eval && lk.eval->ok && lk.chi2 <= kLockChi2PerDof * dof && rawMs(*lk.eval) < rawMs(*robust);
    A.log("explain: phase lock " + lk.spec.name() + ": " +
          (lk.refined ? "chi2/dof " + fmtNum(lk.chi2 / dof, 4) : std::string("stopped")) + (phaseLocked ? ", locked" : ", not locked"));
    if (phaseLocked) {
      lockedSim = lk.eval->sim;
      finalFit.z = lk.z;
      finalFit.x = lk.x;
      finalFit.sx = lk.sx;
      rep.notes.push_back("phase-locked: with the fitted parameters the model reproduces every crank harmonic, phase "
                          "included, to within the noise (chi2/dof " + fmtNum(lk.chi2 / dof, 3) +
                          "); the parameters and their uncertainty are from that fit");
    }
  }
  // ---- final synchronous model and its raw residual
  Sim finalSim = nominal;
  double finalShift = shift0;
  json finalStudy = base;
  if (haveFinal) {
    finalStudy = fx.studyFor(finalFit.spec, finalFit.z);
    if (robust->ok) {  // (a lock starts from a robust fit that ran)
      finalSim = phaseLocked ? lockedSim : robust->sim;
      rep.chi2_after = Analysis::sumsq(A.whitened(finalSim.S, &finalShift));
    }
  } else {
    rep.chi2_after = rep.chi2_before;
  }
  rep.cycle_rms_after_mps2 = cycleRms(finalSim.S, finalShift);
  auto rawAfter = A.rawResidual(finalSim, finalShift);
  double msAfter = Analysis::meanSquare(rawAfter);

  // explained fractions of the synchronous effects (of the excess over the noise floor)
  auto fracOf = [&](double msFit) { return std::clamp((msBefore - msFit) / std::max(1e-30, msBefore - sigma2), 0.0, 1.0); };
  if (haveFinal) {
    double msPrev = msBefore;
    for (std::size_t i = 0; i < finalFit.spec.v.size(); ++i) {
      FittedEffect fe;
      const auto* v = finalFit.spec.v[i];
      fe.id = v->id;
      fe.variant = v->variant;
      int off = 0;
      for (std::size_t j = 0; j < i; ++j) off += static_cast<int>(finalFit.spec.v[j]->params.size());
      std::vector<double> x, sx;
      for (std::size_t j = 0; j < v->params.size(); ++j) {
        x.push_back(toPhys(v->params[j], finalFit.z[off + j]));
        sx.push_back(off + j < finalFit.sx.size() ? finalFit.sx[off + j] : 0.0);
        fe.parameters.push_back({v->params[j].name, v->params[j].unit, x.back(), sx.back()});
      }
      fe.patch = effectParametersJson(*v, x, sx);
      double msThis = msAfter;
      if (i == 0 && finalFit.spec.v.size() > 1) {
        // the first effect alone: its single fit
        for (const auto& fr : refined)
          if (fr.spec.v[0] == v && fr.eval && fr.eval->ok) {
            msThis = rawMs(*fr.eval);
            fe.delta_chi2 = rep.chi2_before - fr.chi2;
          }
      } else if (i == 1) {
        fe.delta_chi2 = best->chi2 - rep.chi2_after;
      } else {
        fe.delta_chi2 = rep.chi2_before - rep.chi2_after;
      }
      fe.explained_fraction = std::max(0.0, fracOf(msThis) - fracOf(msPrev));
      msPrev = msThis;
      const int k = static_cast<int>(v->params.size());
      fe.delta_bic = bicGain(fe.delta_chi2, k);
      fe.p_value = chi2Survival(k, fe.delta_chi2);
      rep.effects.push_back(fe);
    }
  }

  // ---- base vibration from the non-harmonic tones
  std::vector<Tone> leftover;
  double msNonSync = 0;
  {
    int maxC = 0;
    for (const auto& tr : A.trials_) maxC = std::max(maxC, tr.cycles);
    bool bvUsed = false;
    std::optional<Sim> ownLong;  // the final model over the trials' length, without base vibration
    const std::vector<std::vector<double>> rawPreBV = rawAfter;
    for (const auto& tone : tones) {
      const double disp = tone.amp / std::pow(kTwoPi * std::max(tone.f, 1e-6), 2);
      const bool plausible = !bvUsed && tone.f > 0 && tone.f < 0.45 * A.fs_ && disp <= 1e-3 && finalStudy.contains("sensor");
      if (!plausible) {
        leftover.push_back(tone);
        continue;
      }
      EffectVariant bv{"base_vibration", "x", {}, {}, false};
      const double Aref = std::max(tone.amp, 1e-3);
      if (!ownLong) ownLong = A.batch({finalStudy}, maxC + 1)[0];
      // A tone that the fitted model itself produces (the cycle-to-cycle
      // variation of the sliding in a clearance joint is not synchronous with
      // the crank) is the mechanism's own response, not a vibrating platform.
      const double ownAmp = nonSynchronousAmplitude(*ownLong, N, tone.f, 3.0 * df, 0.05 * tone.f);
      if (ownAmp >= 0.5 * tone.amp) {
        rep.notes.push_back("tone at " + fmtNum(tone.f, 4) + " Hz (" + fmtNum(tone.amp, 3) +
                            " m/s^2): the model's own response has as much within 5 % of it (" + fmtNum(ownAmp, 3) +
                            " m/s^2 not synchronous with the crank over " + std::to_string(maxC + 1) +
                            " simulated revolutions): not a base vibration");
        continue;
      }
      std::vector<json> lsims{applyEffect(finalStudy, bv, {tone.f, Aref, 0.0}), applyEffect(finalStudy, bv, {tone.f, Aref, 90.0})};
      auto L2 = A.batch(lsims, maxC + 1);
      const std::vector<Sim> L3{*ownLong, L2[0], L2[1]};
      if (!L3[0].ok || !L3[1].ok || !L3[2].ok) {
        leftover.push_back(tone);
        continue;
      }
      // sim sample index by angle: the sim angle is monotonic
      const double simRev0 = kTwoPi * std::ceil(L3[0].th.front() / kTwoPi - 1e-9);
      auto interp = [](const std::vector<double>& th, const std::vector<double>& v, double x) {
        auto it = std::upper_bound(th.begin(), th.end(), x);
        std::size_t j = std::clamp<std::size_t>(it - th.begin(), 1, th.size() - 1);
        const double s = (x - th[j - 1]) / (th[j] - th[j - 1]);
        return v[j - 1] + s * (v[j] - v[j - 1]);
      };
      double ssBefore = 0, ssAfter = 0;
      std::vector<double> amps, phases;
      std::vector<std::vector<double>> newRaw = rawAfter;
      std::size_t nTot = 0;
      for (std::size_t i = 0; i < A.trials_.size(); ++i) {
        const auto& tr = A.trials_[i];
        const std::size_t n = tr.a.size();
        std::vector<double> d0(n), d9(n);
        Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
        Eigen::Vector2d h = Eigen::Vector2d::Zero();
        for (std::size_t s = 0; s < n; ++s) {
          const double x = simRev0 + (tr.th[s] - tr.rev0) + finalShift;
          const double b0 = interp(L3[0].th, L3[0].s, x);
          d0[s] = interp(L3[1].th, L3[1].s, x) - b0;
          d9[s] = interp(L3[2].th, L3[2].s, x) - b0;
        }
        // Only the response at the tone and at its sidebands f +- k fcrank,
        // off the crank harmonics: with a clearance joint the mechanism's
        // response to the base motion changes with the crank angle, so it is
        // modulated by the crank harmonics; the rest of the difference is the
        // sliding the base motion moves, whose phase no model predicts.
        // Four sidebands: on Scheme 2 they hold about half the response.
        d0 = bandpass(d0, A.fs_, tone.f, 3.0 * df, A.fcrank_, 4);
        d9 = bandpass(d9, A.fs_, tone.f, 3.0 * df, A.fcrank_, 4);
        for (std::size_t s = 0; s < n; ++s) {
          G(0, 0) += d0[s] * d0[s], G(0, 1) += d0[s] * d9[s], G(1, 1) += d9[s] * d9[s];
          h(0) += d0[s] * rawAfter[i][s], h(1) += d9[s] * rawAfter[i][s];
        }
        G(1, 0) = G(0, 1);
        const Eigen::Vector2d c = G.ldlt().solve(h);
        for (std::size_t s = 0; s < n; ++s) {
          newRaw[i][s] = rawAfter[i][s] - c(0) * d0[s] - c(1) * d9[s];
          ssBefore += rawAfter[i][s] * rawAfter[i][s];
          ssAfter += newRaw[i][s] * newRaw[i][s];
        }
        nTot += n;
        amps.push_back(Aref * std::hypot(c(0), c(1)));
        phases.push_back(std::atan2(c(1), c(0)) * 180 / kPi);
      }
      const int kbv = 2 * nT + 1;
      const double dchi2 = (ssBefore - ssAfter) / sigma2;
      const double dbic = dchi2 - kbv * std::log(double(nTot));
      const double pv = chi2Survival(kbv, dchi2);
      double am = 0, as = 0;
      for (double a : amps) am += a / amps.size();
      for (double a : amps) as += (a - am) * (a - am);
      as = amps.size() > 1 ? std::sqrt(as / (amps.size() - 1) / amps.size()) : 0.0;
      // Cramer-Rao bound of the frequency of a sinusoid in white noise, over all trials
      const double sf = std::sqrt(24.0 * sigma2 / (am * am * std::pow(double(L), 3) * nT)) * A.fs_ / kTwoPi;
      CandidateScore cs;
      cs.id = "base_vibration";
      cs.variant = "x";
      cs.delta_chi2 = dchi2;
      cs.score = dbic;
      cs.p_value = pv;
      // A platform vibration that accounts for a fraction of the tone is not what makes it.
      cs.significant = pv < alphaC && dbic > 0 && am >= 0.5 * tone.amp;
      if (pv < alphaC && dbic > 0 && !cs.significant)
        rep.notes.push_back("tone at " + fmtNum(tone.f, 4) + " Hz (" + fmtNum(tone.amp, 3) + " m/s^2): a base vibration fitted to it has " +
                            fmtNum(am, 3) + " m/s^2 only (the response of the mechanism to it differs): not a base vibration");
      cs.parameters = {{"frequency_hz", tone.f}, {"frequency_hz_sigma", sf}, {"acceleration_amplitude_mps2", am},
                       {"acceleration_amplitude_mps2_sigma", as}, {"axis", "x"}, {"phase_deg_per_trial", phases}};
      if (!scores.count("base_vibration") || cs.score > scores["base_vibration"].score) scores["base_vibration"] = cs;
      if (!cs.significant) {
        leftover.push_back(tone);
        continue;
      }
      bvUsed = true;
      FittedEffect fe;
      fe.id = "base_vibration";
      fe.variant = "x";
      fe.parameters = {{"frequency_hz", "Hz", tone.f, sf}, {"acceleration_amplitude_mps2", "m/s^2", am, as}};
      fe.patch = cs.parameters;
      fe.delta_chi2 = dchi2;
      fe.delta_bic = dbic;
      fe.p_value = pv;
      const double msNew = Analysis::meanSquare(newRaw);
      fe.explained_fraction = std::clamp((msAfter - msNew) / std::max(1e-30, msBefore - sigma2), 0.0, 1.0);
      fe.evidence = "non-harmonic tone at " + fmtNum(tone.f, 4) + " Hz, " + fmtNum(tone.amp, 3) + " m/s^2 (" +
                    fmtNum(tone.ratio, 3) + " times the local noise floor in every trial's spectrum)";
      msAfter = msNew;
      rawAfter = std::move(newRaw);
      finalStudy = applyEffect(finalStudy, bv, {tone.f, am, phases.empty() ? 0.0 : phases[0]});
      rep.effects.push_back(fe);
    }
    // Tones that the fitted base vibration accounts for (its spectral leakage
    // into neighbouring bins and into the cycle average) are no longer
    // unexplained: test the others again on the non-synchronous part with the
    // fitted vibration removed.
    if (bvUsed) {
      std::vector<std::vector<double>> uAfter = u;
      for (std::size_t i = 0; i < uAfter.size(); ++i)
        for (std::size_t s = 0; s < uAfter[i].size() && s < rawPreBV[i].size(); ++s) uAfter[i][s] -= rawPreBV[i][s] - rawAfter[i][s];
      auto stillThere = [&](const Tone& t) {
        const int j = std::clamp(static_cast<int>(std::lround(t.f / df)), 0, nbins - 1);
        double acc = 0;
        for (const auto& x : uAfter) {
          cd sum = 0;
          const cd step = std::polar(1.0, -kTwoPi * t.f / A.fs_);
          cd ph = 1;
          for (std::size_t i = 0; i < L; ++i) sum += x[i] * hann[i] * ph, ph *= step;
          acc += ((j == 0 || 2 * j == static_cast<int>(L)) ? 1.0 : 2.0) * std::norm(sum) / (double(L) * sw2) / nT;
        }
        return acc > thr * floorP[j];
      };
      std::vector<Tone> keep;
      for (const auto& t : leftover)
        if (stillThere(t)) keep.push_back(t);
      leftover = keep;
      std::vector<std::pair<Tone, int>> keepH;
      for (const auto& h : harmonicTones)
        if (stillThere(h.first)) keepH.push_back(h);
      harmonicTones = keepH;
    }
    (void)msNonSync;
  }
  rep.rms_before_mps2 = std::sqrt(msBefore);
  rep.rms_after_mps2 = std::sqrt(msAfter);

  // ---- evidence texts
  for (auto& fe : rep.effects) {
    if (!fe.evidence.empty()) continue;
    std::ostringstream ev;
    const auto& hs = feat["strongest_crank_harmonics"];
    std::string orders;
    for (std::size_t i = 0; i < std::min<std::size_t>(3, hs.size()); ++i) orders += (i ? ", " : "") + std::to_string(hs[i]["order"].get<int>());
    if (fe.id == "drive_speed_ripple")
      ev << "crank-harmonic residual at orders " << orders << " (excess " << fmtNum(feat["crank_harmonic_excess_rms_mps2"]) << " m/s^2 RMS)";
    else if (fe.id == "guide_friction")
      ev << "residual correlates with sign(v) (r = " << fmtNum(feat["correlation_with_sign_of_velocity"].get<double>(), 2)
         << ") and with v (r = " << fmtNum(feat["correlation_with_slider_velocity"].get<double>(), 2) << ")";
    else if (fe.id == "sensor_misalignment")
      ev << "mean offset " << fmtNum(feat["mean_offset_mps2"].get<double>()) << " +- " << fmtNum(feat["mean_offset_sigma_mps2"].get<double>())
         << " m/s^2; correlation with the simulated acceleration r = " << fmtNum(feat["correlation_with_simulated_acceleration"].get<double>(), 2);
    else if (fe.id == "sensor_resonance")
      ev << (feat.contains("ringing") ? "ringing near " + fmtNum(feat["ringing"]["frequency_hz"].get<double>(), 4) + " Hz; " : std::string())
         << "high-order crank harmonics differ (orders " << orders << ")";
    else
      ev << "crank-harmonic residual at orders " << orders << ", correlation with the simulated acceleration r = "
         << fmtNum(feat["correlation_with_simulated_acceleration"].get<double>(), 2) << ", with the contact force r = "
         << fmtNum(feat["correlation_with_contact_force"].get<double>(), 2);
    ev << "; chi2 drop " << fmtNum(fe.delta_chi2, 4) << " (p = " << fmtNum(fe.p_value, 2) << ", BIC gain " << fmtNum(fe.delta_bic, 4) << ")";
    fe.evidence = ev.str();
  }

  // ---- unexplained
  const bool syncLeft = chi2Survival(nEl - (haveFinal ? finalFit.spec.nparams() : 0), rep.chi2_after) < options.alpha;
  if (syncLeft) {
    std::vector<std::pair<double, int>> hs;
    for (int k = 0; k < K; ++k) {
      const cd R = A.M_[k] - finalSim.S[k] * std::polar(1.0, k * finalShift);
      hs.push_back({A.elemFactor(k) * std::norm(R) * A.w2_[k], k});
    }
    std::sort(hs.rbegin(), hs.rend());
    const double q = chi2Quantile(2, 1 - options.alpha / K);
    for (int i = 0; i < 5 && i < static_cast<int>(hs.size()); ++i) {
      if (hs[i].first < q) break;
      const int k = hs[i].second;
      const cd R = A.M_[k] - finalSim.S[k] * std::polar(1.0, k * finalShift);
      Unexplained ue;
      ue.frequency_hz = k * A.fcrank_;
      ue.amplitude_mps2 = (k == 0 ? 1.0 : 2.0) * std::abs(R);
      ue.description = k == 0 ? "unexplained mean offset " + fmtNum(R.real(), 3) + " m/s^2"
                              : "unexplained crank-harmonic content at order " + std::to_string(k) + " (" + fmtNum(ue.frequency_hz, 4) +
                                    " Hz), " + fmtNum(ue.amplitude_mps2, 3) + " m/s^2";
      rep.unexplained.push_back(ue);
    }
  }
  {
    const double q1 = chi2Quantile(1, 1 - options.alpha / nb);
    for (int b = 1; b < nb; ++b) {
      if (A.coherent_[b] || !A.envUsed_[b]) continue;
      const double z = A.envelopeResidual(finalSim.S, b) / A.envSigma_[b];
      if (z * z < q1) continue;
      if (phaseLocked) {  // the phase-locked comparison of the band's harmonics is the sharper test
        int dofB = 0;
        const double c2 = A.lockChi2(finalSim.S, b, &dofB);
        if (dofB > 0 && chi2Survival(dofB, c2) >= options.alpha / nb) continue;
      }
      const double meas = std::sqrt(A.envMeas_[b]), sim = std::sqrt(A.bandPower(finalSim.S, b) + A.envNoise_[b]);
      Unexplained ue;
      ue.frequency_hz = 0.5 * (A.bandKs_[b].front() + A.bandKs_[b].back()) * A.fcrank_;
      ue.amplitude_mps2 = std::sqrt(std::abs(meas * meas - sim * sim));
      ue.description = std::string(meas > sim ? "more" : "less") + " content between " + fmtNum(A.bandKs_[b].front() * A.fcrank_, 4) +
                       " and " + fmtNum(A.bandKs_[b].back() * A.fcrank_, 4) + " Hz than simulated: " + fmtNum(meas, 3) +
                       " m/s^2 RMS per revolution measured, " + fmtNum(sim, 3) + " simulated";
      rep.unexplained.push_back(ue);
    }
  }
  for (const auto& t : leftover) {
    Unexplained ue;
    ue.frequency_hz = t.f;
    ue.amplitude_mps2 = t.amp;
    ue.description = (t.f < A.fcrank_ ? "unexplained low-frequency (below the crank frequency) content at " : "unexplained tone at ") +
                     fmtNum(t.f, 4) + " Hz, " + fmtNum(t.amp, 3) + " m/s^2 (not synchronous with the crank)";
    rep.unexplained.push_back(ue);
  }
  for (const auto& [t, k] : harmonicTones) {
    Unexplained ue;
    ue.frequency_hz = t.f;
    ue.amplitude_mps2 = t.amp;
    ue.description = "crank-harmonic content at order " + std::to_string(k) + " (" + fmtNum(t.f, 4) + " Hz), " + fmtNum(t.amp, 3) +
                     " m/s^2 that does not repeat from cycle to cycle (crank speed varying within or between trials?)";
    rep.unexplained.push_back(ue);
  }
  for (auto& [id, c] : scores) rep.candidates.push_back(c);
  for (const auto& id : ids)
    if (!scores.count(id)) {
      CandidateScore c;
      c.id = id;
      c.score = 0;
      c.parameters = {{"note", id == "base_vibration" ? "no significant non-harmonic tone" : "not applicable to this study"}};
      rep.candidates.push_back(c);
    }
  std::sort(rep.candidates.begin(), rep.candidates.end(), [](auto& a, auto& b) { return a.score > b.score; });
  rep.final_patch = finalStudy;
  rep.simulations = A.sims_;
  rep.notes.push_back("model-form floor from " + std::to_string(perts.size()) + " plausible variations of the uncertain parameters");
  for (const auto& b : belowFloor) rep.notes.push_back(b);
  rep.curves = buildCurves(A, Tg, nominal, shift0, finalSim, finalShift, A.rawResidual(nominal, shift0), rawAfter, rep);
  rep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rep;
}

namespace {

// 6 significant digits: the stored pictures stay small (nlohmann writes the shortest form that reads back).
double round6(double v) {
  if (!std::isfinite(v) || v == 0.0) return std::isfinite(v) ? v : 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}
json roundedArray(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(round6(x));
  return a;
}
std::vector<double> doublesOf(const json& j, const char* key) {
  std::vector<double> out;
  if (!j.is_object() || !j.contains(key) || !j[key].is_array()) return out;
  for (const auto& x : j[key]) out.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  return out;
}

}  // namespace

json LoopClosureCurves::toJson() const {
  json j;
  j["angle_deg"] = roundedArray(angle_deg);
  j["measured_mean_mps2"] = roundedArray(measured_mean_mps2);
  j["measured_spread_mps2"] = roundedArray(measured_spread_mps2);
  j["nominal_mps2"] = roundedArray(nominal_mps2);
  j["refitted_mps2"] = roundedArray(refitted_mps2);
  j["frequency_hz"] = roundedArray(frequency_hz);
  j["spectrum_before_mps2"] = roundedArray(spectrum_before_mps2);
  j["spectrum_after_mps2"] = roundedArray(spectrum_after_mps2);
  j["lines"] = json::array();
  for (const auto& l : lines) j["lines"].push_back({{"frequency_hz", round6(l.frequency_hz)}, {"label", l.label}, {"found", l.found}});
  return j;
}

LoopClosureCurves LoopClosureCurves::fromJson(const json& j) {
  LoopClosureCurves c;
  if (!j.is_object()) return c;
  c.angle_deg = doublesOf(j, "angle_deg");
  c.measured_mean_mps2 = doublesOf(j, "measured_mean_mps2");
  c.measured_spread_mps2 = doublesOf(j, "measured_spread_mps2");
  c.nominal_mps2 = doublesOf(j, "nominal_mps2");
  c.refitted_mps2 = doublesOf(j, "refitted_mps2");
  c.frequency_hz = doublesOf(j, "frequency_hz");
  c.spectrum_before_mps2 = doublesOf(j, "spectrum_before_mps2");
  c.spectrum_after_mps2 = doublesOf(j, "spectrum_after_mps2");
  if (j.contains("lines") && j["lines"].is_array())
    for (const auto& l : j["lines"]) {
      if (!l.is_object()) continue;
      MarkedLine m;
      m.frequency_hz = l.contains("frequency_hz") && l["frequency_hz"].is_number() ? l["frequency_hz"].get<double>() : 0.0;
      m.label = l.contains("label") && l["label"].is_string() ? l["label"].get<std::string>() : std::string();
      m.found = l.contains("found") && l["found"].is_boolean() && l["found"].get<bool>();
      c.lines.push_back(std::move(m));
    }
  return c;
}

json ExplainReport::toJson() const {
  json j;
  j["rms_before_mps2"] = rms_before_mps2;
  j["rms_after_mps2"] = rms_after_mps2;
  j["noise_floor_mps2"] = noise_floor_mps2;
  j["rms_after_over_noise_floor"] = noise_floor_mps2 > 0 ? rms_after_mps2 / noise_floor_mps2 : 0.0;
  j["cycle_averaged"] = {{"rms_before_mps2", cycle_rms_before_mps2}, {"rms_after_mps2", cycle_rms_after_mps2},
                         {"noise_floor_mps2", cycle_noise_floor_mps2}, {"model_form_floor_mps2", model_form_floor_mps2},
                         {"simulated_cycle_variation_mps2", cycle_variability_mps2},
                         {"chi2_before", chi2_before}, {"chi2_after", chi2_after}, {"elements", dof}};
  j["model_form_floor_mps2"] = model_form_floor_mps2;
  j["effects"] = json::array();
  for (const auto& e : effects) {
    json p = e.patch;
    j["effects"].push_back({{"id", e.id}, {"variant", e.variant}, {"parameters", p}, {"explained_fraction", e.explained_fraction},
                            {"delta_chi2", e.delta_chi2}, {"delta_bic", e.delta_bic}, {"p_value", e.p_value}, {"evidence", e.evidence}});
  }
  j["unexplained"] = json::array();
  for (const auto& u : unexplained)
    j["unexplained"].push_back({{"description", u.description}, {"frequency_hz", u.frequency_hz}, {"amplitude_mps2", u.amplitude_mps2}});
  j["candidates"] = json::array();
  for (const auto& c : candidates)
    j["candidates"].push_back({{"id", c.id}, {"variant", c.variant}, {"score", c.score}, {"delta_chi2", c.delta_chi2},
                               {"p_value", c.p_value}, {"significant", c.significant}, {"parameters", c.parameters}});
  j["features"] = features;
  j["simulations"] = simulations;
  j["wall_time_s"] = wall_time_s;
  j["notes"] = notes;
  j["curves"] = curves.toJson();
  return j;
}

std::string ExplainReport::summary() const {
  std::ostringstream os;
  os << std::setprecision(4);
  os << "Residual (measured - simulated sensor acceleration), all samples:\n"
     << "  before: " << rms_before_mps2 << " m/s^2 RMS (" << rms_before_mps2 / noise_floor_mps2 << " x noise floor)\n"
     << "  after:  " << rms_after_mps2 << " m/s^2 RMS (" << rms_after_mps2 / noise_floor_mps2 << " x noise floor)\n"
     << "  noise floor " << noise_floor_mps2 << " m/s^2 (trial-to-trial spread); cycle-averaged: " << cycle_rms_before_mps2
     << " -> " << cycle_rms_after_mps2 << " m/s^2, noise " << cycle_noise_floor_mps2 << ", model-form floor "
     << model_form_floor_mps2 << " m/s^2\n";
  if (effects.empty()) os << "No missing effect is significant: the residual is within what noise and model sensitivity explain.\n";
  for (const auto& e : effects) {
    os << "Effect: " << e.id << (e.variant.empty() ? "" : " (" + e.variant + ")") << ", explains "
       << 100 * e.explained_fraction << " % of the excess residual\n";
    for (auto it = e.patch.begin(); it != e.patch.end(); ++it)
      if (it.key().find("_sigma") == std::string::npos) {
        os << "    " << it.key() << " = " << it.value().dump();
        if (e.patch.contains(it.key() + "_sigma")) os << " +- " << e.patch[it.key() + "_sigma"].dump();
        os << "\n";
      }
    os << "    evidence: " << e.evidence << "\n";
  }
  for (const auto& u : unexplained) os << "Unexplained: " << u.description << "\n";
  for (const auto& n : notes)
    if (n.rfind("refused", 0) == 0 || n.rfind("phase-locked", 0) == 0) os << "Note: " << n << "\n";
  os << "Candidates (BIC gain, p-value):\n";
  for (const auto& c : candidates)
    os << "  " << std::left << std::setw(20) << c.id << std::setw(16) << c.variant << std::right << std::setw(12) << c.score
       << "  p=" << c.p_value << (c.significant ? "  *" : "") << "\n";
  os << simulations << " engine runs, " << wall_time_s << " s\n";
  return os.str();
}

}  // namespace jw::analysis
