#include "db/default_project.h"

#include <QFile>
#include <QFileInfo>

#include "db/project.h"
#include "db/study_store.h"

namespace jw::db {

QByteArray referenceStudyJson() {
  QFile f(QStringLiteral(":/studies/rssp-reference.json"));
  if (!f.open(QIODevice::ReadOnly)) throw DbError("the reference study resource is missing from jw_db");
  return f.readAll();
}

qint64 createDefaultProject(const QString& path) {
  if (QFileInfo::exists(path)) throw DbError(("'" + path + "' already exists; not overwritten").toStdString());
  auto project = Project::open(path);
  return addStudy(*project, QStringLiteral("RSSP reference platform"), referenceStudyJson(),
                  QStringLiteral("Reference study with schemes 0-3 (shared/spec/reference-platform.md)"));
}

}  // namespace jw::db
