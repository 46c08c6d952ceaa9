#include "core/sim/driven_run.h"

#include <chrono>
#include <cmath>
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

RunResult runStudy(const study::Study& st, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  mb::System sys(st.model);
  sys.setContactPointRadiusFactor(opt.contact_radius_factor);
  mb::State y = consistentInitialState(st, sys);
  mb::Integrator integ(sys, st.run.integrator);
  integ.initialiseContactStates(y);

  const bool driven = st.model.driver.has_value();
  const double fs = opt.sample_rate_hz.value_or(st.outputs.sample_rate_hz);
  double tSettle = 0.0, tEnd = 0.0;
  if (driven) {
    const double period = 2.0 * std::numbers::pi / std::abs(st.model.driver->speed_radps);
    const int settling = opt.settling_cycles.value_or(st.run.settling_cycles);
    const int cycles = opt.cycles.value_or(st.run.cycles);
    if (cycles < 1) throw std::invalid_argument("cycles must be at least 1");
    tSettle = settling * period;
    tEnd = tSettle + cycles * period;
  } else {
    tEnd = opt.duration_s.value_or(st.run.duration_s);
    if (!(tEnd > 0.0)) throw std::invalid_argument("a free run needs a positive duration");
  }
  const int slider = st.outputs.slider_body;
  const math::Vec3 axis = st.outputs.slider_axis_W;

  RunResult res;
  const double T0 = sys.kineticEnergy_J(y), V0 = sys.potentialEnergy_J(y), U0 = sys.contactElasticEnergy_J(y);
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

  auto progress = [&](double t) { return !opt.progress || opt.progress(t / tEnd); };
  double t = 0.0;
  bool ok = true;
  if (tSettle > 0.0) ok = integ.integrate(y, t, tSettle, {}, {}, progress);
  if (ok) {
    eventsSeen = integ.events().size();
    const double t0 = t;
    const long n = driven ? std::lround((tEnd - t0) * fs) : std::lround(tEnd * fs) + 1;
    std::vector<double> samples;
    samples.reserve(n);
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
