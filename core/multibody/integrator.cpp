#include "core/multibody/integrator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>

namespace jw::mb {

namespace odeint = boost::numeric::odeint;

namespace {

// err_i / (atol_i + rtol * w_i |x_i|), maximum norm; the odeint ErrorChecker concept.
class WeightedErrorChecker {
 public:
  using value_type = double;
  using algebra_type = odeint::range_algebra;
  using operations_type = odeint::default_operations;

  WeightedErrorChecker() = default;
  WeightedErrorChecker(const std::vector<double>* atol, const std::vector<double>* w, double rtol)
      : atol_(atol), w_(w), rtol_(rtol) {}

  template <class State, class Deriv, class Err, class Time>
  double error(algebra_type&, const State& x_old, const Deriv&, Err& x_err, Time) const {
    double e = 0.0;
    for (size_t i = 0; i < x_err.size(); ++i)
      e = std::max(e, std::abs(x_err[i]) / ((*atol_)[i] + rtol_ * (*w_)[i] * std::abs(x_old[i])));
    return e;
  }

 private:
  const std::vector<double>* atol_ = nullptr;
  const std::vector<double>* w_ = nullptr;
  double rtol_ = 1e-6;
};

using Dopri5 = odeint::runge_kutta_dopri5<State>;
using Controlled = odeint::controlled_runge_kutta<Dopri5, WeightedErrorChecker, odeint::default_step_adjuster<double, double>,
                                                  odeint::initially_resizer, odeint::explicit_error_stepper_fsal_tag>;

}  // namespace

Integrator::Integrator(const System& system, const IntegratorSettings& settings)
    : sys_(system), set_(settings), dt_(settings.initial_step_s) {
  if (!(set_.relative_tolerance > 0.0 && set_.relative_tolerance < 1.0))
    throw std::invalid_argument("solver relative_tolerance must be in (0, 1)");
  if (!(set_.max_step_s > 0.0)) throw std::invalid_argument("solver max_step_s must be positive");
  const int n = system.stateSize();
  const double rtol = set_.relative_tolerance;
  atol_.assign(n, 0.0);
  rtolWeight_.assign(n, 1.0);
  const double L = set_.length_scale_m, V = set_.velocity_scale_mps;
  // Angles are weighted by a lever of 0.1 m, the size of a mechanism link.
  constexpr double lever = 0.1;
  for (int b = 0; b < system.bodyCount(); ++b) {
    for (int k = 0; k < 3; ++k) {
      atol_[system.qOffset(b) + k] = rtol * L;
      rtolWeight_[system.qOffset(b) + k] = 0.0;  // absolute positions: origin-dependent, no relative part
    }
    for (int k = 3; k < 7; ++k) {
      atol_[system.qOffset(b) + k] = rtol * L / lever;
      rtolWeight_[system.qOffset(b) + k] = 0.0;
    }
    for (int k = 0; k < 3; ++k) atol_[system.uOffset(b) + k] = rtol * V;
    for (int k = 3; k < 6; ++k) atol_[system.uOffset(b) + k] = rtol * V / lever;
  }
  if (system.hasDriver()) {
    atol_[system.phaseOffset()] = rtol * L / lever;
    rtolWeight_[system.phaseOffset()] = 0.0;
  }
  for (int w = 0; w < kWorkCount; ++w) atol_[system.workOffset() + w] = 1e300;  // passive quadratures
  if (system.hasResonantSensor()) {
    // The sensor signal in m/s^2 and its rate: resolved to rtol * 0.01 m/s^2 (a few ug).
    const double wn = 2.0 * 3.141592653589793 * system.model().sensor->natural_frequency_hz;
    atol_[system.sensorOffset()] = rtol * 1e-2;
    atol_[system.sensorOffset() + 1] = rtol * 1e-2 * wn;
  }
}

void Integrator::initialiseContactStates(const State& y) {
  inContact_.assign(sys_.clearanceCount(), false);
  for (int k = 0; k < sys_.clearanceCount(); ++k) inContact_[k] = sys_.penetration_m(y, k) > 0.0;
}

bool Integrator::integrate(State& y, double& t, double tEnd, const std::vector<double>& sampleTimes,
                           const SampleFn& onSample, const ProgressFn& onProgress) {
  if (static_cast<int>(inContact_.size()) != sys_.clearanceCount()) initialiseContactStates(y);
  if (!energyStartSet_) {
    timeStart_ = t;
    kineticStart_ = sys_.kineticEnergy_J(y);
    potentialStart_ = sys_.potentialEnergy_J(y);
    energyStart_ = kineticStart_ + potentialStart_ + sys_.contactElasticEnergy_J(y);
    energyStartSet_ = true;
  }
  long& nEval = stats_.rhs_evaluations;
  auto rhs = [&](const State& x, State& dxdt, double tt) {
    ++nEval;
    sys_(x, dxdt, tt);
  };
  Controlled stepper(WeightedErrorChecker(&atol_, &rtolWeight_, set_.relative_tolerance),
                     odeint::default_step_adjuster<double, double>(set_.max_step_s));
  State dydt(y.size()), ynew(y.size()), dydtnew(y.size()), ytmp(y.size());
  rhs(y, dydt, t);
  auto nextSample = std::upper_bound(sampleTimes.begin(), sampleTimes.end(), t);
  const int nc = sys_.clearanceCount();
  std::vector<double> gOld(nc);
  for (int k = 0; k < nc; ++k) gOld[k] = sys_.penetration_m(y, k);

  long stepsSinceProgress = 0;
  while (t < tEnd) {
    if (stats_.steps + stats_.rejected_steps > set_.max_steps)
      throw std::runtime_error("integration stopped: more than " + std::to_string(set_.max_steps) +
                               " steps at t = " + std::to_string(t) + " s");
    double dt = std::min({dt_, tEnd - t, set_.max_step_s});
    const bool clipped = dt < dt_;
    const double tOld = t;
    double tNew = t;
    if (stepper.try_step(rhs, y, dydt, tNew, ynew, dydtnew, dt) != odeint::success) {
      ++stats_.rejected_steps;
      dt_ = dt;
      if (dt_ < set_.min_step_s)
        throw std::runtime_error("diverged or too stiff at t = " + std::to_string(t) + " s: the step size fell below " +
                                 std::to_string(set_.min_step_s) +
                                 " s (the contact is too stiff for the explicit integrator at this tolerance: soften "
                                 "the contact, loosen the tolerance or raise the impact-velocity floor)");
      continue;
    }
    ++stats_.steps;
    const double hTaken = tNew - tOld;
    stats_.min_step_s = stats_.steps == 1 ? hTaken : std::min(stats_.min_step_s, hTaken);
    stats_.max_step_s = std::max(stats_.max_step_s, hTaken);
    if (!clipped || dt > dt_) dt_ = dt;  // keep the controller's proposal unless we clipped the step ourselves
    for (double v : ynew)
      if (!std::isfinite(v))
        throw std::runtime_error("the state became non-finite at t = " + std::to_string(tNew) + " s (diverged)");

    const Dopri5& rk = stepper.stepper();
    auto dense = [&](double tq, State& out) { rk.calc_state(tq, out, y, dydt, tOld, ynew, dydtnew, tNew); };

    // Event search: the earliest change of contact state in this step, on a few
    // interior points too so that a brief contact inside a step is not missed.
    double tEvent = tNew;
    int kEvent = -1;
    constexpr int kProbe = 4;
    for (int k = 0; k < nc; ++k) {
      double ta = tOld, ga = gOld[k];
      for (int s = 1; s <= kProbe; ++s) {
        const double tb = s == kProbe ? tNew : tOld + (tNew - tOld) * s / kProbe;
        if (tb > tEvent) break;
        double gb;
        if (s == kProbe) {
          gb = sys_.penetration_m(ynew, k);
        } else {
          dense(tb, ytmp);
          gb = sys_.penetration_m(ytmp, k);
        }
        if ((gb > 0.0) != inContact_[k]) {
          auto g = [&](double tq) {
            dense(tq, ytmp);
            return sys_.penetration_m(ytmp, k);
          };
          double root = tb;
          if ((ga > 0.0) == inContact_[k] && ga != 0.0) {
            boost::uintmax_t iters = 60;
            const double tolT = set_.event_time_tolerance_s;
            auto r = boost::math::tools::toms748_solve(
                g, ta, tb, ga, gb, [tolT](double a, double b) { return std::abs(b - a) <= tolT; }, iters);
            root = r.second;  // the end of the bracket on the new side
            if ((g(root) > 0.0) == inContact_[k]) root = tb;
          }
          if (root < tEvent) {
            tEvent = root;
            kEvent = k;
          }
          break;
        }
        ta = tb;
        ga = gb;
      }
    }

    const double tAccept = kEvent >= 0 ? tEvent : tNew;
    while (nextSample != sampleTimes.end() && *nextSample <= tAccept) {
      if (*nextSample >= tNew && kEvent < 0) {
        onSample(*nextSample, ynew);
      } else {
        dense(*nextSample, ytmp);
        onSample(*nextSample, ytmp);
      }
      ++nextSample;
    }

    if (kEvent >= 0) {
      dense(tEvent, ytmp);
      y = ytmp;
      t = tEvent;
      const double rate = sys_.penetrationRate_mps(y, kEvent);
      inContact_[kEvent] = !inContact_[kEvent];
      if (inContact_[kEvent]) {
        ++stats_.contact_onsets;
        sys_.setImpactVelocity(kEvent, sys_.contactLaw(kEvent).impactVelocity_mps(rate));
      } else {
        ++stats_.contact_separations;
      }
      events_.push_back({t, kEvent, inContact_[kEvent], rate});
      const double span = t - timeStart_;
      if (events_.size() > 1000 && events_.size() > set_.max_event_rate_per_s * span)
        throw std::runtime_error("stopped at t = " + std::to_string(t) + " s: " + std::to_string(events_.size()) +
                                 " contact events in " + std::to_string(span) +
                                 " s (the ball chatters faster than the model can resolve: the clearance is too small "
                                 "for the contact stiffness and speed)");
      rhs(y, dydt, t);  // restart: the stepper's FSAL derivative belongs to the cut step
    } else {
      y.swap(ynew);
      dydt.swap(dydtnew);
      t = tNew;
    }

    const double drift = sys_.positionDrift(y);
    stats_.max_position_drift = std::max(stats_.max_position_drift, drift);
    if (drift > set_.projection_tolerance) {
      stats_.max_velocity_drift = std::max(stats_.max_velocity_drift, sys_.velocityErrors(y).lpNorm<Eigen::Infinity>());
      sys_.project(y, 0.1 * set_.projection_tolerance);
      ++stats_.projections;
      rhs(y, dydt, t);
    }
    for (int k = 0; k < nc; ++k) {
      gOld[k] = sys_.penetration_m(y, k);
      const double limit = set_.max_penetration_fraction * sys_.contactLaw(k).ballRadius_m();
      if (gOld[k] > limit)
        throw std::runtime_error("diverged at t = " + std::to_string(t) + " s: the penetration of clearance joint " +
                                 std::to_string(k) + " reached " + std::to_string(gOld[k]) + " m, over " +
                                 std::to_string(set_.max_penetration_fraction * 100) +
                                 " % of the ball radius (the contact is far too soft for the loads, or unstable)");
    }

    if (++stepsSinceProgress >= 200) {
      stepsSinceProgress = 0;
      checkDivergence(y, t);
      if (onProgress && !onProgress(t)) return false;
    }
  }
  return true;
}

void Integrator::checkDivergence(const State& y, double t) const {
  // Energy balance: (T + V + U) - (T + V + U)_start must equal the work of the
  // driver, damping, friction and applied loads.
  const double* W = &y[sys_.workOffset()];
  const double E = sys_.kineticEnergy_J(y) + sys_.potentialEnergy_J(y) + sys_.contactElasticEnergy_J(y);
  const double work = W[kWorkDriver] + W[kWorkDamping] + W[kWorkFriction] + W[kWorkGuideFriction] + W[kWorkApplied];
  const double err = std::abs(E - energyStart_ - work);
  // The scale leaves out the absolute potential energy, which depends on where the origin is.
  const double scale = std::max({sys_.kineticEnergy_J(y), kineticStart_, std::abs(sys_.potentialEnergy_J(y) - potentialStart_),
                                 std::abs(W[kWorkDriver]), std::abs(W[kWorkFriction]), std::abs(W[kWorkDamping]),
                                 std::abs(W[kWorkApplied]), 1e-9});
  if (err > set_.max_energy_error_fraction * scale)
    throw std::runtime_error("diverged at t = " + std::to_string(t) + " s: the energy balance is off by " +
                             std::to_string(err) + " J of " + std::to_string(scale) + " J (the integration is unstable)");
}

}  // namespace jw::mb
