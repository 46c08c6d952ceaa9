#pragma once
// Internal helpers of jw_db: prepared statements with bound values that throw
// DbError, and float64 blob coding. Not for the GUI.
#include <QByteArray>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariant>

#include <initializer_list>
#include <vector>

namespace jw::db::detail {

// Prepares sql, binds values in order (positional '?'), executes; throws DbError.
QSqlQuery exec(const QSqlDatabase& db, const QString& sql, std::initializer_list<QVariant> values = {});
// Same, for statements whose values are built at run time.
QSqlQuery execList(const QSqlDatabase& db, const QString& sql, const QVariantList& values);
// The first column of the first row, or an invalid QVariant.
QVariant scalar(const QSqlDatabase& db, const QString& sql, std::initializer_list<QVariant> values = {});

QByteArray encodeFloat64(const std::vector<double>& v);  // little-endian IEEE 754, 8 bytes each
std::vector<double> decodeFloat64(const QByteArray& blob);

QString nowIso();

// A null QString binds as SQL NULL; NOT NULL text columns need "" instead.
inline QString text(const QString& s) { return s.isNull() ? QStringLiteral("") : s; }  // UTC, ISO 8601 with milliseconds

}  // namespace jw::db::detail
