#pragma once
// Comparisons (an experiment against simulations, with the statistics
// computed) and reports, written in one transaction each.
#include <QByteArray>
#include <QString>

#include <string>
#include <vector>

#include "core/analysis/explain.h"
#include "core/signal/accel_statistics.h"
#include "db/project.h"

namespace jw::db {

// experiment_id 0 = none. statistics_json: the computed table, as the caller formats it.
qint64 addComparison(Project& project, const QString& name, qint64 experiment_id,
                     const std::vector<qint64>& simulation_ids, const QByteArray& statistics_json);
std::vector<qint64> comparisonSimulations(Project& project, qint64 comparison_id);

// The statistics_json a comparison is stored with: the Table-7 rows, the table as text and
// the view it was saved in ({"rows": [...], "table_text": ..., "view": {from_deg, to_deg, tab}}).
QByteArray comparisonStatisticsDocument(const std::vector<signal::StatisticsRow>& rows, const std::string& tableText,
                                        double fromDeg = 0.0, double toDeg = 360.0, int tab = 0);

struct ComparisonInfo {
  qint64 id = 0, experiment_id = 0;
  QString name;
  QByteArray statistics_json;
  std::vector<qint64> simulation_ids;
};
ComparisonInfo loadComparison(Project& project, qint64 comparison_id);  // throws DbError if absent

// The loop-closure analysis (core/analysis/explain) stored in the comparison's
// statistics_json["loop_closure"], the other keys kept; one transaction.
// report_json must be a JSON object (ExplainReport::toJson, plus provenance).
void storeLoopClosure(Project& project, qint64 comparison_id, const QByteArray& report_json);

// What explain needs to run on a comparison: the study (stored study and its
// scheme when the study still exists, else the simulation's resolved study),
// and the experiment's trials as the analysis reads them.
struct LoopClosureInput {
  std::string study_json;
  int scheme = 0;  // the scheme of study_json to explain against
  qint64 simulation_id = 0, experiment_id = 0;
  QString scheme_key, simulation_name, experiment_name;
  std::vector<analysis::MeasuredTrial> trials;
};
// simulation_id 0 picks the comparison's simulation of the experiment's scheme
// (else its last non-reference one). Throws DbError naming what is missing.
LoopClosureInput loopClosureInput(Project& project, qint64 comparison_id, qint64 simulation_id = 0,
                                  const std::string& channel = "accel_x_mps2");
// The same for an experiment and a simulation (a comparison not stored yet).
LoopClosureInput loopClosureInputFor(Project& project, qint64 experiment_id, qint64 simulation_id,
                                     const std::string& channel = "accel_x_mps2");
std::vector<analysis::MeasuredTrial> experimentTrials(Project& project, qint64 experiment_id,
                                                      const std::string& channel = "accel_x_mps2");

qint64 addReport(Project& project, const QString& name, qint64 comparison_id, const QString& format,
                 const QByteArray& content);

}  // namespace jw::db
