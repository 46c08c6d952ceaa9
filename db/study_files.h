#pragma once
// Studies as files: export a stored study as a JSON file, import one (checked
// by core/study exactly as a run would check it, before anything is stored),
// and new studies from the bundled templates (the reference rig, or a blank
// R-S-S-P with round placeholder values: :/studies/rssp-blank.json).
#include <QByteArray>
#include <QString>

#include "db/project.h"

namespace jw::db {

// The study file format this program reads and writes; core/study's
// buildStudy refuses a newer "format_version" the same way.
inline constexpr int kStudyFormatVersion = 1;

// The stored study JSON with "format" and "format_version" set, pretty-printed
// (2-space indent, keys sorted, a final newline): the same stored study always
// gives the same bytes, and importing them gives a study that exports to them.
QByteArray exportStudyJson(Project& project, qint64 study_id);
// exportStudyJson written to path (whole or not at all); throws DbError naming the file.
void exportStudyFile(Project& project, qint64 study_id, const QString& path);

// Checks a study document as a run would: JSON syntax (line and column), the
// format and its version, the base study and every scheme built by
// core/study. Throws DbError "<source>: <JSON pointer>: <reason>", e.g.
// "rig.json: /joints/C/radial_clearance_m: must not be negative (got -1)"; an
// error only in a scheme's patch points into it ("/schemes/2/patch/...").
void validateStudyJson(const QByteArray& text, const QString& source_name);

// Reads, validates and stores the study file; name "" takes the study's own
// "name" (made unique among the project's studies). A bad file throws DbError
// naming the file and stores nothing. Returns the new study id.
qint64 importStudyFile(Project& project, const QString& path, const QString& name = {});
// The same for a document already in memory (drag and drop, paste).
qint64 importStudyJson(Project& project, const QByteArray& text, const QString& source_name, const QString& name = {});

enum class StudyTemplate {
  Reference,  // the reference rig with schemes 0-3 (referenceStudyJson())
  Blank,      // an R-S-S-P to edit: round placeholder values, schemes 0 (ideal) and 2 (0.20 mm clearance)
};
QByteArray blankStudyJson();  // :/studies/rssp-blank.json, compiled into jw_db
QByteArray studyTemplateJson(StudyTemplate t);
// Stores a new study from the template; name "" takes the template's name, made
// unique ("New R-S-S-P study 2"). Returns the study id.
qint64 newStudy(Project& project, StudyTemplate t, const QString& name = {});

// base, or "base N" with the smallest N >= 2 that no stored study is named.
QString uniqueStudyName(Project& project, const QString& base);

}  // namespace jw::db
