#pragma once
// Studies in a project. A study is stored once, as its full JSON with the
// "schemes" object inside; its schemes are also listed in study_schemes
// (key, name, description) for the project tree. A scheme's own study is the
// base study with the scheme's RFC 7386 merge patch applied (schemeStudyJson).
#include <QByteArray>
#include <QString>

#include <string>

#include "db/project.h"

namespace jw::db {

// Validates json (a "jointwear-study" document) and stores it with its schemes
// in one transaction. Returns the study id.
qint64 addStudy(Project& project, const QString& name, const QByteArray& study_json, const QString& notes = {});

// The base study with scheme `key`'s patch applied and "schemes" removed;
// throws DbError for an unknown key or invalid JSON.
std::string schemeStudyJson(const std::string& study_json, const std::string& key);

}  // namespace jw::db
