// jointwear-cli simulate: runs a study's driven mechanism and writes the samples as CSV.
#include <charconv>
#include <cstdio>
#include <string>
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
    // Formatted with std::to_chars (%.12g, what setprecision(12) writes) into one
    // buffer: iostream formatting cost more per sample than the engine's sampling.
    std::string buf;
    buf.reserve(256 * r.time_s.size());
    char num[32];
    auto put = [&](double v, char sep) {
      const auto res = std::to_chars(num, num + sizeof num, v, std::chars_format::general, 12);
      buf.append(num, res.ptr);
      buf.push_back(sep);
    };
    for (size_t i = 0; i < r.time_s.size(); ++i) {
      put(r.time_s[i], ',');
      put(r.crank_angle_deg[i], ',');
      put(r.slider_x_m[i], ',');
      put(r.slider_v_mps[i], ',');
      put(r.slider_a_mps2[i], ',');
      put(r.contact_force_N[i], ',');
      put(r.penetration_m[i], ',');
      buf += std::to_string(r.contact_state[i]);
      buf.push_back(',');
      put(r.friction_force_N[i], ',');
      put(r.e_x_m[i], ',');
      put(r.e_y_m[i], ',');
      put(r.e_z_m[i], sensor || guide ? ',' : '\n');
      if (sensor) put(r.sensor_a_mps2[i], guide ? ',' : '\n');
      if (guide) put(r.guide_friction_N[i], '\n');
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot move the output into place");
}

int run(const Args& a) {
  if (a.positional().size() != 1) throw UsageError("expected one STUDY.json");
  // Every argument is checked before the run: the numbers, the study file and the output file.
  const std::optional<int> scheme = a.optionalInt("scheme", 0);
  const std::optional<int> cycles = a.optionalInt("cycles", 1);
  const std::optional<int> settling = a.optionalInt("settling", 0);
  const std::optional<double> rtol =
      a.value("rtol") ? std::optional<double>(a.doubleValue("rtol", 1e-6, 0.0, 0.1, true)) : std::nullopt;
  const double radiusFactor = a.doubleValue("contact-radius-factor", 1.0, 0.0, 1.0, true);
  const std::string out = a.require("out");
  checkInputFile(a.positional()[0], "study file");
  checkOutputFile(out);
  study::Study st = study::loadStudyFile(a.positional()[0], scheme);
  if (rtol) st.run.integrator.relative_tolerance = *rtol;
  sim::RunOptions opt;
  opt.cycles = cycles;
  opt.settling_cycles = settling;
  opt.contact_radius_factor = radiusFactor;
  const std::string title = st.name + (st.scheme >= 0 ? " / " + st.scheme_name : "");
  Progress progress("simulate " + title, a.has("quiet"));
  opt.progress = [&](double f) {
    progress.update(f);
    return true;
  };
  const sim::RunResult r = sim::runStudy(st, opt);
  progress.done();
  writeRunCsv(r, out);
  std::cout << title << ": " << r.time_s.size() << " samples\n" << r.log << "\n";
  for (const auto& ff : r.free_flights)
    std::cout << "free flight " << ff.start_s << " .. " << ff.end_s << " s, impact at " << ff.impact_velocity_mps << " m/s\n";
  return 0;
}

const CliRegistration reg({"simulate",
                           "simulate STUDY.json [--scheme N] [--cycles K] [--settling S] [--rtol R] --out FILE.csv [--quiet]",
                           "Run the driven mechanism; write the last K cycles after the settling cycles as CSV.",
                           {{"STUDY.json", "The study file (resources/studies/rssp-reference.json)."}},
                           {{"scheme", "N", "Scheme of the study to apply (0 ideal, 1, 2, 3 ...)", "none: the study as written"},
                            {"cycles", "K", "Crank cycles recorded after settling", "study's solver.cycles, 1 if unset"},
                            {"settling", "S", "Crank cycles run first and not recorded", "study's solver.settling_cycles, 3 if unset"},
                            {"rtol", "R", "Relative tolerance of the integrator, > 0", "study's integrator.relative_tolerance"},
                            {"contact-radius-factor", "F", "Contact point on the ball at F times its radius, in (0, 1]", "1"},
                            {"out", "FILE.csv", "Output CSV, one row per sample (required)", ""},
                            {"quiet", "", "No progress on stderr", ""}},
                           run});

}  // namespace
}  // namespace jw::cli
