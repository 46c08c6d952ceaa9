#pragma once
// The plain result of one simulation run, as the engine fills it and the project
// database stores it. No Qt, no physics: only named, unit-tagged sample arrays.
#include <string>
#include <vector>

namespace jw::results {

// One uniformly sampled signal. Units are SI spelled as in the CSV headers
// ("m/s^2", "m", "N", "rad"); the name carries the unit too ("accel_x_mps2").
struct Channel {
  std::string name;             // e.g. "accel_x_mps2", "crank_angle_rad", "contact_force_N"
  std::string unit;             // e.g. "m/s^2"
  double sample_rate_hz = 0.0;  // samples per second; 0 if the channel is not uniformly sampled
  double start_time_s = 0.0;    // time of values[0]
  std::vector<double> values;
};

// Accumulated wear depth on the socket (or ball) surface on a regular grid:
// row-major, rows = polar angle, columns = azimuth, depth_m[row * columns + col].
struct WearMap {
  std::string name;       // e.g. "socket_wear_depth_m"
  std::string surface;    // "socket" or "ball"
  int rows = 0;           // polar samples, spanning [0, pi]
  int columns = 0;        // azimuth samples, spanning [0, 2 pi)
  std::vector<double> depth_m;
};

// Everything a finished run produced. The database writes all of it in one
// transaction together with status "done".
struct SimulationResult {
  std::vector<Channel> channels;
  std::vector<WearMap> wear_maps;
  double wall_time_s = 0.0;  // elapsed real time of the run
  std::string log;           // solver messages, free text
};

}  // namespace jw::results
