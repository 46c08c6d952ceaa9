#pragma once
// Comparisons (an experiment against simulations, with the statistics
// computed) and reports, written in one transaction each.
#include <QByteArray>
#include <QString>

#include <vector>

#include "db/project.h"

namespace jw::db {

// experiment_id 0 = none. statistics_json: the computed table, as the caller formats it.
qint64 addComparison(Project& project, const QString& name, qint64 experiment_id,
                     const std::vector<qint64>& simulation_ids, const QByteArray& statistics_json);
std::vector<qint64> comparisonSimulations(Project& project, qint64 comparison_id);

qint64 addReport(Project& project, const QString& name, qint64 comparison_id, const QString& format,
                 const QByteArray& content);

}  // namespace jw::db
