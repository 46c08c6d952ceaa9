#include "core/sweep/sweep_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/rssp/rssp_closed_form.h"
#include "core/signal/accel_statistics.h"
#include "core/sim/driven_run.h"
#include "core/sim/result_channels.h"
#include "core/study/rssp_geometry.h"
#include "core/wear/wear_prediction.h"

namespace jw::sweep {

using json = nlohmann::json;

const std::vector<std::string>& outputNames() {
  static const std::vector<std::string> names{
      "accel_max_mps2", "accel_min_mps2", "accel_mean_abs_mps2", "accel_rms_mps2", "accel_msd_ideal_m2ps4",
      "contact_force_max_N", "contact_force_mean_N", "penetration_max_m", "free_flights", "max_impact_velocity_mps",
      "energy_residual_rel", "steps",
      "wear_max_depth_m", "wear_volume_m3", "wear_q1_max_depth_m", "wear_q2_max_depth_m", "wear_q3_max_depth_m",
      "wear_q4_max_depth_m", "wear_clearance_growth_m", "wear_cycles",
      "wall_time_s"};
  return names;
}

namespace {

void put(json& o, const std::string& k, double v) {
  if (std::isfinite(v)) o[k] = v;  // NaN/inf are left out: an empty cell
}

void statistics(const study::Study& st, const sim::RunResult& r, const results::SimulationResult& sr, json& out) {
  const sim::CrankCycle cycle = sim::lastCrankCycle(sr.channels);
  const std::vector<double> ideal = idealSliderAcceleration_mps2(st, cycle.angle_deg);
  const auto s = signal::computeCurveStatistics(cycle.accel_mps2, ideal.empty() ? nullptr : &ideal);
  put(out, "accel_max_mps2", s.max_mps2);
  put(out, "accel_min_mps2", s.min_mps2);
  put(out, "accel_mean_abs_mps2", s.mean_abs_mps2);
  put(out, "accel_rms_mps2", s.rms_mps2);
  put(out, "accel_msd_ideal_m2ps4", s.msd_from_ideal_m2ps4);
  if (!r.contact_force_N.empty()) {
    put(out, "contact_force_max_N", *std::max_element(r.contact_force_N.begin(), r.contact_force_N.end()));
    double sum = 0;
    for (double f : r.contact_force_N) sum += f;
    put(out, "contact_force_mean_N", sum / static_cast<double>(r.contact_force_N.size()));
  }
  if (!r.penetration_m.empty()) put(out, "penetration_max_m", *std::max_element(r.penetration_m.begin(), r.penetration_m.end()));
  out["free_flights"] = static_cast<double>(r.free_flights.size());
  double vmax = 0;
  for (const auto& f : r.free_flights) vmax = std::max(vmax, std::abs(f.impact_velocity_mps));
  out["max_impact_velocity_mps"] = vmax;
  put(out, "energy_residual_rel", r.energy.relativeResidual());
  out["steps"] = static_cast<double>(r.stats.steps);
}

}  // namespace

std::vector<double> idealSliderAcceleration_mps2(const study::Study& st, const std::vector<double>& angle_deg) {
  // The driver's mean speed (speed_rpm or speed_radps in the study).
  const double omega = st.model.driver ? st.model.driver->speed_radps : 0.0;
  if (!(std::abs(omega) > 0)) return {};
  // The run's own geometry (a sweep over a link length moves the curve with it).
  rssp::RsspGeometry g;
  try {
    g = study::readRsspGeometry(st.resolved);
  } catch (const study::StudyError&) {
    return {};  // no closed form for this mechanism: the MSD cell stays empty
  }
  std::vector<double> ideal;
  ideal.reserve(angle_deg.size());
  for (double deg : angle_deg) ideal.push_back(rssp::sliderKinematics(g, deg * std::numbers::pi / 180.0, omega).a_mps2);
  return ideal;
}

SweepOutcome executeSweepTask(const SweepTask& t, const std::function<bool()>& keepGoing,
                              const std::function<void(double)>& progress) {
  SweepOutcome o;
  o.run_index = t.run_index;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const study::Study st = study::buildStudy(t.study, std::nullopt);
    const double fs = t.run.sample_rate_hz.value_or(st.outputs.sample_rate_hz);
    sim::RunOptions opt;
    opt.cycles = t.run.cycles;
    opt.settling_cycles = t.run.settling_cycles;
    if (t.run.sample_rate_hz) opt.sample_rate_hz = t.run.sample_rate_hz;
    bool stopped = false;
    // A wear prediction takes longer than the short run before it: the run is the first 30 %.
    const double runShare = t.outputs.wear ? 0.3 : 1.0;
    auto report = [&](double f) {
      if (progress) progress(std::clamp(f, 0.0, 1.0));
    };
    opt.progress = [&](double f) {
      report(f * runShare);
      if (keepGoing && !keepGoing()) stopped = true;
      return !stopped;
    };
    const sim::RunResult r = sim::runStudy(st, opt);
    if (r.cancelled || stopped) {
      o.cancelled = true;
      o.error = "cancelled";
      return o;
    }
    results::SimulationResult sr = sim::toSimulationResult(r, fs);
    if (t.outputs.statistics) statistics(st, r, sr, o.outputs);
    if (t.outputs.wear) {
      const auto& w = *t.outputs.wear;
      wear::WearOptions wo;
      wo.hours = w.hours;
      wo.cycles = w.cycles;
      wo.jump_tolerance = w.jump_tolerance;
      wo.mesh_nodes = w.mesh_nodes;
      if (w.sample_rate_hz) wo.sample_rate_hz = *w.sample_rate_hz;
      wo.progress = [&](double f, const std::string&) {
        report(runShare + f * (1.0 - runShare));
        return !(keepGoing && !keepGoing());
      };
      const wear::WearResult wr = wear::predictWear(st, wo);
      if (wr.cancelled) {
        o.cancelled = true;
        o.error = "cancelled";
        return o;
      }
      put(o.outputs, "wear_max_depth_m", wr.max_depth_m);
      put(o.outputs, "wear_volume_m3", wr.worn_volume_m3);
      for (int q = 0; q < 4; ++q) put(o.outputs, "wear_q" + std::to_string(q + 1) + "_max_depth_m", wr.quadrant_max_depth_m[q]);
      if (!wr.history.empty()) put(o.outputs, "wear_clearance_growth_m", wr.history.back().clearance_growth_m);
      o.outputs["wear_cycles"] = static_cast<double>(wr.cycles);
      sr.wear_maps.push_back(wear::toWearMap(wr.mesh, w.map_rows, w.map_columns));
      sr.log += "\nwear: " + wr.log;
    }
    if (!t.outputs.series) sr.channels.clear();
    sr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.outputs["wall_time_s"] = sr.wall_time_s;
    o.result = std::move(sr);
    o.ok = true;
  } catch (const std::exception& e) {
    o.ok = false;
    o.error = e.what();
  } catch (...) {
    o.ok = false;
    o.error = "unknown error";
  }
  return o;
}

namespace {

json::binary_t packDoubles(const std::vector<double>& v) {
  json::binary_t b(std::vector<std::uint8_t>(v.size() * sizeof(double)));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}

std::vector<double> unpackDoubles(const json& j) {
  const auto& b = j.get_binary();
  std::vector<double> v(b.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), b.data(), v.size() * sizeof(double));
  return v;
}

}  // namespace

std::vector<std::uint8_t> encodeTask(const SweepTask& t) {
  return json::to_cbor(json{{"run_index", t.run_index}, {"attempt", t.attempt}, {"study", t.study},
                            {"outputs", outputsToJson(t.outputs)}, {"run", runSettingsToJson(t.run)}});
}

SweepTask decodeTask(const std::vector<std::uint8_t>& bytes) {
  const json j = json::from_cbor(bytes);
  SweepTask t;
  t.run_index = j.at("run_index").get<int>();
  t.attempt = j.at("attempt").get<int>();
  t.study = j.at("study");
  t.outputs = outputsFromJson(j.at("outputs"));
  t.run = runSettingsFromJson(j.at("run"));
  return t;
}

std::vector<std::uint8_t> encodeOutcome(const SweepOutcome& o) {
  json ch = json::array();
  for (const auto& c : o.result.channels)
    ch.push_back({{"name", c.name}, {"unit", c.unit}, {"fs", c.sample_rate_hz}, {"t0", c.start_time_s}, {"v", packDoubles(c.values)}});
  json wm = json::array();
  for (const auto& w : o.result.wear_maps)
    wm.push_back({{"name", w.name}, {"surface", w.surface}, {"rows", w.rows}, {"cols", w.columns}, {"d", packDoubles(w.depth_m)}});
  return json::to_cbor(json{{"run_index", o.run_index}, {"ok", o.ok}, {"cancelled", o.cancelled}, {"error", o.error},
                            {"outputs", o.outputs}, {"worker", o.worker}, {"wall", o.result.wall_time_s},
                            {"log", o.result.log}, {"channels", ch}, {"wear_maps", wm}});
}

SweepOutcome decodeOutcome(const std::vector<std::uint8_t>& bytes) {
  const json j = json::from_cbor(bytes);
  SweepOutcome o;
  o.run_index = j.at("run_index").get<int>();
  o.ok = j.at("ok").get<bool>();
  o.cancelled = j.at("cancelled").get<bool>();
  o.error = j.at("error").get<std::string>();
  o.outputs = j.at("outputs");
  o.worker = j.at("worker").get<std::string>();
  o.result.wall_time_s = j.at("wall").get<double>();
  o.result.log = j.at("log").get<std::string>();
  for (const auto& c : j.at("channels"))
    o.result.channels.push_back({c.at("name").get<std::string>(), c.at("unit").get<std::string>(), c.at("fs").get<double>(),
                                 c.at("t0").get<double>(), unpackDoubles(c.at("v"))});
  for (const auto& w : j.at("wear_maps"))
    o.result.wear_maps.push_back({w.at("name").get<std::string>(), w.at("surface").get<std::string>(), w.at("rows").get<int>(),
                                  w.at("cols").get<int>(), unpackDoubles(w.at("d"))});
  return o;
}

}  // namespace jw::sweep
