#include "db/sql_util.h"

#include <QDateTime>
#include <QSqlError>
#include <QtEndian>

#include <cstring>

#include "db/project.h"

namespace jw::db::detail {

namespace {

[[noreturn]] void fail(const QSqlDatabase& db, const QSqlQuery& q, const QString& sql) {
  // SQLITE_BUSY (5) and SQLITE_LOCKED (6), primary or extended: another
  // connection kept the write lock through the whole busy timeout.
  const int code = q.lastError().nativeErrorCode().toInt() & 0xff;
  if (code == 5 || code == 6)
    throw BusyError(("the project '" + db.databaseName() +
                     "' is busy: another program has been writing to it for longer than the " +
                     QString::number(kBusyTimeoutMs / 1000) + " s wait; nothing was written, try again")
                        .toStdString());
  throw DbError(("SQL error: " + q.lastError().text() + " in: " + sql).toStdString());
}

}  // namespace

QSqlQuery execList(const QSqlDatabase& db, const QString& sql, const QVariantList& values) {
  QSqlQuery q(db);
  if (!q.prepare(sql)) fail(db, q, sql);
  for (const auto& v : values) q.addBindValue(v);
  if (!q.exec()) fail(db, q, sql);
  return q;
}

QSqlQuery exec(const QSqlDatabase& db, const QString& sql, std::initializer_list<QVariant> values) {
  return execList(db, sql, QVariantList(values.begin(), values.end()));
}

QVariant scalar(const QSqlDatabase& db, const QString& sql, std::initializer_list<QVariant> values) {
  QSqlQuery q = exec(db, sql, values);
  return q.next() ? q.value(0) : QVariant();
}

QByteArray encodeFloat64(const std::vector<double>& v) {
  QByteArray out(static_cast<qsizetype>(v.size() * sizeof(double)), Qt::Uninitialized);
  if constexpr (QSysInfo::ByteOrder == QSysInfo::LittleEndian) {
    if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
  } else {
    for (std::size_t i = 0; i < v.size(); ++i) qToLittleEndian(v[i], out.data() + i * sizeof(double));
  }
  return out;
}

std::vector<double> decodeFloat64(const QByteArray& blob) {
  if (blob.size() % sizeof(double) != 0) throw DbError("corrupt sample blob: size is not a multiple of 8 bytes");
  std::vector<double> v(blob.size() / sizeof(double));
  if constexpr (QSysInfo::ByteOrder == QSysInfo::LittleEndian) {
    if (!v.empty()) std::memcpy(v.data(), blob.constData(), blob.size());
  } else {
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = qFromLittleEndian<double>(blob.constData() + i * sizeof(double));
  }
  return v;
}

QString nowIso() { return QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs); }

}  // namespace jw::db::detail
