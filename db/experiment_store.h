#pragma once
// Experiment setup: the record of a rig experiment (name, rig, scheme, date,
// operator, notes) created before its data is imported, or edited after. Every
// field is checked first; a refused setup names its field and changes nothing.
#include <QString>

#include <optional>
#include <utility>

#include "db/project.h"
#include "db/project_items.h"

namespace jw::db {

// The first field of `setup` that is not acceptable, and why: ("name", "must not be
// empty"), ("date", "must be a date as YYYY-MM-DD"), ("scheme", "no stored study has
// scheme '7'"). Scheme "" means not stated. With `stored`, fields equal to its are not
// checked (an imported date in another format does not block editing the notes).
std::optional<std::pair<QString, QString>> checkExperimentSetup(Project& project, const ExperimentInfo& setup,
                                                                const ExperimentInfo* stored = nullptr);

// Creates an empty experiment (no trials yet); throws DbError naming the field.
qint64 addExperiment(Project& project, const ExperimentInfo& setup);
// Replaces the setup fields of experiment setup.id (trials and metadata stay); one
// statement; throws DbError naming a changed field that is not acceptable, or if the
// experiment does not exist.
void updateExperimentSetup(Project& project, const ExperimentInfo& setup);

}  // namespace jw::db
