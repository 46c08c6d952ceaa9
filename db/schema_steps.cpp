#include "db/schema_steps.h"

#include <QDir>
#include <QFile>
#include <QRegularExpression>
#include <QStringList>

#include "db/project.h"
#include "db/sql_util.h"

namespace jw::db::detail {

namespace {

// Splits a schema file into statements: drops "--" comments, splits at ';'
// outside quotes. Schema files use no triggers, so this is enough.
QStringList splitStatements(const QString& sql) {
  QStringList out;
  QString cur;
  bool in_quote = false;
  for (qsizetype i = 0; i < sql.size(); ++i) {
    const QChar c = sql[i];
    if (!in_quote && c == '-' && i + 1 < sql.size() && sql[i + 1] == '-') {
      while (i < sql.size() && sql[i] != '\n') ++i;
      cur += '\n';
      continue;
    }
    if (c == '\'') in_quote = !in_quote;
    if (!in_quote && c == ';') {
      if (!cur.trimmed().isEmpty()) out << cur.trimmed();
      cur.clear();
      continue;
    }
    cur += c;
  }
  if (!cur.trimmed().isEmpty()) out << cur.trimmed();
  return out;
}

}  // namespace

std::map<int, QString> schemaSteps() {
  std::map<int, QString> steps;
  static const QRegularExpression re(QStringLiteral("^(\\d{3})_.*\\.sql$"));
  for (const QString& f : QDir(QStringLiteral(":/schema")).entryList(QDir::Files)) {
    const auto m = re.match(f);
    if (m.hasMatch()) steps[m.captured(1).toInt()] = QStringLiteral(":/schema/") + f;
  }
  return steps;
}

void applySchemaStep(const QSqlDatabase& d, const QString& resource) {
  QFile f(resource);
  if (!f.open(QIODevice::ReadOnly)) throw DbError(("cannot read schema step " + resource).toStdString());
  for (const QString& statement : splitStatements(QString::fromUtf8(f.readAll()))) exec(d, statement);
}

}  // namespace jw::db::detail
