#include "db/study_store.h"

#include <nlohmann/json.hpp>

#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

qint64 addStudy(Project& project, const QString& name, const QByteArray& study_json, const QString& notes) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(study_json.constBegin(), study_json.constEnd());
  } catch (const nlohmann::json::exception& e) {
    throw DbError(std::string("study JSON is invalid: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "jointwear-study")
    throw DbError("study JSON is not a jointwear-study document (\"format\" missing or different)");
  qint64 id = 0;
  QSqlDatabase d = project.db();
  project.transaction([&] {
    exec(d, QStringLiteral("INSERT INTO studies (project_id, name, notes, study_json, created_at) VALUES (?, ?, ?, ?, ?)"),
         {project.projectId(), detail::text(name), detail::text(notes), QString::fromUtf8(study_json), detail::nowIso()});
    id = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
    if (j.contains("schemes") && j["schemes"].is_object())
      for (const auto& [key, s] : j["schemes"].items())
        exec(d, QStringLiteral("INSERT INTO study_schemes (study_id, scheme_key, name, description) VALUES (?, ?, ?, ?)"),
             {id, QString::fromStdString(key), QString::fromStdString(s.value("name", key)),
              detail::text(QString::fromStdString(s.value("description", "")))});
  });
  return id;
}

std::string schemeStudyJson(const std::string& study_json, const std::string& key) {
  try {
    nlohmann::json base = nlohmann::json::parse(study_json);
    const nlohmann::json schemes = base.value("schemes", nlohmann::json::object());
    if (!schemes.contains(key)) throw DbError("the study has no scheme '" + key + "'");
    base.erase("schemes");
    base.merge_patch(schemes[key].value("patch", nlohmann::json::object()));
    return base.dump(2);
  } catch (const nlohmann::json::exception& e) {
    throw DbError(std::string("study JSON is invalid: ") + e.what());
  }
}

}  // namespace jw::db
