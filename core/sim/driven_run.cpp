#include "core/sim/driven_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

namespace jw::sim {

mb::State consistentInitialState(const study::Study& st, const mb::System& sys) {
  mb::Model idealModel = st.model;
  for (auto& cj : idealModel.clearance_joints) cj.ideal = true;
  mb::System ideal(idealModel);
  mb::State y = ideal.assemblyState();
  ideal.project(y, 1e-14);
  if (y.size() != static_cast<size_t>(sys.stateSize())) throw std::logic_error("state layouts differ");
  if (sys.hasResonantSensor()) {
    // Start the sensor at rest on its input, so it adds no start-up transient of its own.
    mb::State dydt(y.size());
    sys.evaluate(y, dydt, 0.0, nullptr);
    y[sys.sensorOffset()] = sys.sensorInput_mps2(y, dydt, 0.0);
  }
  return y;
}

PeriodicityError periodicityError(const mb::System& sys, const mb::State& a, const mb::State& b) {
  // Compared: where every joint point (and each body's centre of mass) is and how
  // fast it moves. Not the raw orientations: a rod between two ball joints spins
  // freely about its own axis, an idle motion that drifts from cycle to cycle
  // without moving any joint point, so it would make no steady state periodic.
  const mb::Model& m = sys.model();
  PeriodicityError e;
  auto compare = [&](int body, const math::Vec3& p_W_assembly) {
    if (body < 0) return;
    const mb::Body& bd = m.bodies[body];
    const math::Vec3 s_B = bd.R_WB.transpose() * (p_W_assembly - bd.p_WBo_W);
    math::Vec3 p[2], v[2];
    const mb::State* ys[2] = {&a, &b};
    for (int k = 0; k < 2; ++k) {
      const double* q = &(*ys[k])[sys.qOffset(body)];
      const double* u = &(*ys[k])[sys.uOffset(body)];
      const math::Mat3 R = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
      p[k] = math::Vec3(q[0], q[1], q[2]) + R * s_B;
      v[k] = math::Vec3(u[0], u[1], u[2]) + R * math::Vec3(u[3], u[4], u[5]).cross(s_B);
    }
    e.position_m = std::max(e.position_m, (p[0] - p[1]).norm());
    e.velocity_mps = std::max(e.velocity_mps, (v[0] - v[1]).norm());
  };
  for (int k = 0; k < sys.bodyCount(); ++k) compare(k, m.bodies[k].p_WBo_W);
  for (const mb::Joint& j : m.joints) {
    compare(j.body_i, j.p_joint_W);
    compare(j.body_j, j.p_joint_W);
  }
  for (const mb::ClearanceJoint& c : m.clearance_joints) {
    compare(c.ball_body, c.p_centre_W);
    compare(c.socket_body, c.p_centre_W);
  }
  return e;
}

namespace {

// The driver phase of y shifted by whole turns to the one nearest the phase a
// cold run has at time t (outputs wrap it; harmonic laws see the same angle).
void alignPhase(const study::Study& st, const mb::System& sys, mb::State& y, double t) {
  const double expected = st.model.driver->initial_angle_rad + st.model.driver->speed_radps * t;
  const double turn = 2.0 * std::numbers::pi;
  y[sys.phaseOffset()] += turn * std::round((expected - y[sys.phaseOffset()]) / turn);
}

}  // namespace

RunResult runStudy(const study::Study& st, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const bool driven = st.model.driver.has_value();
  const double fs = opt.sample_rate_hz.value_or(st.outputs.sample_rate_hz);
  double tSettle = 0.0, tEnd = 0.0, period = 0.0;
  if (driven) {
    period = 2.0 * std::numbers::pi / std::abs(st.model.driver->speed_radps);
    const int settling = opt.settling_cycles.value_or(st.run.settling_cycles);
    const int cycles = opt.cycles.value_or(st.run.cycles);
    if (cycles < 1) throw std::invalid_argument("cycles must be at least 1");
    tSettle = settling * period;
    tEnd = tSettle + cycles * period;
  } else {
    tEnd = opt.duration_s.value_or(st.run.duration_s);
    if (!(tEnd > 0.0)) throw std::invalid_argument("a free run needs a positive duration");
  }
  auto progress = [&](double t) { return !opt.progress || opt.progress(t / tEnd); };

  RunResult res;
  // The System carries discrete contact state (impact velocities): a fresh one for a cold start after a failed warm one.
  std::unique_ptr<mb::System> sysp;
  std::unique_ptr<mb::Integrator> integp;
  auto newSystem = [&] {
    sysp = std::make_unique<mb::System>(st.model);
    sysp->setContactPointRadiusFactor(opt.contact_radius_factor);
  };
  mb::State y;
  double t = 0.0;
  double T0 = 0.0, V0 = 0.0, U0 = 0.0;
  bool ok = true;

  if (driven && opt.warm_start) {
    // The check cycles end at tSettle (starting at t >= 0, so time-dependent laws see the times of a cold run).
    const int checks = std::max(1, opt.warm_check_cycles);
    const double tStart = std::max(0.0, tSettle - checks * period);
    try {
      newSystem();
      mb::System& sys = *sysp;
      const SteadyState& w = *opt.warm_start;
      if (w.y.size() != static_cast<size_t>(sys.stateSize()))
        throw std::invalid_argument("the stored state does not fit this model's layout");
      if (w.impact_velocity_mps.size() != static_cast<size_t>(sys.clearanceCount()))
        throw std::invalid_argument("the stored state has another number of clearance joints");
      for (double v : w.y)
        if (!std::isfinite(v)) throw std::invalid_argument("the stored state is not finite");
      y = w.y;
      alignPhase(st, sys, y, tStart);
      for (int k = 0; k < mb::kWorkCount; ++k) y[sys.workOffset() + k] = 0.0;  // energies count from here
      for (int k = 0; k < sys.clearanceCount(); ++k) sys.setImpactVelocity(k, w.impact_velocity_mps[k]);
      // A nearby run's state is near, not on, this model's constraint manifold.
      sys.project(y, 0.1 * st.run.integrator.projection_tolerance);
      const double drift = sys.positionErrors(y).lpNorm<Eigen::Infinity>();
      if (!(drift <= st.run.integrator.projection_tolerance))
        throw std::invalid_argument("the stored state does not assemble on this model (constraint error " +
                                    std::to_string(drift) + ")");
      T0 = sys.kineticEnergy_J(y);
      V0 = sys.potentialEnergy_J(y);
      U0 = sys.contactElasticEnergy_J(y);
      integp = std::make_unique<mb::Integrator>(sys, st.run.integrator);
      integp->initialiseContactStates(y);
      t = tStart;
      mb::State y0 = y;
      PeriodicityError e;
      for (int c = 0; c < checks && ok; ++c) {  // the last check cycle decides
        y0 = y;
        ok = integp->integrate(y, t, tStart + (c + 1) * period, {}, {}, progress);
      }
      if (ok) {
        e = periodicityError(sys, y0, y);
        if (!(e.position_m <= opt.warm_settle_position_m && e.velocity_mps <= opt.warm_settle_velocity_mps)) {
          std::ostringstream why;
          why << "did not settle in the check cycle (position " << e.position_m << " m, velocity " << e.velocity_mps
              << " m/s from periodic)";
          throw std::invalid_argument(why.str());
        }
        res.warm_started = true;
        std::ostringstream note;
        note << "warm start settled (position " << e.position_m << " m, velocity " << e.velocity_mps
             << " m/s from periodic over the check cycle)";
        res.warm_start_note = note.str();
      }
    } catch (const std::exception& ex) {
      res.warm_start_note = std::string("warm start fell back to a cold start: ") + ex.what();
      res.warm_started = false;
    }
  }

  if (res.warm_started) tEnd = t + (tEnd - tSettle);  // the recorded cycles, even when the check cycles end later
  if (!res.warm_started && ok) {  // (not after a cancel during the check cycle)
    newSystem();
    y = consistentInitialState(st, *sysp);
    integp = std::make_unique<mb::Integrator>(*sysp, st.run.integrator);
    integp->initialiseContactStates(y);
    T0 = sysp->kineticEnergy_J(y);
    V0 = sysp->potentialEnergy_J(y);
    U0 = sysp->contactElasticEnergy_J(y);
    t = 0.0;
    if (tSettle > 0.0) ok = integp->integrate(y, t, tSettle, {}, {}, progress);
  }
  mb::System& sys = *sysp;
  mb::Integrator& integ = *integp;

  const int slider = st.outputs.slider_body;
  const math::Vec3 axis = st.outputs.slider_axis_W;

  std::vector<mb::ContactSample> contacts;
  mb::State dydt(y.size());
  size_t eventsSeen = 0;
  auto record = [&](double t, const mb::State& ys) {
    sys.evaluate(ys, dydt, t, &contacts);
    res.time_s.push_back(t);
    res.crank_angle_deg.push_back(
        driven ? std::fmod(std::fmod(ys[sys.phaseOffset()] * 180.0 / std::numbers::pi, 360.0) + 360.0, 360.0) : 0.0);
    if (slider >= 0) {
      const double* q = &ys[sys.qOffset(slider)];
      const double* u = &ys[sys.uOffset(slider)];
      res.slider_x_m.push_back(axis.dot(math::Vec3(q[0], q[1], q[2])));
      res.slider_v_mps.push_back(axis.dot(math::Vec3(u[0], u[1], u[2])));
      const double* a = &dydt[sys.uOffset(slider)];
      res.slider_a_mps2.push_back(axis.dot(math::Vec3(a[0], a[1], a[2])));
    }
    if (st.model.sensor) res.sensor_a_mps2.push_back(sys.sensorSignal_mps2(ys, dydt, t));
    if (sys.guideCount() > 0) res.guide_friction_N.push_back(sys.guideFrictionForce_N(0));
    const mb::ContactSample* c = contacts.empty() ? nullptr : &contacts[0];
    res.contact_force_N.push_back(c ? c->normal_force_N : 0.0);
    res.penetration_m.push_back(c ? c->penetration_m : 0.0);
    res.friction_force_N.push_back(c ? c->friction_force_W_N.norm() : 0.0);
    res.e_x_m.push_back(c ? c->e_W_m.x() : 0.0);
    res.e_y_m.push_back(c ? c->e_W_m.y() : 0.0);
    res.e_z_m.push_back(c ? c->e_W_m.z() : 0.0);
    bool onset = false;
    for (; eventsSeen < integ.events().size(); ++eventsSeen) onset = onset || integ.events()[eventsSeen].onset;
    res.contact_state.push_back(!c ? 2 : (onset ? 1 : (c->in_contact ? 2 : 0)));
    if (opt.sample) opt.sample(res);
  };

  if (ok) {
    if (driven) {
      res.steady_state.y = y;
      res.steady_state.time_s = t;
      res.steady_state.crank_angle_rad = y[sys.phaseOffset()];
      for (int k = 0; k < sys.clearanceCount(); ++k) res.steady_state.impact_velocity_mps.push_back(sys.impactVelocity(k));
    }
    eventsSeen = integ.events().size();
    const double t0 = t;
    const long n = driven ? std::lround((tEnd - t0) * fs) : std::lround(tEnd * fs) + 1;
    std::vector<double> samples;
    samples.reserve(n);
    for (auto* v : {&res.time_s, &res.crank_angle_deg, &res.slider_x_m, &res.slider_v_mps, &res.slider_a_mps2,
                    &res.contact_force_N, &res.penetration_m, &res.friction_force_N, &res.e_x_m, &res.e_y_m, &res.e_z_m})
      v->reserve(n + 1);
    res.contact_state.reserve(n + 1);
    for (long k = 1; k < n; ++k) samples.push_back(t0 + k / fs);
    const mb::IntegrationStats before = integ.stats();
    const auto rec0 = std::chrono::steady_clock::now();
    record(t0, y);
    ok = integ.integrate(y, t, driven ? samples.back() : tEnd, samples, record, progress);
    res.recorded_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - rec0).count();
    res.recorded_stats = integ.stats();
    mb::IntegrationStats& rs = res.recorded_stats;
    rs.steps -= before.steps;
    rs.rejected_steps -= before.rejected_steps;
    rs.rhs_evaluations -= before.rhs_evaluations;
    rs.contact_onsets -= before.contact_onsets;
    rs.contact_separations -= before.contact_separations;
    rs.projections -= before.projections;
  }
  res.cancelled = !ok;
  res.stats = integ.stats();
  res.events = integ.events();
  res.max_position_drift = res.stats.max_position_drift;

  // Free-flight intervals from the event list.
  double lostAt = -1.0;
  for (const auto& ev : res.events) {
    if (!ev.onset) lostAt = ev.time_s;
    else if (lostAt >= 0.0) {
      res.free_flights.push_back({lostAt, ev.time_s, ev.normal_velocity_mps});
      lostAt = -1.0;
    }
  }

  EnergyBalance& E = res.energy;
  E.kinetic_start_J = T0;
  E.potential_start_J = V0;
  E.kinetic_end_J = sys.kineticEnergy_J(y);
  E.potential_end_J = sys.potentialEnergy_J(y);
  const double* W = &y[sys.workOffset()];
  E.work_driver_J = W[mb::kWorkDriver];
  E.work_elastic_J = W[mb::kWorkElastic];
  E.work_damping_J = W[mb::kWorkDamping];
  E.work_friction_J = W[mb::kWorkFriction];
  E.work_applied_J = W[mb::kWorkApplied];
  // The elastic energy still stored in the contact at the end is part of the balance.
  const double storedElastic = sys.contactElasticEnergy_J(y);
  E.residual_J = (E.kinetic_end_J + E.potential_end_J + storedElastic) - (T0 + V0 + U0) -
                 (E.work_driver_J + E.work_damping_J + E.work_friction_J + E.work_applied_J);
  E.scale_J = std::max({std::abs(T0), std::abs(E.kinetic_end_J), std::abs(E.work_driver_J), std::abs(E.work_friction_J),
                        std::abs(E.potential_end_J - V0), 1e-30});
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::ostringstream log;
  log << "steps " << res.stats.steps << ", rejected " << res.stats.rejected_steps << ", rhs evaluations "
      << res.stats.rhs_evaluations << ", contact onsets " << res.stats.contact_onsets << ", separations "
      << res.stats.contact_separations << ", projections " << res.stats.projections << ", max constraint drift "
      << res.stats.max_position_drift << ", energy residual " << E.residual_J << " J (" << E.relativeResidual()
      << " of " << E.scale_J << " J), wall " << res.wall_time_s << " s";
  res.log = log.str();
  return res;
}

}  // namespace jw::sim
