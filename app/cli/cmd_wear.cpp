// jointwear-cli wear: predicts the shell's wear over H hours of the driven rig
// (core/wear: local Archard wear on the shell mesh, worn geometry fed back, cycle
// jump) and writes DIR/summary.json, DIR/shell_map.csv (x_m,y_m,z_m,depth_m per
// node, socket frame, unworn surface) and DIR/history.csv (max depth, worn volume
// and clearance growth against cycle count). With --calibrate MEASURED.csv
// (maximum depths by region, docs/measured-data.md, "Wear measurements") it also fits the
// wear coefficient to the measured quadrant depths, or to the whole shell's
// maximum depth when the file gives one region from 0 to 360 degrees (the
// default study's k was found that way, from the paper's simulated maxima).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "cli_command.h"
#include "core/io/wear_measurement.h"
#include "core/wear/wear_calibration.h"
#include "core/wear/wear_prediction.h"

namespace jw::cli {
namespace {

void writeAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write the output file");
    body(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot move the output into place");
}

// One region 0-360 deg: the whole shell's maximum depth.
bool isWholeShell(const io::WearMeasurement& m) {
  return m.regions.size() == 1 && std::abs(m.regions[0].from_deg) < 1e-6 && std::abs(m.regions[0].to_deg - 360.0) < 1e-6;
}

std::array<double, 4> quadrantsFromMeasurement(const io::WearMeasurement& m) {
  std::array<double, 4> q;
  q.fill(std::numeric_limits<double>::quiet_NaN());
  if (m.kind != io::WearMeasurement::Kind::Regions)
    throw std::runtime_error(m.file + ": calibration needs maximum depths by region (quadrants)");
  if (isWholeShell(m)) {  // slot 0 carries the target; predictions are mapped the same way
    q[0] = m.regions[0].max_depth_m;
    return q;
  }
  for (const auto& r : m.regions) {
    for (int k = 0; k < 4; ++k)
      if (std::abs(r.from_deg - 90.0 * k) < 1e-6 && std::abs(r.to_deg - 90.0 * (k + 1)) < 1e-6) q[k] = r.max_depth_m;
  }
  return q;
}

int run(const Args& a) {
  if (a.positional().size() != 1) throw UsageError("expected one STUDY.json");
  // Every argument is checked before the prediction: numbers, input files, the output folder.
  const std::optional<int> scheme = a.optionalInt("scheme", 0);
  wear::WearOptions opt;
  opt.hours = a.positiveDouble("hours", opt.hours);
  if (a.value("cycles")) opt.cycles = a.intValue("cycles", 1, 1);
  if (a.value("tolerance")) opt.jump_tolerance = a.doubleValue("tolerance", 0.01, 0.0, 1.0, true);
  if (a.value("mesh-nodes")) opt.mesh_nodes = a.intValue("mesh-nodes", 0, 1);
  opt.sample_rate_hz = a.positiveDouble("sample-rate", opt.sample_rate_hz);
  opt.wear_coefficient_scale = a.positiveDouble("k-scale", 1.0);
  opt.cycle_by_cycle = a.has("cycle-by-cycle");
  const std::string dir = a.require("out");
  checkInputFile(a.positional()[0], "study file");
  if (a.value("calibrate")) checkInputFile(*a.value("calibrate"), "measured wear file");
  checkOutputDir(dir);
  const study::Study st = study::loadStudyFile(a.positional()[0], scheme);
  // The measurement is read (and its format checked) before the long prediction too.
  std::optional<io::WearMeasurement> measurement;
  std::array<double, 4> measured{};
  if (a.value("calibrate")) {
    measurement = io::readWearMeasurement(*a.value("calibrate"));
    measured = quadrantsFromMeasurement(*measurement);
  }

  const bool quiet = a.has("quiet");
  const std::string title = st.name + (st.scheme >= 0 ? " / " + st.scheme_name : "");
  Progress progress("wear " + title, quiet);
  opt.progress = [&](double f, const std::string& status) {
    progress.update(f, status);
    return true;
  };
  if (!quiet) std::cerr << title << ": settling and first wear cycle..." << (Progress::stderrIsTerminal() ? "" : "\n") << std::flush;
  const wear::WearResult r = wear::predictWear(st, opt);
  progress.done();

  nlohmann::json summary;
  summary["study"] = st.name;
  summary["scheme"] = st.scheme;
  summary["scheme_name"] = st.scheme_name;
  summary["hours"] = r.hours;
  summary["cycles"] = r.cycles;
  summary["max_depth_m"] = r.max_depth_m;
  summary["quadrant_max_depth_m"] = r.quadrant_max_depth_m;
  summary["quadrant_convention"] = "azimuth about the socket x axis from +y towards +z: [0,90), [90,180), [180,270), [270,360) deg";
  summary["worn_volume_m3"] = r.worn_volume_m3;
  summary["cycle_jumps"] = r.cycle_jumps;
  summary["rejected_jumps"] = r.rejected_jumps;
  summary["simulated_wear_cycles"] = r.simulated_cycles;
  summary["largest_jump_cycles"] = r.largest_jump;
  summary["jump_tolerance"] = r.jump_tolerance;
  summary["wear_coefficient_m2_per_N"] = r.wear_coefficient_m2_per_N;
  summary["mesh_nodes"] = r.mesh.nodeCount();
  summary["mesh_spacing_m"] = r.mesh.meanSpacing_m();
  summary["sliding_distance_per_cycle_m"] = r.sliding_distance_per_cycle_m;
  summary["mean_normal_force_N"] = r.normal_force_mean_N;
  summary["clearance_growth_m"] = r.history.back().clearance_growth_m;
  summary["wall_time_s"] = r.wall_time_s;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& h : r.history)
    hist.push_back({{"cycle", h.cycle}, {"max_depth_m", h.max_depth_m}, {"worn_volume_m3", h.worn_volume_m3},
                    {"clearance_growth_m", h.clearance_growth_m}, {"jump", h.jump}});
  summary["history"] = hist;

  if (a.value("calibrate")) {
    const io::WearMeasurement& m = *measurement;
    const bool wholeShell = isWholeShell(m);
    const double k0 = r.wear_coefficient_m2_per_N;
    for (int q = 0; q < 4 && !wholeShell; ++q)
      if (measured[q] > 0.0 && !(r.quadrant_max_depth_m[q] > 0.0))
        std::cerr << "warning: quadrant " << 90 * q << "-" << 90 * (q + 1)
                  << " deg is measured but predicted unworn at any k: the fit cannot match it (check the quadrant "
                     "convention: azimuth about the socket x axis from +y towards +z)\n";
    if (!(k0 > 0.0)) throw std::runtime_error("calibration needs a positive starting wear coefficient");
    // Each evaluation is a whole prediction at coefficient k (same hours, mesh, tolerance).
    wear::WearOptions copt = opt;
    copt.progress = {};
    copt.wear_coefficient_scale = 1.0;
    if (!quiet) std::cerr << "calibrating the wear coefficient to " << m.file << "..." << std::flush;
    const wear::CalibrationResult cal = wear::calibrateWearCoefficient(
        measured,
        [&](double k) -> std::array<double, 4> {
          copt.wear_coefficient_m2_per_N = k;
          if (!quiet) std::cerr << "." << std::flush;
          try {
            const auto d = wear::predictWear(st, copt).quadrant_max_depth_m;
            if (!wholeShell) return d;
            return {*std::max_element(d.begin(), d.end()), 0.0, 0.0, 0.0};
          } catch (const std::exception& e) {
            // So much wear that the worn shell breaks the dynamics: a misfit, not the end of the search.
            if (!quiet) std::cerr << "\n  k = " << k << " m^2/N failed (" << e.what() << "), taken as a misfit\n";
            const double inf = std::numeric_limits<double>::infinity();
            return {inf, inf, inf, inf};
          }
        },
        k0, k0 / 100.0, k0 * 100.0, 1e-2);  // 1 % in k: the prediction itself is good to its jump tolerance
    if (!quiet) std::cerr << "\n";
    summary["calibration"] = {{"measured_file", m.file},
                              {"target", wholeShell ? "whole-shell maximum depth" : "maximum depth per quadrant"},
                              {"measured_quadrant_max_depth_m", measured},
                              {"fitted_wear_coefficient_m2_per_N", cal.k_m2_per_N},
                              {"predicted_quadrant_max_depth_m", cal.predicted_m},
                              {"residual_rms_log", cal.residual_log},
                              {"evaluations", cal.evaluations}};
    std::cout << "calibration: k = " << cal.k_m2_per_N << " m^2/N, RMS log residual " << cal.residual_log << " ("
              << cal.quadrants_used << " quadrants, " << cal.evaluations << " predictions)\n";
  }

  writeAtomically(dir + "/summary.json", [&](std::ostream& o) { o << std::setw(2) << summary << "\n"; });
  writeAtomically(dir + "/shell_map.csv", [&](std::ostream& o) {
    o << "x_m,y_m,z_m,depth_m\n" << std::setprecision(9);
    for (int i = 0; i < r.mesh.nodeCount(); ++i) {
      const auto p = r.mesh.position_S_m(i);
      o << p.x() << ',' << p.y() << ',' << p.z() << ',' << std::setprecision(6) << r.mesh.depth_m()[i]
        << std::setprecision(9) << '\n';
    }
  });
  writeAtomically(dir + "/history.csv", [&](std::ostream& o) {
    o << "cycle,max_depth_m,worn_volume_m3,clearance_growth_m,jump_cycles\n" << std::setprecision(8);
    for (const auto& h : r.history)
      o << h.cycle << ',' << h.max_depth_m << ',' << h.worn_volume_m3 << ',' << h.clearance_growth_m << ',' << h.jump
        << '\n';
  });
  std::cout << title << ": " << r.hours << " h = " << r.cycles << " cycles, max depth " << r.max_depth_m * 1e3
            << " mm, quadrants [" << r.quadrant_max_depth_m[0] * 1e3 << ", " << r.quadrant_max_depth_m[1] * 1e3 << ", "
            << r.quadrant_max_depth_m[2] * 1e3 << ", " << r.quadrant_max_depth_m[3] * 1e3 << "] mm, worn volume "
            << r.worn_volume_m3 * 1e9 << " mm^3\n"
            << r.log << "\n";
  return 0;
}

const CliRegistration reg(
    {"wear",
     "wear STUDY.json [--scheme N] [--hours H | --cycles K] --out DIR [--tolerance T] [--mesh-nodes M] "
     "[--sample-rate HZ] [--k-scale S] [--cycle-by-cycle] [--calibrate MEASURED.csv] [--quiet]",
     "Predict the shell's Archard wear over H hours (cycle jump, worn shell fed back); write summary.json, "
     "shell_map.csv, history.csv.",
     {{"STUDY.json", "The study file (resources/studies/rssp-reference.json)."}},
     {{"scheme", "N", "Scheme of the study to apply", "none: the study as written"},
      {"hours", "H", "Predicted running time at the driver's speed, h", defaultText(wear::WearOptions{}.hours)},
      {"cycles", "K", "Predicted crank cycles (replaces --hours)", ""},
      {"out", "DIR", "Output folder for summary.json, shell_map.csv, history.csv (created if missing; required)", ""},
      {"tolerance", "T", "Relative error allowed per cycle jump, in (0, 1]", "study's joints.C.wear.jump_tolerance"},
      {"mesh-nodes", "M", "Nodes of the shell mesh", "study's joints.C.wear.mesh_nodes"},
      {"sample-rate", "HZ", "Contact sampling rate of the wear integral, Hz", defaultText(wear::WearOptions{}.sample_rate_hz)},
      {"k-scale", "S", "Factor on the study's wear coefficient, > 0", "1"},
      {"cycle-by-cycle", "", "Update the shell after every cycle, no jump (the reference; slow)", ""},
      {"calibrate", "MEASURED.csv", "Fit the wear coefficient to measured maximum depths by quadrant", ""},
      {"quiet", "", "No progress on stderr", ""}},
     run});

}  // namespace
}  // namespace jw::cli
