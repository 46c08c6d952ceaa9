#pragma once
// The project a new user starts with: the reference study
// (:/studies/rssp-reference.json) stored once, with its four schemes "0".."3"
// listed in study_schemes. Used by `jointwear-cli demo-project` and by the GUI
// on first start.
#include <QByteArray>
#include <QString>

namespace jw::db {

// Creates the project file at path; throws DbError if path already exists
// (never overwrites work) or cannot be written. Returns the study id.
qint64 createDefaultProject(const QString& path);

// The reference study JSON compiled into jw_db.
QByteArray referenceStudyJson();

}  // namespace jw::db
