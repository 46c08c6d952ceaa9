#include "db/item_edit.h"

#include <QFileInfo>
#include <QSqlQuery>
#include <functional>
#include <map>
#include <set>

#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

namespace {

using IdSet = std::set<qint64>;

// The tables and foreign keys as the file's own schema states them (checked
// against JointWear's on open), so a table added by a later schema step is
// covered by the cascade without a change here.
struct ForeignKey {
  QString child, column, parent, parent_column, on_delete;
};
struct Schema {
  QStringList tables;  // parents before children
  std::vector<ForeignKey> fks;
  std::map<QString, QStringList> columns;  // snapshot columns, "rowid" first where the table has no INTEGER PRIMARY KEY
  std::map<QString, int> key;              // index of the rowid in columns
};

QString quoted(const QString& name) {
  return QLatin1Char('"') + QString(name).replace('"', QStringLiteral("\"\"")) + '"';
}

// Ids are integers read from the file: inlined, so no bound-parameter limit applies.
QString idList(const IdSet& ids) {
  QStringList s;
  for (qint64 id : ids) s << QString::number(id);
  return s.join(',');
}

IdSet selectIds(const QSqlDatabase& d, const QString& sql) {
  IdSet out;
  QSqlQuery q = exec(d, sql);
  while (q.next()) out.insert(q.value(0).toLongLong());
  return out;
}

Schema readSchema(const QSqlDatabase& d) {
  Schema s;
  QStringList all;
  QSqlQuery t =
      exec(d, QStringLiteral("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' "
                             "ORDER BY name"));
  while (t.next()) all << t.value(0).toString();
  std::map<QString, QStringList> parents;
  for (const QString& table : all) {
    QSqlQuery f = exec(
        d, QStringLiteral("SELECT \"table\", \"from\", \"to\", on_delete FROM pragma_foreign_key_list(?)"), {table});
    while (f.next()) {
      s.fks.push_back({table, f.value(1).toString(), f.value(0).toString(), f.value(2).toString(),
                       f.value(3).toString().toUpper()});
      if (f.value(0).toString() != table) parents[table] << f.value(0).toString();
    }
    QStringList cols, pk;
    QString pkType;
    QSqlQuery c = exec(d, QStringLiteral("SELECT name, type, pk FROM pragma_table_info(?) ORDER BY cid"), {table});
    while (c.next()) {
      cols << c.value(0).toString();
      if (c.value(2).toInt() > 0) {
        pk << c.value(0).toString();
        pkType = c.value(1).toString();
      }
    }
    if (pk.size() == 1 && pkType.compare(QLatin1String("INTEGER"), Qt::CaseInsensitive) == 0) {
      s.key[table] = static_cast<int>(cols.indexOf(pk.front()));
    } else {
      cols.prepend(QStringLiteral("rowid"));
      s.key[table] = 0;
    }
    s.columns[table] = cols;
  }
  std::set<QString> placed;
  std::function<void(const QString&)> place = [&](const QString& table) {
    if (!placed.insert(table).second) return;
    for (const QString& p : parents[table]) place(p);
    s.tables << table;
  };
  for (const QString& table : all) place(table);
  return s;
}

QVariant storedValue(const QSqlQuery& q, int i) {
  if (q.isNull(i)) return {};
  QVariant v = q.value(i);
  // An empty text or blob must go back as '' / x'', not as NULL (Qt binds a null QString as NULL).
  if (v.typeId() == QMetaType::QString && v.toString().isNull()) return QString(QLatin1String(""));
  if (v.typeId() == QMetaType::QByteArray && v.toByteArray().isNull()) return QByteArray("");
  return v;
}

RowSnapshot snapshot(const QSqlDatabase& d, const Schema& s, const QString& table, const IdSet& ids) {
  RowSnapshot snap{table, s.columns.at(table), s.key.at(table), {}};
  QStringList cols;
  for (const QString& c : snap.columns) cols << quoted(c);
  QSqlQuery q = exec(d, QStringLiteral("SELECT %1 FROM %2 WHERE rowid IN (%3) ORDER BY rowid")
                            .arg(cols.join(QStringLiteral(", ")), quoted(table), idList(ids)));
  while (q.next()) {
    QVariantList row;
    for (int i = 0; i < snap.columns.size(); ++i) row << storedValue(q, i);
    snap.rows.push_back(std::move(row));
  }
  return snap;
}

QString plural(qsizetype n, const QString& one, const QString& many) {
  return QStringLiteral("%1 %2").arg(n).arg(n == 1 ? one : many);
}

QString joinAnd(const QStringList& parts) {
  if (parts.size() <= 1) return parts.join(QString());
  return parts.mid(0, parts.size() - 1).join(QStringLiteral(", ")) + QStringLiteral(" and ") + parts.back();
}

// Everything one deletion deletes and changes, worked out before any write.
struct Plan {
  std::map<QString, IdSet> del;                        // table -> rowids
  std::map<std::pair<QString, QString>, IdSet> nulls;  // (table, column) -> rowids whose link is cleared
  IdSet reset_runs;        // sweep_runs handed back to pending (their simulation is deleted)
  IdSet dropped_from;      // comparisons that lose a simulation and stay
  IdSet owned;             // simulations of the deleted sweep itself (its parts, not dependents)
  QStringList dependents;  // "4 simulations", "1 sweep", ...
  QString question, summary;
};

Plan makePlan(const QSqlDatabase& d, const Schema& s, ItemKind kind, qint64 id) {
  Plan p;
  const QString root = tableOf(kind);
  p.del[root].insert(id);
  const auto ids = [&](const QString& table) { return idList(p.del[table]); };
  const auto add = [&](const QString& table, const IdSet& more) {
    IdSet& set = p.del[table];
    const size_t before = set.size();
    set.insert(more.begin(), more.end());
    return set.size() != before;
  };
  const auto sweepSimulations = [&](const QString& sweepIds) {
    return selectIds(
        d, QStringLiteral("SELECT id FROM simulations WHERE json_extract(solver_settings_json, '$.sweep_id') IN (%1) "
                          "OR id IN (SELECT simulation_id FROM sweep_runs WHERE sweep_id IN (%1))")
               .arg(sweepIds));
  };
  if (kind == ItemKind::Sweep) p.owned = sweepSimulations(QString::number(id));
  for (bool grew = true; grew;) {
    grew = false;
    // What JointWear deletes with an item although the schema would only clear the link.
    if (!p.del["studies"].empty()) {
      grew |=
          add("simulations",
              selectIds(d, QStringLiteral("SELECT id FROM simulations WHERE study_id IN (%1)").arg(ids("studies"))));
      grew |= add("sweeps",
                  selectIds(d, QStringLiteral("SELECT id FROM sweeps WHERE study_id IN (%1)").arg(ids("studies"))));
    }
    if (!p.del["experiments"].empty())
      grew |=
          add("comparisons",
              selectIds(
                  d, QStringLiteral("SELECT id FROM comparisons WHERE experiment_id IN (%1)").arg(ids("experiments"))));
    if (!p.del["sweeps"].empty()) grew |= add("simulations", sweepSimulations(ids("sweeps")));
    // The schema's ON DELETE CASCADE.
    for (const ForeignKey& fk : s.fks) {
      if (fk.on_delete != QLatin1String("CASCADE") || p.del[fk.parent].empty()) continue;
      grew |=
          add(fk.child,
              selectIds(d, QStringLiteral("SELECT rowid FROM %1 WHERE %2 IN (SELECT %3 FROM %4 WHERE rowid IN (%5))")
                               .arg(quoted(fk.child), quoted(fk.column),
                                    fk.parent_column.isEmpty() ? QStringLiteral("rowid") : quoted(fk.parent_column),
                                    quoted(fk.parent), ids(fk.parent))));
    }
    // A comparison whose every simulation goes, goes too.
    if (!p.del["comparison_simulations"].empty())
      grew |= add(
          "comparisons",
          selectIds(d, QStringLiteral("SELECT c.id FROM comparisons c WHERE c.id IN (SELECT comparison_id FROM "
                                      "comparison_simulations WHERE rowid IN (%1)) AND NOT EXISTS (SELECT 1 FROM "
                                      "comparison_simulations l WHERE l.comparison_id = c.id AND l.rowid NOT IN (%1))")
                           .arg(ids("comparison_simulations"))));
  }
  // ON DELETE SET NULL links of rows that stay: cleared explicitly, so the undo knows their old value.
  for (const ForeignKey& fk : s.fks) {
    if (fk.on_delete != QLatin1String("SET NULL") || p.del[fk.parent].empty()) continue;
    IdSet rows = selectIds(d, QStringLiteral("SELECT rowid FROM %1 WHERE %2 IN (SELECT %3 FROM %4 WHERE rowid IN (%5))")
                                  .arg(quoted(fk.child), quoted(fk.column),
                                       fk.parent_column.isEmpty() ? QStringLiteral("rowid") : quoted(fk.parent_column),
                                       quoted(fk.parent), ids(fk.parent)));
    for (qint64 r : p.del[fk.child]) rows.erase(r);
    if (rows.empty()) continue;
    if (fk.child == QLatin1String("sweep_runs") && fk.column == QLatin1String("simulation_id"))
      p.reset_runs.insert(rows.begin(), rows.end());
    else
      p.nulls[{fk.child, fk.column}].insert(rows.begin(), rows.end());
  }
  if (!p.del["comparison_simulations"].empty()) {
    p.dropped_from =
        selectIds(d, QStringLiteral("SELECT DISTINCT comparison_id FROM comparison_simulations WHERE rowid IN (%1)")
                         .arg(ids("comparison_simulations")));
    for (qint64 c : p.del["comparisons"]) p.dropped_from.erase(c);
  }

  // The question and the summary.
  const QString subject = QStringLiteral("%1 %2").arg(toString(kind)).arg(id);
  const std::pair<const char*, std::pair<QString, QString>> items[] = {{"studies", {"study", "studies"}},
                                                                       {"experiments", {"experiment", "experiments"}},
                                                                       {"simulations", {"simulation", "simulations"}},
                                                                       {"sweeps", {"sweep", "sweeps"}},
                                                                       {"comparisons", {"comparison", "comparisons"}}};
  qsizetype deleted_items = 0;
  for (const auto& [table, names] : items) {
    IdSet others = p.del[table];
    if (QLatin1String(table) == root) others.erase(id);
    if (QLatin1String(table) == QLatin1String("simulations"))
      for (qint64 o : p.owned) others.erase(o);
    if (others.empty()) continue;
    deleted_items += static_cast<qsizetype>(others.size());
    QString phrase = plural(static_cast<qsizetype>(others.size()), names.first, names.second);
    if (kind == ItemKind::Simulation && QLatin1String(table) == QLatin1String("comparisons"))
      phrase += QStringLiteral(" with no other simulation");
    p.dependents << phrase;
  }
  QStringList changed;
  if (!p.dropped_from.empty())
    changed << plural(static_cast<qsizetype>(p.dropped_from.size()), QStringLiteral("comparison"),
                      QStringLiteral("comparisons")) +
                   QStringLiteral(" that would drop ") +
                   (kind == ItemKind::Simulation ? QStringLiteral("it") : QStringLiteral("their simulations"));
  if (!p.reset_runs.empty())
    changed << plural(static_cast<qsizetype>(p.reset_runs.size()), QStringLiteral("sweep run"),
                      QStringLiteral("sweep runs")) +
                   QStringLiteral(" that would go back to pending");
  if (!p.dependents.isEmpty() || !changed.isEmpty()) {
    const bool owns = kind == ItemKind::Study || kind == ItemKind::Sweep;
    p.question = subject + (owns ? QStringLiteral(" has ") : QStringLiteral(" is used by ")) +
                 joinAnd(p.dependents + changed) + QStringLiteral("; ") +
                 (changed.isEmpty()
                      ? (deleted_items == 1 ? QStringLiteral("delete it too?") : QStringLiteral("delete them too?"))
                      : QStringLiteral("delete and update them too?"));
  }
  p.summary = QStringLiteral("deleted ") + subject;
  if (!p.dependents.isEmpty()) p.summary += QStringLiteral(" with ") + joinAnd(p.dependents);
  if (!changed.isEmpty() || !p.nulls.empty()) {
    QStringList also = changed;
    for (const auto& [tc, rows] : p.nulls)
      also << QStringLiteral("%1 %2 row(s) unlinked").arg(rows.size()).arg(tc.first);
    p.summary += QStringLiteral(" (") + also.join(QStringLiteral("; ")) + QStringLiteral(")");
  }
  for (auto it = p.del.begin(); it != p.del.end();) it = it->second.empty() ? p.del.erase(it) : std::next(it);
  return p;
}

void requireItem(const QSqlDatabase& d, ItemKind kind, qint64 id) {
  const qint64 n =
      detail::scalar(d, QStringLiteral("SELECT count(*) FROM %1 WHERE id = ?").arg(tableOf(kind)), {id}).toLongLong();
  if (n != 1) throw DbError(("no " + toString(kind) + " " + QString::number(id) + " in the project").toStdString());
}

QString canonical(const QString& path) {
  const QFileInfo f(path);
  return f.exists() ? f.canonicalFilePath() : f.absoluteFilePath();
}

}  // namespace

void renameItem(Project& project, ItemKind kind, qint64 id, const QString& name) {
  const QString n = name.trimmed();
  if (n.isEmpty()) throw DbError(("the " + toString(kind) + "'s name must not be empty; not renamed").toStdString());
  const QSqlQuery q =
      exec(project.db(), QStringLiteral("UPDATE %1 SET name = ? WHERE id = ?").arg(tableOf(kind)), {n, id});
  if (q.numRowsAffected() != 1)
    throw DbError(("no " + toString(kind) + " " + QString::number(id) + " in the project").toStdString());
}

QString deleteDependents(Project& project, ItemKind kind, qint64 id) {
  const QSqlDatabase d = project.db();
  requireItem(d, kind, id);
  return makePlan(d, readSchema(d), kind, id).question;
}

DeleteTicket deleteItem(Project& project, ItemKind kind, qint64 id, bool withDependents) {
  DeleteTicket t;
  t.project_path = canonical(project.path());
  t.kind = kind;
  t.id = id;
  const QSqlDatabase d = project.db();
  // Planned, read and written inside one write transaction: another program's
  // write cannot slip in between the snapshot and the DELETE.
  project.transaction([&] {
    requireItem(d, kind, id);
    const Schema s = readSchema(d);
    const Plan p = makePlan(d, s, kind, id);
    if (!p.question.isEmpty() && !withDependents) throw DependentsError(p.question.toStdString());
    t.summary = p.summary;
    for (const QString& table : s.tables)
      if (p.del.count(table)) t.deleted.push_back(snapshot(d, s, table, p.del.at(table)));
    std::map<QString, IdSet> changed;
    for (const auto& [tc, rows] : p.nulls) changed[tc.first].insert(rows.begin(), rows.end());
    if (!p.reset_runs.empty()) changed["sweep_runs"].insert(p.reset_runs.begin(), p.reset_runs.end());
    for (const QString& table : s.tables)
      if (changed.count(table)) t.changed.push_back(snapshot(d, s, table, changed.at(table)));

    for (const auto& [tc, rows] : p.nulls)
      exec(d, QStringLiteral("UPDATE %1 SET %2 = NULL WHERE rowid IN (%3)")
                  .arg(quoted(tc.first), quoted(tc.second), idList(rows)));
    if (!p.reset_runs.empty())
      exec(d, QStringLiteral(
                  "UPDATE sweep_runs SET status = 'pending', simulation_id = NULL, outputs_json = '{}', error = '', "
                  "worker = '', wall_time_s = NULL, finished_at = NULL WHERE rowid IN (%1)")
                  .arg(idList(p.reset_runs)));
    for (auto it = s.tables.crbegin(); it != s.tables.crend(); ++it)  // children first
      if (p.del.count(*it))
        exec(d, QStringLiteral("DELETE FROM %1 WHERE rowid IN (%2)").arg(quoted(*it), idList(p.del.at(*it))));
  });
  return t;
}

void undoDelete(Project& project, const DeleteTicket& t) {
  if (t.empty()) throw DbError("nothing to undo: the deletion ticket is empty");
  if (t.project_path != canonical(project.path()))
    throw DbError(("the deletion to undo was made in '" + t.project_path + "', not in this project").toStdString());
  const QSqlDatabase d = project.db();
  project.transaction([&] {
    for (const RowSnapshot& snap : t.deleted) {
      IdSet ids;
      for (const QVariantList& row : snap.rows) ids.insert(row[snap.key].toLongLong());
      const IdSet taken =
          selectIds(d, QStringLiteral("SELECT rowid FROM %1 WHERE rowid IN (%2)").arg(quoted(snap.table), idList(ids)));
      if (!taken.empty())
        throw DbError(("cannot undo '" + t.summary + "': " + snap.table + " row " + QString::number(*taken.begin()) +
                       " has been created again since; nothing was restored")
                          .toStdString());
      QStringList cols, marks;
      for (const QString& c : snap.columns) {
        cols << quoted(c);
        marks << QStringLiteral("?");
      }
      const QString sql =
          QStringLiteral("INSERT INTO %1 (%2) VALUES (%3)")
              .arg(quoted(snap.table), cols.join(QStringLiteral(", ")), marks.join(QStringLiteral(", ")));
      for (const QVariantList& row : snap.rows) detail::execList(d, sql, row);
    }
    for (const RowSnapshot& snap : t.changed) {
      QStringList sets;
      for (int i = 0; i < snap.columns.size(); ++i)
        if (i != snap.key) sets << quoted(snap.columns[i]) + QStringLiteral(" = ?");
      const QString sql =
          QStringLiteral("UPDATE %1 SET %2 WHERE rowid = ?").arg(quoted(snap.table), sets.join(QStringLiteral(", ")));
      for (const QVariantList& row : snap.rows) {
        QVariantList values;
        for (int i = 0; i < row.size(); ++i)
          if (i != snap.key) values << row[i];
        values << row[snap.key];
        if (detail::execList(d, sql, values).numRowsAffected() != 1)
          throw DbError(("cannot undo '" + t.summary + "': " + snap.table + " row " + row[snap.key].toString() +
                         " is gone; nothing was restored")
                            .toStdString());
      }
    }
  });
}

}  // namespace jw::db
