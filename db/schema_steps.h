#pragma once
// The schema steps compiled in as :/schema/NNN_name.sql (resources/schema/),
// shared by the migrations (project.cpp) and the schema check (schema_check.cpp).
#include <QSqlDatabase>
#include <QString>

#include <map>

namespace jw::db::detail {

// Step number -> resource path, in order.
std::map<int, QString> schemaSteps();

// Runs every statement of one step on d (the caller owns the transaction).
void applySchemaStep(const QSqlDatabase& d, const QString& resource);

}  // namespace jw::db::detail
