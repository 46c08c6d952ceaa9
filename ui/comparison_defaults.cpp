#include "ui/comparison_defaults.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <map>

#include "db/project_items.h"

namespace jw::ui {

ComparisonSelection defaultComparisonSelection(const DefaultCandidates& items) {
  // The newest finished run of each scheme of the reference study (the list is oldest first).
  std::map<QString, qint64> latest;
  for (const DefaultCandidate& s : items.simulations) {
    if (!s.done || (items.referenceStudyId != 0 && s.studyId != items.referenceStudyId)) continue;
    latest[s.schemeKey] = s.id;
  }
  ComparisonSelection sel;
  if (!items.experiments.empty()) {
    // Measured against the model of the same joint: its scheme's run alone. The
    // other schemes (Scheme 1's impacts are ten times larger) would set the scale.
    const DefaultCandidate& e = items.experiments.back();
    sel.experimentId = e.id;
    const auto it = latest.find(e.schemeKey);
    if (!e.schemeKey.isEmpty() && it != latest.end()) sel.simulationIds.push_back(it->second);
    return sel;
  }
  const auto two = latest.find(QStringLiteral("2")), three = latest.find(QStringLiteral("3"));
  if (two != latest.end() && three != latest.end()) {
    sel.simulationIds = {two->second, three->second};
    return sel;
  }
  for (const auto& [key, id] : latest) sel.simulationIds.push_back(id);
  return sel;
}

DefaultCandidates readDefaultCandidates(db::Project& p) {
  DefaultCandidates c;
  const auto studies = db::listItems(p, db::ItemKind::Study);
  c.referenceStudyId = studies.empty() ? 0 : studies.front().id;
  for (const auto& s : db::listItems(p, db::ItemKind::Simulation)) {
    const db::SimulationInfo info = db::loadSimulation(p, s.id);
    c.simulations.push_back({s.id, info.scheme_key, info.study_id, info.status == QLatin1String("done")});
  }
  for (const auto& e : db::listItems(p, db::ItemKind::Experiment)) {
    const db::ExperimentInfo info = db::loadExperiment(p, e.id);
    QString scheme = info.scheme;
    if (scheme.isEmpty())  // an experiment set up by hand: the files' "# scheme:" line, if any
      scheme = QJsonDocument::fromJson(info.metadata_json).object().value(QStringLiteral("scheme")).toString();
    c.experiments.push_back({e.id, scheme.trimmed(), 0, true});
  }
  return c;
}

ComparisonSelection defaultSelection(db::Project& p) { return defaultComparisonSelection(readDefaultCandidates(p)); }

}  // namespace jw::ui
