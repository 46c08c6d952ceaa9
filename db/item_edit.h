#pragma once
// Rename and delete of project items (studies, experiments, simulations,
// comparisons, sweeps, reports), with undo of a deletion until the project is
// closed.
//
// What a deletion takes with it:
//  - always, the item's own parts: a study's scheme list; an experiment's
//    trials, their channels and its wear measurements; a simulation's channels,
//    wear maps and comparison links; a comparison's links; a sweep's runs and
//    the simulations it ran (tagged with its id or linked from a run);
//  - with withDependents only (else DependentsError, nothing changed): the
//    simulations and sweeps of a study; the comparisons of an experiment; and
//    for a simulation, the comparisons that show it (they drop it; one left
//    with no simulation is deleted) and the sweep run it is the result of
//    (handed back to "pending", so resuming the sweep runs it again).
//  - a report of a deleted comparison stays, no longer linked (comparison_id NULL).
// So no row is left referring to a deleted row. Undo needs no schema: the
// ticket holds every deleted row and every changed row as it was, in memory.
#include <QString>
#include <QStringList>
#include <QVariantList>
#include <vector>

#include "db/project.h"
#include "db/project_items.h"

namespace jw::db {

// The deletion would delete or change other items; what() is the question for
// the user: "study 1 has 4 simulations and 1 sweep; delete them too?".
struct DependentsError : DbError {
  using DbError::DbError;
};

// Rows of one table as they were before the deletion, in the table's column order.
struct RowSnapshot {
  QString table;
  QStringList columns;  // "rowid" first for a table without an INTEGER PRIMARY KEY
  int key = 0;          // index in columns of the row's rowid (its id)
  std::vector<QVariantList> rows;
};

struct DeleteTicket {
  QString project_path;  // undo refuses another project
  ItemKind kind = ItemKind::Study;
  qint64 id = 0;
  QString summary;                   // "deleted study 1 with 4 simulations and 1 sweep"
  std::vector<RowSnapshot> deleted;  // parents first
  std::vector<RowSnapshot> changed;  // rows that were updated (links cleared, sweep runs reset)
  bool empty() const { return deleted.empty(); }
};

// Sets the item's name (trimmed); throws DbError for an empty name or a missing item.
void renameItem(Project& project, ItemKind kind, qint64 id, const QString& name);

// The question deleteItem(..., false) would refuse with, or "" when the item
// has no dependents (for asking before deleting).
QString deleteDependents(Project& project, ItemKind kind, qint64 id);

// Deletes the item and what goes with it (above) in one transaction. Throws
// DependentsError when it has dependents and !withDependents, DbError for a
// missing item; nothing is changed then.
DeleteTicket deleteItem(Project& project, ItemKind kind, qint64 id, bool withDependents);

// Puts back every row of the ticket exactly (same ids, text, blobs) in one
// transaction. Throws DbError, restoring nothing, if an id has been taken by a
// newer row since or a changed row is gone.
void undoDelete(Project& project, const DeleteTicket& ticket);

}  // namespace jw::db
