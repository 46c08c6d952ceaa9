// jointwear-cli simulate: runs a study's driven mechanism and writes the samples as CSV.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "cli_command.h"
#include "core/sim/driven_run.h"

namespace jw::cli {
namespace {

void writeRunCsv(const sim::RunResult& r, const std::string& path) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write the output file");
    out << "time_s,crank_angle_deg,slider_x_m,slider_v_mps,slider_a_mps2,contact_force_N,penetration_m,contact_state,"
           "friction_force_N,e_x_m,e_y_m,e_z_m";
    const bool sensor = !r.sensor_a_mps2.empty(), guide = !r.guide_friction_N.empty();
    if (sensor) out << ",sensor_a_mps2";
    if (guide) out << ",guide_friction_N";
    out << '\n';
    out << std::setprecision(12);
    for (size_t i = 0; i < r.time_s.size(); ++i) {
      out << r.time_s[i] << ',' << r.crank_angle_deg[i] << ',' << r.slider_x_m[i] << ',' << r.slider_v_mps[i] << ','
          << r.slider_a_mps2[i] << ',' << r.contact_force_N[i] << ',' << r.penetration_m[i] << ','
          << r.contact_state[i] << ',' << r.friction_force_N[i] << ',' << r.e_x_m[i] << ',' << r.e_y_m[i] << ','
          << r.e_z_m[i];
      if (sensor) out << ',' << r.sensor_a_mps2[i];
      if (guide) out << ',' << r.guide_friction_N[i];
      out << '\n';
    }
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot move the output into place");
}

int run(const std::vector<std::string>& argv) {
  Args a(argv, {"scheme", "cycles", "settling", "out", "rtol", "contact-radius-factor"}, {"quiet"});
  if (a.positional().size() != 1) throw UsageError("expected one STUDY.json");
  std::optional<int> scheme;
  if (a.value("scheme")) scheme = a.intValue("scheme", 0);
  study::Study st = study::loadStudyFile(a.positional()[0], scheme);
  if (a.value("rtol")) st.run.integrator.relative_tolerance = a.doubleValue("rtol", 1e-6);
  sim::RunOptions opt;
  if (a.value("cycles")) opt.cycles = a.intValue("cycles", 1);
  if (a.value("settling")) opt.settling_cycles = a.intValue("settling", 3);
  opt.contact_radius_factor = a.doubleValue("contact-radius-factor", 1.0);
  const bool quiet = a.has("quiet");
  int lastPct = -1;
  opt.progress = [&](double f) {
    const int pct = static_cast<int>(f * 100);
    if (!quiet && pct != lastPct) {
      lastPct = pct;
      std::cerr << "\r" << st.name << (st.scheme >= 0 ? " / " + st.scheme_name : "") << ": " << pct << " %" << std::flush;
    }
    return true;
  };
  const sim::RunResult r = sim::runStudy(st, opt);
  if (!quiet) std::cerr << "\r";
  writeRunCsv(r, a.require("out"));
  std::cout << st.name << (st.scheme >= 0 ? " / " + st.scheme_name : "") << ": " << r.time_s.size() << " samples\n"
            << r.log << "\n";
  for (const auto& ff : r.free_flights)
    std::cout << "free flight " << ff.start_s << " .. " << ff.end_s << " s, impact at " << ff.impact_velocity_mps << " m/s\n";
  return 0;
}

const CliRegistration reg({"simulate", "simulate STUDY.json [--scheme N] [--cycles K] [--settling S] --out FILE.csv",
                           "Run the driven mechanism; write the last K cycles after the settling cycles as CSV.", run});

}  // namespace
}  // namespace jw::cli
