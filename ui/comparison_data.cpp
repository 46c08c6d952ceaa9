#include "ui/comparison_data.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QSqlQuery>
#include <QJsonObject>

#include <cmath>
#include <algorithm>
#include <numbers>
#include <optional>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/rssp/rssp_closed_form.h"
#include "core/sim/result_channels.h"
#include "core/study/rssp_geometry.h"
#include "core/study/paper_rig.h"
#include "db/experiment_statistics.h"
#include "db/project_items.h"

namespace jw::ui {

QColor schemeColour(const QString& key, bool measured) {
  if (measured) {
    static const QColor m[] = {QColor(0x6a, 0x3d, 0x9a), QColor(0x8c, 0x56, 0x4b), QColor(0xe3, 0x77, 0xc2)};
    bool ok = false;
    const int k = key.toInt(&ok);
    return m[ok ? std::abs(k) % 3 : 0];
  }
  if (key == QLatin1String("0")) return QColor(0x30, 0x30, 0x30);
  if (key == QLatin1String("1")) return QColor(0x1f, 0x77, 0xb4);
  if (key == QLatin1String("2")) return QColor(0xd6, 0x27, 0x28);
  if (key == QLatin1String("3")) return QColor(0x2c, 0xa0, 0x2c);
  static const QColor other[] = {QColor(0xff, 0x7f, 0x0e), QColor(0x17, 0xbe, 0xcf), QColor(0xbc, 0xbd, 0x22),
                                 QColor(0x7f, 0x7f, 0x7f)};
  return other[static_cast<size_t>(qHash(key)) % 4];
}

namespace {

double studySpeedRpm(const QByteArray& studyJson) {
  const QJsonObject o = QJsonDocument::fromJson(studyJson).object();
  return o.value("driver").toObject().value("speed_rpm").toDouble(60.0);
}

double studyShellRadius(const QByteArray& studyJson) {
  const QJsonObject joints = QJsonDocument::fromJson(studyJson).object().value("joints").toObject();
  for (const QString& k : joints.keys()) {
    const QJsonObject j = joints.value(k).toObject();
    if (j.value("type").toString() == QLatin1String("clearance_spherical"))
      return j.value("ball_radius_m").toDouble() + j.value("radial_clearance_m").toDouble();
  }
  return 0.0;
}

// The RSSP geometry of the study shown: a simulation's own resolved study, else
// the experiment's study, else the project's first study (its base). *source
// names where it came from, or why there is none.
std::optional<rssp::RsspGeometry> shownGeometry(db::Project& p, const db::SimulationInfo* sim, qint64 experimentId,
                                                QString* source) {
  auto fromJson = [&](const std::string& text, const QString& what) -> std::optional<rssp::RsspGeometry> {
    try {
      nlohmann::json resolved = nlohmann::json::parse(text);
      resolved.erase("schemes");  // a stored study's base; a simulation's study is resolved already
      const auto g = study::readRsspGeometry(resolved);
      *source = what;
      return g;
    } catch (const std::exception& e) {
      *source = what + QStringLiteral(": ") + QString::fromStdString(e.what());
      return std::nullopt;
    }
  };
  if (sim) return fromJson(sim->study_json.toStdString(), QObject::tr("simulation %1's study").arg(sim->id));
  if (experimentId > 0) return db::experimentRsspGeometry(p, experimentId, source);
  const auto studies = db::listItems(p, db::ItemKind::Study);
  if (studies.empty()) {
    *source = QObject::tr("the project has no study");
    return std::nullopt;
  }
  return fromJson(db::loadStudyJson(p, studies.front().id).toStdString(), QObject::tr("study %1").arg(studies.front().id));
}

}  // namespace

std::array<double, 4> quadrantMaxDepth_m(const results::WearMap& m) {
  std::array<double, 4> q{0, 0, 0, 0};
  if (m.rows < 2 || m.columns < 1 || m.depth_m.size() != static_cast<size_t>(m.rows) * m.columns) {
    q.fill(NAN);
    return q;
  }
  for (int r = 0; r < m.rows; ++r) {
    const double th = std::numbers::pi * r / (m.rows - 1);
    for (int c = 0; c < m.columns; ++c) {
      const double ph = 2.0 * std::numbers::pi * c / m.columns;
      const double y = std::sin(th) * std::sin(ph), z = std::cos(th);
      double psi = std::atan2(z, y) * 180.0 / std::numbers::pi;
      if (psi < 0) psi += 360.0;
      const int k = std::clamp(static_cast<int>(psi / 90.0), 0, 3);
      q[k] = std::max(q[k], m.depth_m[static_cast<size_t>(r) * m.columns + c]);
    }
  }
  return q;
}

std::array<double, 4> measuredQuadrantDepths_m(db::Project& p, qint64 experimentId, QString* sourceFile) {
  std::array<double, 4> q{NAN, NAN, NAN, NAN};
  QSqlQuery r(p.db());
  r.prepare(QStringLiteral("SELECT data_json, source_file FROM wear_measurements WHERE experiment_id = ? AND kind = 'regions' "
                           "ORDER BY id"));
  r.addBindValue(experimentId);
  if (!r.exec()) return q;
  while (r.next()) {
    const QJsonArray regions = QJsonDocument::fromJson(r.value(0).toString().toUtf8()).object()["regions"].toArray();
    for (const QJsonValue& v : regions) {
      const QJsonObject o = v.toObject();
      for (int k = 0; k < 4; ++k)
        if (std::abs(o["from_deg"].toDouble() - 90.0 * k) < 1e-6 && std::abs(o["to_deg"].toDouble() - 90.0 * (k + 1)) < 1e-6) {
          q[k] = o["max_depth_m"].toDouble();
          if (sourceFile) *sourceFile = r.value(1).toString();
        }
    }
  }
  return q;
}

bool isReferenceStudy(const QByteArray& studyJson) {
  const auto j = nlohmann::json::parse(studyJson.begin(), studyJson.end(), nullptr, /*allow_exceptions=*/false);
  return !j.is_discarded() && study::isPaperRig(j);
}

namespace {

// The socket map of simulation `id`, if it has one, appended to `maps`.
void addShellMap(db::Project& p, qint64 id, const QString& name, const QString& schemeKey, std::vector<ShellWearMap>& maps) {
  for (auto& m : db::loadWearMaps(p, id))
    if (m.surface == "socket") {
      ShellWearMap w;
      w.label = QObject::tr("%1 (sim %2)").arg(name).arg(id);
      w.schemeKey = schemeKey;
      w.simulationId = id;
      w.quadrantMax_m = quadrantMaxDepth_m(m);
      w.map = std::move(m);
      maps.push_back(std::move(w));
      return;
    }
}

// Wear maps are not curves to switch on and off: beside the shown runs' maps go
// the newest wear prediction of every other scheme of the same study (so the
// uncoated and the coated shell show side by side whichever curves are checked).
void addCompanionShellMaps(db::Project& p, qint64 studyId, std::vector<ShellWearMap>& maps) {
  QSqlQuery q(p.db());
  q.prepare(QStringLiteral("SELECT s.id, s.name, s.scheme_key FROM simulations s WHERE s.study_id = ? AND "
                           "s.status = 'done' AND EXISTS (SELECT 1 FROM wear_maps w WHERE w.simulation_id = s.id "
                           "AND w.surface = 'socket') ORDER BY s.id DESC"));
  q.addBindValue(studyId);
  if (!q.exec()) return;
  std::vector<std::tuple<qint64, QString, QString>> newest;
  while (q.next()) {
    const QString key = q.value(2).toString();
    const auto has = [&](const QString& k) {
      return std::any_of(maps.begin(), maps.end(), [&](const ShellWearMap& m) { return m.schemeKey == k; }) ||
             std::any_of(newest.begin(), newest.end(), [&](const auto& t) { return std::get<2>(t) == k; });
    };
    if (!has(key)) newest.emplace_back(q.value(0).toLongLong(), q.value(1).toString(), key);
  }
  for (const auto& [id, name, key] : newest) addShellMap(p, id, name, key, maps);
  std::stable_sort(maps.begin(), maps.end(),
                   [](const ShellWearMap& a, const ShellWearMap& b) { return a.schemeKey < b.schemeKey; });
}

}  // namespace

ComparisonData buildComparison(db::Project& p, const ComparisonSelection& sel) {
  ComparisonData out;
  struct Sim {
    db::SimulationInfo info;
    sim::CrankCycle cycle;
  };
  std::vector<Sim> sims;
  for (qint64 id : sel.simulationIds) {
    try {
      Sim s{db::loadSimulation(p, id), {}};
      if (s.info.status != QLatin1String("done")) {
        out.notes << QObject::tr("simulation %1 is %2: not shown").arg(id).arg(s.info.status);
        continue;
      }
      // The wear map first: a run's map is shown even if its curves cannot be.
      addShellMap(p, s.info.id, s.info.name, s.info.scheme_key, out.shellMaps);
      const auto channels = db::loadSimulationChannels(p, id);
      s.cycle = sim::lastCrankCycle(channels);
      sims.push_back(std::move(s));
    } catch (const std::exception& e) {
      out.notes << QObject::tr("simulation %1: %2").arg(id).arg(QString::fromStdString(e.what()));
    }
  }
  if (!sims.empty()) addCompanionShellMaps(p, sims.front().info.study_id, out.shellMaps);
  if (!sims.empty()) {
    out.crankSpeed_rpm = studySpeedRpm(sims.front().info.study_json);
    const double r = studyShellRadius(sims.front().info.study_json);
    if (r > 0) out.shellRadius_m = r;
  } else {
    const auto studies = db::listItems(p, db::ItemKind::Study);
    if (!studies.empty()) {
      const QByteArray j = db::loadStudyJson(p, studies.front().id);
      out.crankSpeed_rpm = studySpeedRpm(j);
      const double r = studyShellRadius(j);
      if (r > 0) out.shellRadius_m = r;
    }
  }
  const double omega = out.crankSpeed_rpm * 2.0 * std::numbers::pi / 60.0;
  // The geometry of the closed-form curve and of every MSD below: the study shown
  // (the simulations' resolved study, else the experiment's, else the project's
  // first), never the reference rig's numbers.
  QString geometrySource;
  const std::optional<rssp::RsspGeometry> geometry = shownGeometry(p, sims.empty() ? nullptr : &sims.front().info,
                                                                   sel.experimentId, &geometrySource);
  if (!geometry) out.notes << QObject::tr("no closed-form ideal curve: %1").arg(geometrySource);

  // The reference: the scheme 0 simulation (ideal joints) if selected, else core's closed form.
  const Sim* ideal = nullptr;
  for (const Sim& s : sims)
    if (s.info.scheme_key == QLatin1String("0")) ideal = &s;
  SourceCurves ref;
  ref.kind = QStringLiteral("ideal");
  ref.schemeKey = QStringLiteral("0");
  ref.colour = schemeColour(ref.schemeKey);
  ref.dashed = true;
  if (ideal) {
    ref.label = ideal->info.name;
    ref.id = ideal->info.id;
    ref.angle_deg = ideal->cycle.angle_deg;
    ref.accel_mps2 = ideal->cycle.accel_mps2;
    ref.disp_m = ideal->cycle.disp_m;
    ref.vel_mps = ideal->cycle.vel_mps;
  } else if (geometry) {
    ref.label = QObject::tr("Ideal joints (closed form)");
    for (int i = 0; i <= 720; ++i) {
      const double deg = 0.5 * i;
      const auto k = rssp::sliderKinematics(*geometry, deg * std::numbers::pi / 180.0, omega);
      ref.angle_deg.push_back(deg);
      ref.accel_mps2.push_back(k.a_mps2);
      ref.disp_m.push_back(k.x_m);
      ref.vel_mps.push_back(k.v_mps);
    }
  } else {
    ref.label = QObject::tr("Ideal joints: no closed form for this study");
  }
  // The reference curve on any angle grid (closed form exactly; a simulation interpolated; empty without either).
  auto idealAt = [&](const std::vector<double>& angles_deg) -> std::vector<double> {
    if (ideal) return sim::sampleAtAngles(ideal->cycle.angle_deg, ideal->cycle.accel_mps2, angles_deg);
    if (!geometry) return {};
    std::vector<double> rad;
    for (double d : angles_deg) rad.push_back(d * std::numbers::pi / 180.0);
    return db::idealJointAcceleration(*geometry, rad, omega);
  };
  out.sources.push_back(ref);

  // The experiment: mean over trials with the spread between them.
  // An index, not a pointer: out.sources grows below (a pointer would dangle).
  std::optional<std::size_t> measuredIndex;
  if (sel.experimentId > 0) {
    out.measuredQuadrantMax_m = measuredQuadrantDepths_m(p, sel.experimentId, &out.measuredWearSource);
    try {
      // Its MSD against the same closed form as the curve drawn (else its own study's, which says why there is none).
      const db::ExperimentCurve ec = geometry ? db::experimentCurve(p, sel.experimentId, *geometry, "accel_x_mps2", 360)
                                              : db::experimentCurve(p, sel.experimentId, "accel_x_mps2", 360);
      const db::ExperimentInfo info = db::loadExperiment(p, sel.experimentId);
      SourceCurves m;
      m.kind = QStringLiteral("experiment");
      m.schemeKey = ec.scheme;
      m.id = sel.experimentId;
      m.label = QObject::tr("Measured: %1 (mean of %2 trials)").arg(info.name).arg(ec.average.curves);
      m.colour = schemeColour(ec.scheme, true);
      for (double a : ec.average.angle_rad) m.angle_deg.push_back(a * 180.0 / std::numbers::pi);
      m.accel_mps2 = ec.average.mean;
      m.accelSpread_mps2 = ec.average.stddev;
      m.processingNotes = ec.notes;
      m.trialsAveraged = ec.average.curves;
      m.steadySpeed_radps = ec.steady_speed_radps;
      try {  // displacement, if the rig recorded it
        m.disp_m = db::experimentCurve(p, sel.experimentId, "disp_x_m", 360).average.mean;
      } catch (const std::exception&) {
      }
      try {
        m.vel_mps = db::experimentCurve(p, sel.experimentId, "vel_x_mps", 360).average.mean;
      } catch (const std::exception&) {
      }
      out.notes << ec.notes;
      out.rows.push_back({ec.scheme.toStdString(), "experiment " + std::to_string(sel.experimentId), ec.stats});
      out.sources.push_back(std::move(m));
      measuredIndex = out.sources.size() - 1;
    } catch (const std::exception& e) {
      out.notes << QObject::tr("experiment %1: %2").arg(sel.experimentId).arg(QString::fromStdString(e.what()));
    }
  }

  for (const Sim& s : sims) {
    const std::vector<double> idealHere = idealAt(s.cycle.angle_deg);
    out.rows.push_back({s.info.scheme_key.toStdString(), "simulation " + std::to_string(s.info.id),
                        signal::computeCurveStatistics(s.cycle.accel_mps2, idealHere.empty() ? nullptr : &idealHere)});
    if (&s == ideal) continue;  // already drawn as the reference
    SourceCurves c;
    c.kind = QStringLiteral("simulation");
    c.schemeKey = s.info.scheme_key;
    c.id = s.info.id;
    c.label = QObject::tr("%1 (sim %2)").arg(s.info.name).arg(s.info.id);
    c.colour = schemeColour(s.info.scheme_key);
    c.angle_deg = s.cycle.angle_deg;
    c.accel_mps2 = s.cycle.accel_mps2;
    c.disp_m = s.cycle.disp_m;
    c.vel_mps = s.cycle.vel_mps;
    // Residual: measured minus simulated on the measured grid, else simulated minus ideal.
    ResidualCurve r;
    r.colour = c.colour;
    if (measuredIndex) {
      const SourceCurves* measured = &out.sources[*measuredIndex];
      r.label = QObject::tr("measured − %1").arg(c.label);
      r.angle_deg = measured->angle_deg;
      const auto simHere = sim::sampleAtAngles(c.angle_deg, c.accel_mps2, measured->angle_deg);
      for (size_t k = 0; k < simHere.size(); ++k) r.residual_mps2.push_back(measured->accel_mps2[k] - simHere[k]);
    } else {
      r.label = QObject::tr("%1 − ideal").arg(c.label);
      r.angle_deg = c.angle_deg;
      for (size_t k = 0; k < idealHere.size(); ++k) r.residual_mps2.push_back(c.accel_mps2[k] - idealHere[k]);
    }
    out.residuals.push_back(std::move(r));
    out.sources.push_back(std::move(c));
  }
  // The paper's rig: the simulations' study, else the project's first study (what the geometry came from).
  if (!sims.empty()) {
    out.referenceRig = std::all_of(sims.begin(), sims.end(), [](const Sim& s) { return isReferenceStudy(s.info.study_json); });
  } else {
    const auto studies = db::listItems(p, db::ItemKind::Study);
    out.referenceRig = !studies.empty() && isReferenceStudy(db::loadStudyJson(p, studies.front().id));
  }
  out.changes = signal::tableChanges(out.rows, out.referenceRig);
  if (!out.rows.empty()) out.tableText = QString::fromStdString(signal::formatStatisticsTable(out.rows, out.changes));
  return out;
}

QString statisticsCsv(const ComparisonData& d) {
  auto num = [](double v) { return std::isfinite(v) ? QString::number(v, 'g', 8) : QString(); };
  // Change rows: "coating: 2 -> 3" in the scheme column, the percentages, and the paper's MSD change.
  QString csv = QStringLiteral(
      "scheme,source,max_mps2,min_mps2,mean_abs_mps2,rms_mps2,msd_from_ideal_m2ps4,paper_msd_change_percent\n");
  auto line = [&](const QString& scheme, const QString& source, const signal::CurveStatistics& s, double paper) {
    csv += QStringLiteral("%1,%2,%3,%4,%5,%6,%7,%8\n")
               .arg(scheme, source, num(s.max_mps2), num(s.min_mps2), num(s.mean_abs_mps2), num(s.rms_mps2),
                    num(s.msd_from_ideal_m2ps4), num(paper));
  };
  for (const auto& r : d.rows) line(QString::fromStdString(r.scheme), QString::fromStdString(r.source), r.stats, NAN);
  for (const auto& c : d.changes)
    line(QString::fromStdString(c.label), QStringLiteral("change_percent"), c.percent, c.paper_msd_percent);
  return csv;
}

}  // namespace jw::ui
