#include "ui/report/report_data.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QSqlQuery>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/sim/result_channels.h"
#include "db/comparison_store.h"
#include "db/experiment_statistics.h"
#include "jw/version.h"

namespace jw::report {

namespace {

QString formatNumber(double v) { return QString::number(v, 'g', 10); }

QString formatValue(const QJsonValue& v) {
  switch (v.type()) {
    case QJsonValue::Double:
      return formatNumber(v.toDouble());
    case QJsonValue::Bool:
      return v.toBool() ? QStringLiteral("true") : QStringLiteral("false");
    case QJsonValue::String:
      return v.toString();
    case QJsonValue::Null:
      return QStringLiteral("none");
    case QJsonValue::Array: {
      QStringList parts;
      for (const QJsonValue& e : v.toArray()) parts << formatValue(e);
      return QLatin1Char('[') + parts.join(QStringLiteral(", ")) + QLatin1Char(']');
    }
    case QJsonValue::Object:
      return QString::fromUtf8(QJsonDocument(v.toObject()).toJson(QJsonDocument::Compact));
    default:
      return {};
  }
}

bool isNumeric(const QJsonValue& v) {
  if (v.isDouble()) return true;
  if (!v.isArray() || v.toArray().isEmpty()) return false;
  for (const QJsonValue& e : v.toArray())
    if (!e.isDouble()) return false;
  return true;
}

void flatten(const QString& prefix, const QJsonObject& o, std::vector<Parameter>& out) {
  for (auto it = o.begin(); it != o.end(); ++it) {
    const QString key = it.key();
    if (key == QLatin1String("description") || key == QLatin1String("schemes")) continue;
    const QString path = prefix.isEmpty() ? key : prefix + QLatin1Char('.') + key;
    if (it->isObject()) {
      flatten(path, it->toObject(), out);
      continue;
    }
    out.push_back({path, unitOfKey(key, isNumeric(*it)), formatValue(*it)});
  }
}

double studySpeedRpm(const QByteArray& studyJson) {
  return QJsonDocument::fromJson(studyJson).object().value("driver").toObject().value("speed_rpm").toDouble(60.0);
}

// The explain block: the statistics JSON itself or one of its members, if it has rms_before_mps2.
QJsonObject findLoopClosure(const QJsonObject& stats) {
  if (stats.contains("rms_before_mps2")) return stats;
  for (const QString& k : {QStringLiteral("loop_closure"), QStringLiteral("explain")})
    if (stats.value(k).toObject().contains("rms_before_mps2")) return stats.value(k).toObject();
  for (auto it = stats.begin(); it != stats.end(); ++it)
    if (it->isObject() && it->toObject().contains("rms_before_mps2")) return it->toObject();
  return {};
}

double jsonNumber(const QJsonObject& o, const char* key) {
  const QJsonValue v = o.value(QLatin1String(key));
  return v.isDouble() ? v.toDouble() : NAN;
}

}  // namespace

QString unitOfKey(const QString& key, bool numeric) {
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_m2_per_N", "m^2/N"}, {"_kgm2", "kg m^2"}, {"_mps2", "m/s^2"}, {"_radps", "rad/s"}, {"_mps", "m/s"},
      {"_rpm", "r/min"},      {"_deg", "deg"},     {"_rad", "rad"},    {"_hz", "Hz"},      {"_Pa", "Pa"},
      {"_kg", "kg"},          {"_N", "N"},         {"_J", "J"},        {"_s", "s"},        {"_m", "m"}};
  for (const auto& [suffix, unit] : suffixes)
    if (key.endsWith(QLatin1String(suffix))) return QString::fromLatin1(unit);
  return numeric ? QStringLiteral("1") : QString();
}

std::vector<Parameter> flattenStudy(const QByteArray& studyJson) {
  std::vector<Parameter> out;
  flatten({}, QJsonDocument::fromJson(studyJson).object(), out);
  std::sort(out.begin(), out.end(), [](const Parameter& a, const Parameter& b) { return a.path < b.path; });
  return out;
}

QColor schemeColour(const QString& key, bool measured) {
  if (measured) return QColor(0x6a, 0x3d, 0x9a);
  if (key == QLatin1String("0")) return QColor(0x30, 0x30, 0x30);
  if (key == QLatin1String("1")) return QColor(0x1f, 0x77, 0xb4);
  if (key == QLatin1String("2")) return QColor(0xd6, 0x27, 0x28);
  if (key == QLatin1String("3")) return QColor(0x2c, 0xa0, 0x2c);
  static const QColor other[] = {QColor(0xff, 0x7f, 0x0e), QColor(0x17, 0xbe, 0xcf), QColor(0xbc, 0xbd, 0x22),
                                 QColor(0x7f, 0x7f, 0x7f)};
  return other[static_cast<size_t>(qHash(key)) % 4];
}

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

ReportData gatherReport(db::Project& p, qint64 comparisonId) {
  ReportData out;
  out.comparisonId = comparisonId;
  out.projectPath = p.path();
  out.generated = QDateTime::currentDateTime();
  out.engineVersion = QString::fromLatin1(jw::kVersion);

  qint64 experimentId = 0;
  QJsonObject stored;
  {
    QSqlQuery q(p.db());
    q.prepare(QStringLiteral(
        "SELECT name, ifnull(experiment_id, 0), statistics_json, created_at, notes FROM comparisons WHERE id = ?"));
    q.addBindValue(comparisonId);
    if (!q.exec() || !q.next()) throw db::DbError("no comparison " + std::to_string(comparisonId) + " in the project");
    out.comparisonName = q.value(0).toString();
    experimentId = q.value(1).toLongLong();
    stored = QJsonDocument::fromJson(q.value(2).toString().toUtf8()).object();
    out.comparisonCreated = q.value(3).toString();
    out.comparisonNotes = q.value(4).toString();
  }

  // Simulations: what ran (study, engine, solver settings), its last crank cycle and wear maps.
  struct Cycle {
    qint64 id;
    QString scheme;
    sim::CrankCycle cycle;
  };
  std::vector<Cycle> cycles;
  for (qint64 id : db::comparisonSimulations(p, comparisonId)) {
    SimulationPart s;
    s.info = db::loadSimulation(p, id);
    s.parameters = flattenStudy(s.info.study_json);
    s.wearMaps = db::loadWearMaps(p, id);
    for (const auto& m : s.wearMaps)
      if (m.surface == "socket") {
        s.quadrantMax_m = quadrantMaxDepth_m(m);
        break;
      }
    if (s.info.status == QLatin1String("done")) {
      try {
        cycles.push_back({id, s.info.scheme_key, sim::lastCrankCycle(db::loadSimulationChannels(p, id))});
      } catch (const std::exception& e) {
        out.notes << QObject::tr("simulation %1: %2").arg(id).arg(QString::fromStdString(e.what()));
      }
    } else {
      out.notes << QObject::tr("simulation %1 is %2: no curve").arg(id).arg(s.info.status);
    }
    out.simulations.push_back(std::move(s));
  }
  std::stable_sort(out.simulations.begin(), out.simulations.end(), [](const SimulationPart& a, const SimulationPart& b) {
    return a.info.scheme_key < b.info.scheme_key;
  });
  std::stable_sort(cycles.begin(), cycles.end(), [](const Cycle& a, const Cycle& b) { return a.scheme < b.scheme; });
  if (!out.simulations.empty()) out.crankSpeed_rpm = studySpeedRpm(out.simulations.front().info.study_json);
  const double omega = out.crankSpeed_rpm * 2.0 * std::numbers::pi / 60.0;

  // The reference: the scheme 0 simulation if the comparison has one, else the closed form.
  const Cycle* ideal = nullptr;
  for (const Cycle& c : cycles)
    if (c.scheme == QLatin1String("0")) ideal = &c;
  Series ref;
  ref.kind = QStringLiteral("ideal");
  ref.schemeKey = QStringLiteral("0");
  ref.colour = schemeColour(ref.schemeKey);
  ref.dashed = true;
  if (ideal) {
    ref.id = ideal->id;
    ref.label = QObject::tr("Scheme 0 ideal (sim %1)").arg(ideal->id);
    ref.angle_deg = ideal->cycle.angle_deg;
    ref.accel_mps2 = ideal->cycle.accel_mps2;
  } else {
    ref.label = QObject::tr("Ideal (closed form)");
    ref.angle_deg = sim::crankGrid_deg(720);
    std::vector<double> rad;
    for (double d : ref.angle_deg) rad.push_back(d * std::numbers::pi / 180.0);
    ref.accel_mps2 = db::idealJointAcceleration(rad, omega);
  }
  auto idealAt = [&](const std::vector<double>& grid_deg) {
    if (ideal) return sim::sampleAtAngles(ideal->cycle.angle_deg, ideal->cycle.accel_mps2, grid_deg);
    std::vector<double> rad;
    for (double d : grid_deg) rad.push_back(d * std::numbers::pi / 180.0);
    return db::idealJointAcceleration(rad, omega);
  };
  out.accel.push_back(ref);

  std::vector<StatisticsRow> computed;
  const Series* measuredSeries = nullptr;
  if (experimentId > 0) {
    MeasuredPart m;
    m.info = db::loadExperiment(p, experimentId);
    m.trials = db::listTrials(p, experimentId);
    m.wear = db::listWearMeasurements(p, experimentId);
    {
      QSqlQuery q(p.db());
      q.prepare(QStringLiteral("SELECT data_json FROM wear_measurements WHERE experiment_id = ? AND kind = 'regions' "
                               "ORDER BY id"));
      q.addBindValue(experimentId);
      if (q.exec())
        while (q.next()) {
          const QJsonArray regions = QJsonDocument::fromJson(q.value(0).toString().toUtf8()).object()["regions"].toArray();
          for (const QJsonValue& r : regions) {
            const QJsonObject o = r.toObject();
            for (int k = 0; k < 4; ++k)
              if (std::abs(o["from_deg"].toDouble() - 90.0 * k) < 1e-6 &&
                  std::abs(o["to_deg"].toDouble() - 90.0 * (k + 1)) < 1e-6)
                m.quadrantMax_m[k] = o["max_depth_m"].toDouble();
          }
        }
    }
    for (const auto& w : m.wear)
      if (!(m.maxDepth_m >= w.max_depth_m)) m.maxDepth_m = w.max_depth_m;
    try {
      const signal::TrimOptions trim;
      const db::ExperimentCurve ec = db::experimentCurve(p, experimentId, "accel_x_mps2", 360, trim);
      m.processing << ec.notes;
      m.processing << QObject::tr("trimming: start/stop removed where the crank speed leaves %1 % of its median "
                                  "(centred difference over %2 s)")
                          .arg(100.0 * trim.speed_tolerance)
                          .arg(trim.speed_window_s);
      m.processing << QObject::tr("averaging: each trial resampled onto 360 points per crank revolution and averaged "
                                  "over its complete cycles; then %1 trial means averaged with equal weight; the "
                                  "band is the standard deviation between trials; mean steady crank speed %2 rad/s")
                          .arg(ec.average.curves)
                          .arg(ec.steady_speed_radps, 0, 'g', 6);
      Series s;
      s.kind = QStringLiteral("experiment");
      s.schemeKey = ec.scheme;
      s.id = experimentId;
      s.label = QObject::tr("Measured, %1 trials").arg(ec.average.curves);
      s.colour = schemeColour(ec.scheme, true);
      for (double a : ec.average.angle_rad) s.angle_deg.push_back(a * 180.0 / std::numbers::pi);
      s.accel_mps2 = ec.average.mean;
      s.spread_mps2 = ec.average.stddev;
      computed.push_back({ec.scheme, QStringLiteral("experiment %1").arg(experimentId), ec.stats});
      out.accel.push_back(std::move(s));
      measuredSeries = &out.accel.back();
    } catch (const std::exception& e) {
      out.notes << QObject::tr("experiment %1: %2").arg(experimentId).arg(QString::fromStdString(e.what()));
    }
    out.measured = std::move(m);
  }

  const Series measuredCopy = measuredSeries ? *measuredSeries : Series{};
  const bool hasMeasured = measuredSeries != nullptr;
  measuredSeries = nullptr;  // out.accel grows below
  for (const Cycle& c : cycles) {
    const std::vector<double> idealHere = idealAt(c.cycle.angle_deg);
    computed.push_back({c.scheme, QStringLiteral("simulation %1").arg(c.id),
                        signal::computeCurveStatistics(c.cycle.accel_mps2, &idealHere)});
    if (&c == ideal) continue;
    Series s;
    s.kind = QStringLiteral("simulation");
    s.schemeKey = c.scheme;
    s.id = c.id;
    s.label = QObject::tr("Scheme %1 (sim %2)").arg(c.scheme).arg(c.id);
    s.colour = schemeColour(c.scheme);
    s.angle_deg = c.cycle.angle_deg;
    s.accel_mps2 = c.cycle.accel_mps2;
    Series r;
    r.kind = QStringLiteral("residual");
    r.schemeKey = c.scheme;
    r.id = c.id;
    r.colour = s.colour;
    if (hasMeasured) {
      r.label = QObject::tr("measured − sim %1").arg(c.id);
      r.angle_deg = measuredCopy.angle_deg;
      const auto simHere = sim::sampleAtAngles(s.angle_deg, s.accel_mps2, r.angle_deg);
      for (size_t k = 0; k < simHere.size(); ++k) r.accel_mps2.push_back(measuredCopy.accel_mps2[k] - simHere[k]);
    } else {
      r.label = QObject::tr("sim %1 − reference").arg(c.id);
      r.angle_deg = s.angle_deg;
      for (size_t k = 0; k < idealHere.size(); ++k) r.accel_mps2.push_back(s.accel_mps2[k] - idealHere[k]);
    }
    out.residuals.push_back(std::move(r));
    out.accel.push_back(std::move(s));
  }

  // Table 7: the rows stored with the comparison, else the ones computed here.
  const QJsonArray storedRows = stored.value("rows").toArray();
  if (!storedRows.isEmpty()) {
    out.rowsFromDatabase = true;
    for (const QJsonValue& v : storedRows) {
      const QJsonObject o = v.toObject();
      StatisticsRow r;
      r.scheme = o.value("scheme").toString();
      r.source = o.value("source").toString();
      r.stats.max_mps2 = jsonNumber(o, "max_mps2");
      r.stats.min_mps2 = jsonNumber(o, "min_mps2");
      r.stats.mean_abs_mps2 = jsonNumber(o, "mean_abs_mps2");
      r.stats.rms_mps2 = jsonNumber(o, "rms_mps2");
      r.stats.msd_from_ideal_m2ps4 = jsonNumber(o, "msd_from_ideal_m2ps4");
      out.rows.push_back(r);
    }
  } else {
    out.rows = computed;
    out.notes << QObject::tr("the comparison stored no statistics: the table is computed from the stored curves");
  }
  // % changes: measured -> simulation of the same scheme; between consecutive clearance schemes of one source kind.
  for (size_t i = 0; i < out.rows.size(); ++i) {
    if (!out.rows[i].source.startsWith(QLatin1String("experiment"))) continue;
    for (size_t j = 0; j < out.rows.size(); ++j)
      if (out.rows[j].source.startsWith(QLatin1String("simulation")) && out.rows[j].scheme == out.rows[i].scheme)
        out.changes.push_back({i, j});
  }
  for (size_t i = 0; i + 1 < out.rows.size(); ++i) {
    const auto kind = [&](size_t k) { return out.rows[k].source.section(QLatin1Char(' '), 0, 0); };
    if (kind(i) == kind(i + 1) && out.rows[i].scheme != QLatin1String("0") && out.rows[i].scheme != out.rows[i + 1].scheme)
      out.changes.push_back({i, i + 1});
  }

  out.loopClosure = findLoopClosure(stored);
  return out;
}

}  // namespace jw::report
