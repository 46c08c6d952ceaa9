#include "db/study_files.h"

#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <nlohmann/json.hpp>

#include "core/study/study.h"
#include "db/default_project.h"
#include "db/project_items.h"
#include "db/sql_util.h"
#include "db/study_store.h"

namespace jw::db {

using nlohmann::json;

namespace {

// A study file is a few kB; anything this big is not one (and is not read whole).
constexpr qint64 kMaxStudyFileBytes = 16 * 1024 * 1024;

std::string escapeToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// core/study names a field by a dotted path with [k] indices
// ("joints.C.radial_clearance_m", "loads[0].body"). Turns it into a JSON
// pointer, walking doc so that a key holding a '.' is still one token; the
// part that is not in doc (a missing field) is split at '.' and '['.
std::string toPointer(const json& doc, const std::string& dotted) {
  std::string out;
  const json* node = &doc;
  size_t i = 0;
  while (i < dotted.size()) {
    if (dotted[i] == '.') {
      ++i;
      continue;
    }
    if (dotted[i] == '[') {
      const size_t close = dotted.find(']', i);
      if (close == std::string::npos) break;
      const std::string idx = dotted.substr(i + 1, close - i - 1);
      out += "/" + idx;
      size_t k = 0;
      try {
        k = std::stoul(idx);
      } catch (...) {
        k = std::string::npos;
      }
      node = (node && node->is_array() && k < node->size()) ? &(*node)[k] : nullptr;
      i = close + 1;
      continue;
    }
    std::string key;
    if (node && node->is_object())
      for (const auto& [k, v] : node->items()) {
        const size_t end = i + k.size();
        if (k.size() > key.size() && dotted.compare(i, k.size(), k) == 0 &&
            (end == dotted.size() || dotted[end] == '.' || dotted[end] == '['))
          key = k;
      }
    if (key.empty()) {
      const size_t end = dotted.find_first_of(".[", i);
      key = dotted.substr(i, end == std::string::npos ? std::string::npos : end - i);
      node = nullptr;
    } else {
      node = &node->at(key);
    }
    out += "/" + escapeToken(key);
    i += key.size();
  }
  return out.empty() ? "/" : out;
}

bool containsPointer(const json& doc, const std::string& pointer) {
  try {
    return doc.contains(json::json_pointer(pointer));
  } catch (const json::exception&) {
    return false;
  }
}

// "joints.C.radial_clearance_m: must not be negative" -> {"joints.C.radial_clearance_m", "must not ..."}.
std::pair<std::string, std::string> splitCoreError(const std::string& what) {
  const size_t colon = what.find(": ");
  if (colon == std::string::npos || what.substr(0, colon).find(' ') != std::string::npos) return {"", what};
  return {what.substr(0, colon), what.substr(colon + 2)};
}

[[noreturn]] void refuse(const QString& source, const std::string& pointer, const std::string& why) {
  throw DbError(source.toStdString() + ": " + pointer + ": " + why + "; nothing was imported");
}

json parseDocument(const QByteArray& text, const QString& source) {
  try {
    return study::parseStudyJson(text.toStdString(), source.toStdString());
  } catch (const study::StudyError& e) {
    throw DbError(std::string(e.what()) + "; nothing was imported");  // already "<source>:line:col: ..."
  }
}

void checkFormat(const json& doc, const QString& source) {
  if (!doc.is_object()) refuse(source, "/", "a study file must be a JSON object");
  if (!doc.contains("format"))
    refuse(source, "/format", "is missing (a JointWear study file has \"format\": \"jointwear-study\")");
  if (!doc["format"].is_string() || doc["format"].get<std::string>() != "jointwear-study")
    refuse(source, "/format", "must be \"jointwear-study\" (is this a JointWear study file?)");
  if (doc.contains("format_version")) {
    const json& v = doc["format_version"];
    if (!v.is_number_integer() || v.get<long long>() < 1)
      refuse(source, "/format_version", "must be a whole number >= 1");
    if (v.get<long long>() > kStudyFormatVersion)
      refuse(source, "/format_version",
             "the study was written by a newer JointWear (format version " + std::to_string(v.get<long long>()) +
                 "; this one reads up to " + std::to_string(kStudyFormatVersion) + "): update JointWear to open it");
  }
}

// Builds the base study and each scheme with core/study; the first failure is refused with its JSON pointer.
void checkBuilds(const json& doc, const QString& source) {
  std::vector<study::SchemeInfo> schemes;
  try {
    schemes = study::listSchemes(doc);
    study::buildStudy(doc, std::nullopt);
  } catch (const study::StudyError& e) {
    const auto [path, why] = splitCoreError(e.what());
    refuse(source, path.empty() ? "/" : toPointer(doc, path), why);
  }
  for (const auto& s : schemes) {
    const std::string key = std::to_string(s.id);
    try {
      study::buildStudy(doc, s.id);
    } catch (const study::StudyError& e) {
      const auto [path, why] = splitCoreError(e.what());
      // The path is in the scheme's resolved study: point into the patch when the field is set there.
      json resolved = doc;
      const json patch = doc["schemes"][key].value("patch", json::object());
      resolved.merge_patch(patch);
      resolved.erase("schemes");
      const std::string ptr = path.empty() ? "/" : toPointer(resolved, path);
      if (ptr != "/" && containsPointer(patch, ptr))
        refuse(source, "/schemes/" + escapeToken(key) + "/patch" + ptr, why);
      refuse(source, "scheme " + key, ptr + ": " + why);
    }
  }
}

QByteArray readResource(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) throw DbError(("the resource " + path + " is missing from jw_db").toStdString());
  return f.readAll();
}

qint64 store(Project& project, const QByteArray& text, const json& doc, const QString& name, const QString& notes) {
  QString n = name.trimmed();
  if (n.isEmpty()) {
    const QString own = doc.contains("name") && doc["name"].is_string()
                            ? QString::fromStdString(doc["name"].get<std::string>()).trimmed()
                            : QString();
    n = uniqueStudyName(project, own.isEmpty() ? QStringLiteral("Study") : own);
  }
  return addStudy(project, n, text, notes);
}

}  // namespace

QByteArray exportStudyJson(Project& project, qint64 study_id) {
  const QByteArray stored = loadStudyJson(project, study_id);  // throws for a missing study
  try {
    json doc = json::parse(stored.constBegin(), stored.constEnd());
    if (!doc.is_object())
      throw DbError("study " + std::to_string(study_id) + " is stored as JSON that is not an object");
    doc["format"] = "jointwear-study";
    if (!doc.contains("format_version")) doc["format_version"] = kStudyFormatVersion;
    return QByteArray::fromStdString(doc.dump(2) + "\n");
  } catch (const json::exception& e) {
    throw DbError("study " + std::to_string(study_id) + " is stored as invalid JSON: " + e.what());
  }
}

void exportStudyFile(Project& project, qint64 study_id, const QString& path) {
  const QByteArray bytes = exportStudyJson(project, study_id);
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit())
    throw DbError(("cannot write the study file '" + path + "': " + f.errorString()).toStdString());
}

void validateStudyJson(const QByteArray& text, const QString& source_name) {
  const json doc = parseDocument(text, source_name);
  checkFormat(doc, source_name);
  checkBuilds(doc, source_name);
}

qint64 importStudyJson(Project& project, const QByteArray& text, const QString& source_name, const QString& name) {
  const json doc = parseDocument(text, source_name);
  checkFormat(doc, source_name);
  checkBuilds(doc, source_name);
  return store(project, text, doc, name, QStringLiteral("imported from %1").arg(source_name));
}

qint64 importStudyFile(Project& project, const QString& path, const QString& name) {
  const QString source = QFileInfo(path).fileName();
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly))
    throw DbError(
        ("cannot read the study file '" + path + "': " + f.errorString() + "; nothing was imported").toStdString());
  if (f.size() > kMaxStudyFileBytes)
    throw DbError(("'" + path + "' is larger than 16 MB: not a study file; nothing was imported").toStdString());
  return importStudyJson(project, f.readAll(), source, name);
}

QByteArray blankStudyJson() {
  return readResource(QStringLiteral(":/studies/rssp-blank.json"));
}

QByteArray studyTemplateJson(StudyTemplate t) {
  return t == StudyTemplate::Reference ? referenceStudyJson() : blankStudyJson();
}

qint64 newStudy(Project& project, StudyTemplate t, const QString& name) {
  const QByteArray text = studyTemplateJson(t);
  const QString source =
      t == StudyTemplate::Reference ? QStringLiteral("rssp-reference.json") : QStringLiteral("rssp-blank.json");
  const json doc = parseDocument(text, source);
  checkFormat(doc, source);
  checkBuilds(doc, source);
  return store(project, text, doc, name,
               t == StudyTemplate::Reference
                   ? QStringLiteral("new study from the reference rig")
                   : QStringLiteral("new study from the blank R-S-S-P template: edit its values"));
}

QString uniqueStudyName(Project& project, const QString& base) {
  const auto taken = [&](const QString& n) {
    return detail::scalar(project.db(), QStringLiteral("SELECT count(*) FROM studies WHERE name = ?"), {n})
               .toLongLong() > 0;
  };
  if (!taken(base)) return base;
  for (int n = 2;; ++n)
    if (!taken(QStringLiteral("%1 %2").arg(base).arg(n))) return QStringLiteral("%1 %2").arg(base).arg(n);
}

}  // namespace jw::db
