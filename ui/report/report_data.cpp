#include "ui/report/report_data.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QSqlQuery>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "db/comparison_store.h"
#include "db/experiment_statistics.h"
#include "ui/comparison_data.h"
#include "ui/report/wear_render.h"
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

std::vector<ParameterRow> parameterTable(const std::vector<std::vector<Parameter>>& perStudy, bool onlyDiffering) {
  const std::size_t n = perStudy.size();
  std::map<QString, ParameterRow> byPath;  // sorted by path
  for (std::size_t i = 0; i < n; ++i)
    for (const Parameter& p : perStudy[i]) {
      ParameterRow& r = byPath[p.path];
      r.path = p.path;
      if (r.unit.isEmpty()) r.unit = p.unit;
      r.values.resize(n);
      r.values[i] = p.value;
    }
  std::vector<ParameterRow> out;
  for (auto& [path, r] : byPath) {
    r.values.resize(n);
    r.differs = std::any_of(r.values.begin(), r.values.end(), [&](const QString& v) { return v != r.values.front(); });
    if (!onlyDiffering || r.differs) out.push_back(std::move(r));
  }
  return out;
}

ReportData gatherReport(db::Project& p, qint64 comparisonId) {
  ReportData out;
  out.comparisonId = comparisonId;
  out.projectPath = p.path();
  out.generated = QDateTime::currentDateTime();
  out.engineVersion = QString::fromLatin1(jw::kVersion);

  qint64 experimentId = 0;
  QJsonObject stored;
  QByteArray storedText;
  {
    QSqlQuery q(p.db());
    q.prepare(QStringLiteral(
        "SELECT name, ifnull(experiment_id, 0), statistics_json, created_at, notes FROM comparisons WHERE id = ?"));
    q.addBindValue(comparisonId);
    if (!q.exec() || !q.next()) throw db::DbError("no comparison " + std::to_string(comparisonId) + " in the project");
    out.comparisonName = q.value(0).toString();
    experimentId = q.value(1).toLongLong();
    storedText = q.value(2).toString().toUtf8();
    stored = QJsonDocument::fromJson(storedText).object();
    out.comparisonCreated = q.value(3).toString();
    out.comparisonNotes = q.value(4).toString();
  }

  // Simulations: what ran (study, engine, solver settings) and their wear maps, in scheme order.
  for (qint64 id : db::comparisonSimulations(p, comparisonId)) {
    SimulationPart s;
    s.info = db::loadSimulation(p, id);
    s.parameters = flattenStudy(s.info.study_json);
    s.studyName = QJsonDocument::fromJson(s.info.study_json).object().value("name").toString();
    s.wearMaps = db::loadWearMaps(p, id);
    out.simulations.push_back(std::move(s));
  }
  std::stable_sort(out.simulations.begin(), out.simulations.end(), [](const SimulationPart& a, const SimulationPart& b) {
    return a.info.scheme_key < b.info.scheme_key;
  });

  // The curves, residuals and computed Table-7 rows are the comparison view's (one implementation).
  ui::ComparisonSelection sel;
  sel.experimentId = experimentId;
  for (const auto& s : out.simulations) sel.simulationIds.push_back(s.info.id);
  const ui::ComparisonData shown = ui::buildComparison(p, sel);
  out.crankSpeed_rpm = shown.crankSpeed_rpm;
  out.notes << shown.notes;
  // The socket map each simulation shows in the comparison (its quadrants computed there).
  for (const ui::ShellWearMap& m : shown.shellMaps)
    for (SimulationPart& s : out.simulations) {
      if (s.info.id != m.simulationId) continue;
      for (std::size_t i = 0; i < s.wearMaps.size() && s.socketMap < 0; ++i)
        if (s.wearMaps[i].name == m.map.name && s.wearMaps[i].surface == m.map.surface) s.socketMap = static_cast<int>(i);
      s.quadrantMax_m = m.quadrantMax_m;
      s.maxDepth_m = maxDepth_m(m.map);
    }
  const ui::SourceCurves* measuredCurve = nullptr;
  // Short legend labels: a printed legend has less room than the view's.
  std::vector<const ui::SourceCurves*> simCurves;  // the residuals' simulations, in order
  for (const ui::SourceCurves& c : shown.sources) {
    QString label = c.label;
    if (c.kind == QLatin1String("experiment")) {
      measuredCurve = &c;
      label = QObject::tr("Measured, %1 trials").arg(c.trialsAveraged);
    } else if (c.kind == QLatin1String("simulation")) {
      label = QObject::tr("Scheme %1 (sim %2)").arg(c.schemeKey).arg(c.id);
      simCurves.push_back(&c);
    }
    out.accel.push_back({label, c.kind, c.schemeKey, c.id, c.colour, c.dashed, c.angle_deg, c.accel_mps2,
                         c.accelSpread_mps2});
  }
  for (std::size_t k = 0; k < shown.residuals.size(); ++k) {  // one per simulation curve, in order
    const ui::ResidualCurve& r = shown.residuals[k];
    const ui::SourceCurves* sim = k < simCurves.size() ? simCurves[k] : nullptr;
    const QString simLabel = sim ? QObject::tr("sim %1").arg(sim->id) : QString();
    const QString label =
        sim ? (measuredCurve ? QObject::tr("measured − %1") : QObject::tr("%1 − reference")).arg(simLabel) : r.label;
    Series res{label, QStringLiteral("residual"), sim ? sim->schemeKey : QString(), sim ? sim->id : 0, r.colour, false,
               r.angle_deg, r.residual_mps2, {}};
    res.rms_mps2 = signal::computeCurveStatistics(r.residual_mps2, nullptr).rms_mps2;
    out.residuals.push_back(std::move(res));
  }
  std::vector<StatisticsRow> computed;
  for (const auto& r : shown.rows)
    computed.push_back({QString::fromStdString(r.scheme), QString::fromStdString(r.source), r.stats});

  if (experimentId > 0) {
    MeasuredPart m;
    m.info = db::loadExperiment(p, experimentId);
    m.trials = db::listTrials(p, experimentId);
    m.wear = db::listWearMeasurements(p, experimentId);
    m.quadrantMax_m = shown.measuredQuadrantMax_m;  // buildComparison read them
    for (const auto& w : m.wear)
      if (!(m.maxDepth_m >= w.max_depth_m)) m.maxDepth_m = w.max_depth_m;
    if (measuredCurve) {
      const signal::TrimOptions trim;  // what experimentCurve uses
      m.processing << measuredCurve->processingNotes;
      m.processing << QObject::tr("trimming: start/stop removed where the crank speed leaves %1 % of its median "
                                  "(centred difference over %2 s)")
                          .arg(100.0 * trim.speed_tolerance)
                          .arg(trim.speed_window_s);
      m.processing << QObject::tr("averaging: each trial resampled onto 360 points per crank revolution and averaged "
                                  "over its complete cycles; then %1 trial means averaged with equal weight; the "
                                  "band is the standard deviation between trials; mean steady crank speed %2 rad/s")
                          .arg(measuredCurve->trialsAveraged)
                          .arg(measuredCurve->steadySpeed_radps, 0, 'g', 6);
    }
    out.measured = std::move(m);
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
  // % changes: the workbench's rule (coating 2 -> 3, measured -> simulation), on whichever rows are shown.
  out.referenceRig = shown.referenceRig;
  std::vector<signal::StatisticsRow> coreRows;
  for (const auto& r : out.rows) coreRows.push_back({r.scheme.toStdString(), r.source.toStdString(), r.stats});
  out.changes = signal::tableChanges(coreRows, out.referenceRig);

  out.loopClosure = findLoopClosure(stored);
  // The before/after curves (core's format, read by core): a damaged block costs the charts, not the report.
  if (!out.loopClosure.isEmpty()) {
    try {
      const nlohmann::json all = nlohmann::json::parse(storedText.toStdString());
      const nlohmann::json* lc = nullptr;
      if (all.contains("rms_before_mps2")) lc = &all;
      for (const char* k : {"loop_closure", "explain"})
        if (!lc && all.contains(k) && all[k].is_object() && all[k].contains("rms_before_mps2")) lc = &all[k];
      if (lc && lc->contains("curves")) out.loopClosureCurves = analysis::LoopClosureCurves::fromJson((*lc)["curves"]);
    } catch (const std::exception& e) {
      out.notes << QObject::tr("the loop-closure curves could not be read: %1").arg(QString::fromStdString(e.what()));
    }
  }
  return out;
}

}  // namespace jw::report
