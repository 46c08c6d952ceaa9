#include "core/analysis/synthetic_rig.h"

#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "core/sim/driven_run.h"
#include "core/study/study.h"

namespace jw::analysis {

using nlohmann::json;

std::vector<SyntheticTrialFile> makeSyntheticRig(const json& studyDoc, const SyntheticRigOptions& o) {
  const study::Study st0 = study::buildStudy(studyDoc, o.scheme);
  json base = st0.resolved;
  base.erase("schemes");
  base.merge_patch(o.effects);
  if (o.sample_rate_hz > 0) base["outputs"]["sample_rate_hz"] = o.sample_rate_hz;
  const double fsOut = o.sample_rate_hz > 0 ? o.sample_rate_hz : st0.outputs.sample_rate_hz;
  const double rpm = st0.model.driver ? std::abs(st0.model.driver->speed_radps) * 60.0 / (2.0 * M_PI) : 0.0;
  std::vector<SyntheticTrialFile> out;
  sim::RunResult shared;
  bool haveShared = false;
  const bool perTrial = o.random_base_phase && base.contains("base_motion");
  for (int k = 0; k < o.trials; ++k) {
    std::mt19937_64 rng(o.seed + 7919u * static_cast<unsigned>(k));
    sim::RunResult res;
    if (perTrial || !haveShared) {
      json s = base;
      if (perTrial) s["base_motion"]["phase_deg"] = std::uniform_real_distribution<double>(0.0, 360.0)(rng);
      const study::Study st = study::buildStudy(s, std::nullopt);
      sim::RunOptions ro;
      ro.cycles = o.cycles;
      res = sim::runStudy(st, ro);
      if (!perTrial) shared = res, haveShared = true;
    } else {
      res = shared;
    }
    const auto& sig = res.sensor_a_mps2.empty() ? res.slider_a_mps2 : res.sensor_a_mps2;
    std::normal_distribution<double> noise(0.0, o.noise_mps2);
    std::ostringstream os;
    os << "# rig: SYNTHETIC-RSSP (synthetic data from the JointWear engine, not a rig measurement)\n"
       << "# scheme: " << o.scheme << "\n"
       << "# crank_speed_rpm: " << rpm << "\n"
       << "# sample_rate_hz: " << fsOut << "\n"
       << "# sensor: synthetic accelerometer, axis x along the guide, white noise " << o.noise_mps2 << " m/s^2\n"
       << "# trial: " << (k + 1) << "\n"
       << "# notes: " << o.label << "; engine simulation with effects " << o.effects.dump() << ", noise seed " << (o.seed + k)
       << "\n";
    const bool angleCol = o.angle_column && !o.pulse_column;
    os << "time_s," << (angleCol ? "crank_angle_deg," : "") << (o.pulse_column ? "tach[V]," : "") << "accel_x[m/s^2],disp_x[m]\n";
    os << std::setprecision(10);
    const double t0 = res.time_s.empty() ? 0.0 : res.time_s.front();
    // one sample per output interval: drop the final sample that duplicates the next cycle's first
    const std::size_t n = res.time_s.size() > 1 ? res.time_s.size() - 1 : res.time_s.size();
    std::size_t i0 = 0;
    if (o.start_angle_deg > 0 && n > 0) {
      double un = res.crank_angle_deg[0];  // unwrapped from the first sample
      const double a0 = un;
      while (i0 + 1 < n && un - a0 < o.start_angle_deg) {
        ++i0;
        un += std::remainder(res.crank_angle_deg[i0] - res.crank_angle_deg[i0 - 1], 360.0);
      }
    }
    for (std::size_t i = i0; i < n; ++i) {
      const double t = res.time_s[i] - t0;
      double a = sig[i] + noise(rng);
      if (o.extra) a += o.extra(k, t);
      os << t + o.time_offset_s << ',';
      if (angleCol) os << res.crank_angle_deg[i] << ',';
      if (o.pulse_column) os << (std::fmod(std::fmod(res.crank_angle_deg[i], 360.0) + 360.0, 360.0) < 10.0 ? 5.0 : 0.0) << ',';
      os << a << ',' << res.slider_x_m[i] << '\n';
    }
    out.push_back({o.label + "_scheme" + std::to_string(o.scheme) + "_trial" + std::to_string(k + 1) + ".csv", os.str()});
  }
  return out;
}

}  // namespace jw::analysis
