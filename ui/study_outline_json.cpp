// Study file -> tree outline. Only names and the two display values; the study itself
// belongs to core/db.
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

#include "ui/project_outline.h"

namespace jw::ui {

StudyOutline studyOutlineFromJson(const QByteArray& json, QString* error) {
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (!doc.isObject() || doc.object().value("format").toString() != QLatin1String("jointwear-study")) {
    if (error) *error = parseError.error != QJsonParseError::NoError ? parseError.errorString()
                                                                    : QStringLiteral("not a jointwear-study document");
    return {};
  }
  const QJsonObject root = doc.object();
  StudyOutline out;
  out.study = {root.value("name").toString(), root.value("name").toString(), root.value("description").toString()};
  out.crankSpeed_rpm = root.value("driver").toObject().value("speed_rpm").toDouble(0.0);

  const QJsonObject joints = root.value("joints").toObject();
  for (const QString& key : joints.keys()) {
    const QJsonObject j = joints.value(key).toObject();
    if (j.value("type").toString() == QLatin1String("clearance_spherical"))
      out.shellRadius_m = j.value("ball_radius_m").toDouble() + j.value("radial_clearance_m").toDouble();
  }

  const QJsonObject schemes = root.value("schemes").toObject();
  QStringList ids = schemes.keys();
  std::sort(ids.begin(), ids.end(), [](const QString& a, const QString& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;  // "2" before "10"
  });
  for (const QString& id : ids) {
    const QJsonObject s = schemes.value(id).toObject();
    out.schemes.push_back({id, s.value("name").toString(id), s.value("description").toString()});
  }
  return out;
}

}  // namespace jw::ui
