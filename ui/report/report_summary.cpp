#include "ui/report/report_summary.h"

#include <QJsonArray>
#include <QJsonObject>

#include <algorithm>

namespace jw::report {

namespace {

// Within this many noise floors after the fitted effects, the sentence says "matches": the
// trial-to-trial spread is what a second rig run would differ by.
constexpr double kMatchWithinNoiseFloors = 2.0;

double number(const QJsonObject& o, const char* key) {
  const QJsonValue v = o.value(QLatin1String(key));
  return v.isDouble() ? v.toDouble() : NAN;
}

QString simName(const SimulationPart& s) { return QStringLiteral("sim %1 (scheme %2)").arg(s.info.id).arg(s.info.scheme_key); }

QString joinWords(const QStringList& items) {
  if (items.size() <= 1) return items.join(QString());
  return QStringList(items.mid(0, items.size() - 1)).join(QStringLiteral(", ")) + QObject::tr(" and ") + items.back();
}

QString micrometres(double m) { return QString::number(m * 1e6, 'g', 3); }

}  // namespace

ReportSummary summarise(const ReportData& d) {
  ReportSummary s;
  QStringList studies;
  for (const SimulationPart& p : d.simulations) {
    if (!p.studyName.isEmpty() && !studies.contains(p.studyName)) studies << p.studyName;
    s.simulations << QStringLiteral("sim %1: %2").arg(p.info.id).arg(p.info.name);
    if (!s.schemes.contains(p.info.scheme_key)) s.schemes << p.info.scheme_key;
  }
  s.rig = studies.join(QStringLiteral("; "));
  if (d.measured) {
    const auto& m = *d.measured;
    s.measured = true;
    s.measuredScheme = m.info.scheme;
    if (s.rig.isEmpty()) s.rig = m.info.rig;
    s.experiment = QObject::tr("%1 \"%2\" (scheme %3, rig %4, %5)").arg(m.info.id).arg(m.info.name, m.info.scheme, m.info.rig, m.info.date);
    for (const auto& t : m.trials) s.trials << QObject::tr("trial %1: %2").arg(t.number).arg(t.source_file);
    s.measuredQuadrantMax_m = m.quadrantMax_m;
    s.measuredMax_m = m.maxDepth_m;
    if (!std::isfinite(s.measuredMax_m))
      for (double q : m.quadrantMax_m)
        if (std::isfinite(q) && !(s.measuredMax_m >= q)) s.measuredMax_m = q;
  }
  s.comparison = QStringLiteral("%1 \"%2\"").arg(d.comparisonId).arg(d.comparisonName);
  s.comparisonSaved = d.comparisonCreated;
  s.reportGenerated = d.generated.toString(Qt::ISODate);

  for (const Series& r : d.residuals)
    s.residuals.push_back({QStringLiteral("sim %1 (scheme %2)").arg(r.id).arg(r.schemeKey), r.schemeKey, r.rms_mps2});

  for (const auto& c : d.changes) {
    SummaryChange sc;
    sc.coating = c.kind == signal::StatisticsChange::Kind::Coating;
    sc.text = QString::fromStdString(signal::describeChange(c));
    if (c.from < d.rows.size()) sc.sourceKind = d.rows[c.from].source.section(QLatin1Char(' '), 0, 0);
    sc.msd_percent = c.percent.msd_from_ideal_m2ps4;
    sc.paperMsd_percent = c.paper_msd_percent;
    s.changes.push_back(sc);
  }

  if (!d.loopClosure.isEmpty()) {
    const QJsonObject& lc = d.loopClosure;
    SummaryLoopClosure l;
    l.schemeKey = lc.value("input").toObject().value("scheme").toString();
    if (l.schemeKey.isEmpty()) l.schemeKey = s.measuredScheme;  // the analysis runs against the experiment's scheme
    l.rmsBefore_mps2 = number(lc, "rms_before_mps2");
    l.rmsAfter_mps2 = number(lc, "rms_after_mps2");
    l.noiseFloor_mps2 = number(lc, "noise_floor_mps2");
    for (const QJsonValue& v : lc.value("effects").toArray()) {
      const QJsonObject e = v.toObject();
      l.effects.push_back({e.value("id").toString(), e.value("variant").toString(), number(e, "explained_fraction")});
    }
    for (const QJsonValue& v : lc.value("unexplained").toArray()) l.unexplained << v.toObject().value("description").toString();
    s.loopClosure = l;
  }

  for (const SimulationPart& p : d.simulations)
    if (p.socketMap >= 0) s.wear.push_back({simName(p), p.info.scheme_key, p.maxDepth_m, p.quadrantMax_m});
  return s;
}

QString effectInWords(const QString& id) {
  static const std::pair<const char*, const char*> words[] = {
      {"drive_speed_ripple", "a drive speed ripple"}, {"guide_friction", "guide friction"},
      {"sensor_resonance", "a sensor resonance"},     {"base_vibration", "base vibration"},
      {"sensor_misalignment", "a sensor misalignment"}, {"geometry_error", "a geometry error"},
      {"mass_error", "a mass error"}};
  for (const auto& [key, text] : words)
    if (id == QLatin1String(key)) return QObject::tr(text);
  return QString(id).replace(QLatin1Char('_'), QLatin1Char(' '));
}

QString verdictSentence(const ReportSummary& s) {
  QStringList clauses;
  auto who = [](const QString& scheme) {
    return scheme.isEmpty() ? QObject::tr("the simulation") : QObject::tr("Scheme %1 simulation").arg(scheme);
  };

  // How close the model is to the rig: the loop closure's "after", else the plain residual.
  const double ratio = s.loopClosure ? s.loopClosure->afterOverNoise() : NAN;
  if (std::isfinite(ratio)) {
    QStringList effects;
    for (const auto& e : s.loopClosure->effects) effects << effectInWords(e.id);
    const QString r = QString::number(ratio, 'f', 1);
    const QString subject = who(s.loopClosure->schemeKey);
    if (ratio <= kMatchWithinNoiseFloors)
      clauses << (effects.isEmpty()
                      ? QObject::tr("%1 matches the rig within %2 x the noise floor with no effect added").arg(subject, r)
                      : QObject::tr("%1 matches the rig within %2 x the noise floor after adding %3")
                            .arg(subject, r, joinWords(effects)));
    else
      clauses << (effects.isEmpty()
                      ? QObject::tr("%1 stays %2 x the noise floor from the rig and no tested effect explains the rest")
                            .arg(subject, r)
                      : QObject::tr("%1 is still %2 x the noise floor from the rig after adding %3")
                            .arg(subject, r, joinWords(effects)));
  } else if (s.measured && !s.residuals.empty()) {
    // The simulation of the measured scheme, else the closest one.
    const SummaryResidual* best = nullptr;
    for (const auto& r : s.residuals) {
      if (!std::isfinite(r.rms_mps2)) continue;
      const bool ofScheme = r.schemeKey == s.measuredScheme, bestOfScheme = best && best->schemeKey == s.measuredScheme;
      if (!best || (ofScheme && !bestOfScheme) || (ofScheme == bestOfScheme && r.rms_mps2 < best->rms_mps2)) best = &r;
    }
    if (best)
      clauses << QObject::tr("%1 differs from the rig by %2 m/s² RMS")
                     .arg(who(best->schemeKey), QString::number(best->rms_mps2, 'g', 3));
  } else if (!s.measured && !s.residuals.empty()) {
    clauses << QObject::tr("the simulations are compared without rig data");
  }

  // The coating's effect on the MSD (the paper's Table 7 headline).
  for (const auto& c : s.changes) {
    if (!c.coating || !std::isfinite(c.msd_percent)) continue;
    const QString kind = c.sourceKind == QLatin1String("experiment") ? QObject::tr("measured ")
                         : c.sourceKind == QLatin1String("simulation") ? QObject::tr("simulated ")
                                                                       : QString();
    QString t = QObject::tr("the coating %1 the %2MSD by %3 %")
                    .arg(c.msd_percent < 0 ? QObject::tr("cuts") : QObject::tr("raises"), kind,
                         QString::number(std::abs(c.msd_percent), 'f', 1));
    if (std::isfinite(c.paperMsd_percent)) t += QObject::tr(" (paper %1 %)").arg(QString::number(std::abs(c.paperMsd_percent), 'f', 2));
    clauses << t;
    break;
  }

  // Wear: the prediction of the measured scheme (else the first) against the rig's deepest quadrant.
  const SummaryWear* wear = nullptr;
  for (const auto& w : s.wear)
    if (std::isfinite(w.max_m) && (!wear || (w.schemeKey == s.measuredScheme && wear->schemeKey != s.measuredScheme))) wear = &w;
  if (wear) {
    if (std::isfinite(s.measuredMax_m))
      clauses << QObject::tr("the predicted maximum wear depth (scheme %1) is %2 µm against %3 µm measured")
                     .arg(wear->schemeKey, micrometres(wear->max_m), micrometres(s.measuredMax_m));
    else
      clauses << QObject::tr("the predicted maximum wear depth (scheme %1) is %2 µm").arg(wear->schemeKey, micrometres(wear->max_m));
  }

  if (clauses.isEmpty()) return QObject::tr("The comparison holds no result to judge.");
  QString sentence = clauses.join(QStringLiteral("; ")) + QLatin1Char('.');
  sentence[0] = sentence[0].toUpper();
  return sentence;
}

}  // namespace jw::report
