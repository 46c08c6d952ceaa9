#include "core/wear/wear_prediction.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/multibody/integrator.h"
#include "core/sim/driven_run.h"
#include "core/wear/archard_wear.h"

namespace jw::wear {

namespace {

// One mechanism run kept alive across cycles: the state carries on from cycle to cycle.
class CycleRunner {
 public:
  CycleRunner(const study::Study& st, ShellMesh& mesh, int joint, double sampleRate_hz, double k_m2_per_N)
      : sys_(st.model), mesh_(mesh), joint_(joint) {
    if (!st.model.driver) throw std::invalid_argument("wear prediction needs a driven study (a driver)");
    if (joint < 0 || joint >= sys_.clearanceCount())
      throw std::invalid_argument("wear prediction: the study has no clearance joint with contact (is C ideal?)");
    const mb::ClearanceJoint* cj = nullptr;
    int seen = 0;
    for (const auto& c : st.model.clearance_joints)
      if (!c.ideal && seen++ == joint) cj = &c;
    params_ = cj->contact;
    params_.wear_coefficient_m2_per_N = k_m2_per_N;
    ball_ = cj->ball_body;
    socket_ = cj->socket_body;
    wear_.emplace(mesh_, params_, sys_.contactLaw(joint));
    sys_.setShellClearance(joint, [this](const Vec3& n_S) { return mesh_.depthAt_m(n_S); });
    const contact::NormalContactLaw& law = sys_.contactLaw(joint);
    if (law.isFoundation()) {
      const double kf = law.foundationStiffness_Npm3(), c = params_.radial_clearance_m;
      sys_.setShellElasticForce(joint, [this, kf, c](const Vec3& e_S) { return wornFoundationForce_N(mesh_, kf, c, e_S); });
    }
    period_ = 2.0 * std::numbers::pi / std::abs(st.model.driver->speed_radps);
    nSamples_ = std::max(1L, std::lround(period_ * sampleRate_hz));
    y_ = sim::consistentInitialState(st, sys_);
    integ_.emplace(sys_, st.run.integrator);
    integ_->initialiseContactStates(y_);
  }

  double period_s() const { return period_; }
  const mb::System& system() const { return sys_; }

  void run(double cycles) {
    integ_->initialiseContactStates(y_);  // the shell may have changed under the ball
    integ_->integrate(y_, t_, t_ + cycles * period_, {}, {});
  }

  // One cycle with the wear sampled at the midpoints of nSamples_ intervals.
  void wearCycle(std::vector<double>& dh) {
    integ_->initialiseContactStates(y_);
    const double t0 = t_, dt = period_ / static_cast<double>(nSamples_);
    std::vector<double> samples(nSamples_);
    for (long k = 0; k < nSamples_; ++k) samples[k] = t0 + (k + 0.5) * dt;
    slide_ = 0.0;
    work_ = 0.0;
    force_ = 0.0;
    growth_ = 0.0;
    long inContact = 0;
    auto onSample = [&](double t, const mb::State& ys) {
      sys_.evaluate(ys, dydt_, t, &contacts_);
      const mb::ContactSample& s = contacts_[joint_];
      if (!s.in_contact) return;
      const Vec3 wb = ball_ >= 0 ? sys_.kinematics(ys, ball_).w_W : Vec3::Zero();
      const Vec3 ws = socket_ >= 0 ? sys_.kinematics(ys, socket_).w_W : Vec3::Zero();
      const ContactInstant c = contactInstant(s, wb, ws);
      wear_->accumulate(c, dt, dh);
      slide_ += c.slip_S_mps.norm() * dt;
      work_ += c.normal_force_N * c.slip_S_mps.norm() * dt;
      force_ += c.normal_force_N * dt;
      growth_ += mesh_.depthAt_m(c.n_S);
      ++inContact;
    };
    integ_->integrate(y_, t_, t0 + period_, samples, onSample);
    force_ /= period_;
    growth_ = inContact > 0 ? growth_ / inContact : 0.0;
  }

  double lastSliding_m() const { return slide_; }
  double lastSlidingWork_J() const { return work_; }
  double lastMeanForce_N() const { return force_; }
  double lastClearanceGrowth_m() const { return growth_; }
  const mb::IntegrationStats& stats() const { return integ_->stats(); }

 private:
  mb::System sys_;
  ShellMesh& mesh_;
  int joint_;
  contact::ClearanceContactParams params_;
  int ball_ = -1, socket_ = -1;
  std::optional<ArchardWear> wear_;
  std::optional<mb::Integrator> integ_;
  mb::State y_, dydt_;
  std::vector<mb::ContactSample> contacts_;
  double t_ = 0.0, period_ = 1.0;
  long nSamples_ = 1;
  double slide_ = 0.0, work_ = 0.0, force_ = 0.0, growth_ = 0.0;
};

}  // namespace

WearResult predictWear(const study::Study& st, const WearOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!st.model.driver) throw std::invalid_argument("wear prediction needs a driven study (a driver)");
  const mb::ClearanceJoint* cj = nullptr;
  int seen = 0;
  for (const auto& c : st.model.clearance_joints)
    if (!c.ideal && seen++ == opt.clearance_joint) cj = &c;
  if (!cj) throw std::invalid_argument("wear prediction: the study has no clearance joint with contact (is C ideal?)");
  const contact::ClearanceContactParams& p = cj->contact;
  const double k = opt.wear_coefficient_m2_per_N.value_or(p.wear_coefficient_m2_per_N) * opt.wear_coefficient_scale;
  if (!(opt.sample_rate_hz > 0.0)) throw std::invalid_argument("wear sample rate must be positive");

  WearResult res;
  res.mesh = ShellMesh::withNodes(p.socketRadius_m(), opt.mesh_nodes.value_or(p.wear_mesh_nodes));
  res.wear_coefficient_m2_per_N = k;
  res.jump_tolerance = opt.jump_tolerance.value_or(p.wear_jump_tolerance);
  CycleRunner runner(st, res.mesh, opt.clearance_joint, opt.sample_rate_hz, k);
  const double cyclesPerHour = 3600.0 / runner.period_s();
  const long total = opt.cycles.value_or(std::lround(opt.hours * cyclesPerHour));
  if (total < 1) throw std::invalid_argument("wear prediction: fewer than one crank cycle to predict");
  res.hours = total / cyclesPerHour;

  runner.run(opt.settling_cycles.value_or(st.run.settling_cycles));

  CycleJumpSettings js;
  js.total_cycles = total;
  js.tolerance = res.jump_tolerance;
  js.initial_jump = opt.initial_jump;
  js.cycle_by_cycle = opt.cycle_by_cycle;
  bool first = true;
  auto rate = [&](const std::vector<double>& depth, std::vector<double>& inc) {
    if (&depth != &res.mesh.depth_m()) res.mesh.depth_m() = depth;
    if (!first && !opt.cycle_by_cycle && opt.resettle_cycles > 0) runner.run(opt.resettle_cycles);
    runner.wearCycle(inc);
    if (first) {
      res.sliding_distance_per_cycle_m = runner.lastSliding_m();
      res.normal_force_mean_N = runner.lastMeanForce_N();
      res.sliding_work_per_cycle_J = runner.lastSlidingWork_J();
      first = false;
    }
  };
  std::vector<double> depth(res.mesh.nodeCount(), 0.0);
  res.history.push_back({0, 0.0, 0.0, 0.0, 0, 0.0});
  auto accepted = [&](long cycles, const std::vector<double>& d, long jump, double err) {
    res.mesh.depth_m() = d;
    WearHistoryPoint h{cycles, res.mesh.maxDepth_m(), res.mesh.wornVolume_m3(), runner.lastClearanceGrowth_m(), jump, err};
    res.history.push_back(h);
    if (opt.progress) {
      std::ostringstream s;
      s.precision(4);
      s << "cycle " << cycles << " / " << total << " (jump " << jump << "), max depth " << h.max_depth_m * 1e3 << " mm";
      if (!opt.progress(static_cast<double>(cycles) / total, s.str())) {
        res.cancelled = true;
        return false;
      }
    }
    return true;
  };
  const CycleJumpStats js_out = runCycleJump(depth, js, rate, accepted);
  res.mesh.depth_m() = depth;
  res.cycles = js_out.cycles;
  res.cycle_jumps = js_out.jumps;
  res.rejected_jumps = js_out.rejected;
  res.simulated_cycles = js_out.simulated_cycles;
  res.largest_jump = js_out.largest_jump;
  res.max_depth_m = res.mesh.maxDepth_m();
  res.worn_volume_m3 = res.mesh.wornVolume_m3();
  res.quadrant_max_depth_m = res.mesh.quadrantMaxDepth_m();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::ostringstream log;
  log << res.cycles << " cycles (" << res.hours << " h) in " << res.cycle_jumps << " jumps (" << res.rejected_jumps
      << " rejected, largest " << res.largest_jump << "), " << res.simulated_cycles << " wear cycles simulated; mesh "
      << res.mesh.nodeCount() << " nodes (" << res.mesh.meanSpacing_m() * 1e3 << " mm); k " << k << " m^2/N; "
      << runner.stats().steps << " steps; wall " << res.wall_time_s << " s";
  res.log = log.str();
  return res;
}

results::WearMap toWearMap(const ShellMesh& mesh, int rows, int columns) {
  if (rows < 2 || columns < 1) throw std::invalid_argument("wear map: at least 2 rows and 1 column");
  results::WearMap m;
  m.name = "socket_wear_depth_m";
  m.surface = "socket";
  m.rows = rows;
  m.columns = columns;
  m.depth_m.resize(static_cast<size_t>(rows) * columns);
  for (int r = 0; r < rows; ++r) {
    const double th = std::numbers::pi * r / (rows - 1);
    for (int c = 0; c < columns; ++c) {
      const double ph = 2.0 * std::numbers::pi * c / columns;
      m.depth_m[static_cast<size_t>(r) * columns + c] =
          mesh.depthAt_m(Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  return m;
}

}  // namespace jw::wear
