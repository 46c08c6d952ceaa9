// jointwear-cli bench-import DIR [--mb 100]: writes a rig CSV of about MB
// megabytes (60 rpm crank with start-up and run-down, 5 kHz, three
// accelerations and a displacement), then times parsing it and importing it
// into a fresh project, and prints the rates.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>

#include <QString>

#include "cli_command.h"
#include "core/io/rig_recording.h"
#include "core/rssp/rssp_closed_form.h"
#include "db/measured_import.h"

namespace {

std::uint64_t writeCsv(const std::string& path, double target_mb) {
  std::ofstream out(path, std::ios::binary);
  out << "# rig: RSSP-1\n# scheme: 2\n# crank_speed_rpm: 60\n# sample_rate_hz: 5000\n# trial: 1\n"
         "time_s,crank_angle_deg,accel_x[m/s^2],accel_y[m/s^2],accel_z[m/s^2],disp_x[m]\n";
  const double rate_hz = 5000.0, omega_radps = 2.0 * std::numbers::pi;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const jw::rssp::RsspGeometry g;
  const auto target = static_cast<std::uint64_t>(target_mb * 1e6);
  double angle_rad = 0.0;
  char line[200];
  for (long i = 0; static_cast<std::uint64_t>(out.tellp()) < target; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double w = omega_radps * std::min(1.0, t / 2.0);  // 2 s start-up ramp
    angle_rad += w / rate_hz;
    const auto k = jw::rssp::sliderKinematics(g, angle_rad, w);
    const int n = std::snprintf(line, sizeof line, "%.4f,%.3f,%.4f,%.4f,%.4f,%.6f\n", t,
                                std::fmod(angle_rad, 2.0 * std::numbers::pi) * 180.0 / std::numbers::pi,
                                k.a_mps2 + noise(rng), noise(rng), noise(rng), k.x_m);
    out.write(line, n);
  }
  return static_cast<std::uint64_t>(out.tellp());
}

int run(const jw::cli::Args& args) {
  if (args.positional().size() != 1) throw jw::cli::UsageError("expected one DIR");
  const double targetMb = args.doubleValue("mb", 100.0, 0.0, 1e6, true);
  const std::filesystem::path dir(args.positional()[0]);
  jw::cli::checkOutputDir(dir.string());
  const std::string csv = (dir / "bench-rig.csv").string();
  const std::string project = (dir / "bench.jwdb").string();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(project + suffix);
  const std::uint64_t bytes = writeCsv(csv, targetMb);
  const double mb = static_cast<double>(bytes) / 1e6;
  std::cout << "wrote " << csv << ": " << mb << " MB\n";

  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const auto rec = jw::io::readRigCsv(csv);
  const double parse_s = std::chrono::duration<double>(clock::now() - t0).count();
  std::cout << "parse:  " << rec.trials.front().channels.front().values.size() << " rows in " << parse_s << " s = "
            << mb / parse_s << " MB/s\n";

  t0 = clock::now();
  auto p = jw::db::Project::open(QString::fromStdString(project));
  jw::db::importMeasuredFiles(*p, {QString::fromStdString(csv)});
  const double import_s = std::chrono::duration<double>(clock::now() - t0).count();
  std::cout << "import: parse + store in a new project in " << import_s << " s = " << mb / import_s << " MB/s\n";
  return 0;
}

const jw::cli::CliRegistration reg({"bench-import", "bench-import DIR [--mb MB]",
                                    "Generate a large rig CSV in DIR and measure the import rate.",
                                    {{"DIR", "Folder for bench-rig.csv and bench.jwdb (created if missing)."}},
                                    {{"mb", "MB", "Size of the generated CSV, MB", "100"}},
                                    run});

}  // namespace
