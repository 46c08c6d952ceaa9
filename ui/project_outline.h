#pragma once
// What the project tree shows: names and ids only, filled from the project database
// (or, until the db layer lands, from the study JSON resource).
#include <QString>
#include <QStringList>

#include <vector>

namespace jw::ui {

struct OutlineItem {
  QString id;           // key in its table / study file, shown in the tooltip
  QString name;         // display text
  QString description;  // tooltip
};

struct StudyOutline {
  OutlineItem study;
  std::vector<OutlineItem> schemes;
  double crankSpeed_rpm = 0.0;  // driver speed, 0 if unknown
  double shellRadius_m = 0.0;   // ball radius + radial clearance of the clearance joint, 0 if unknown
};

struct ProjectOutline {
  QString projectName;
  std::vector<StudyOutline> studies;
  std::vector<OutlineItem> experiments;
  std::vector<OutlineItem> simulations;
  std::vector<OutlineItem> comparisons;
  std::vector<OutlineItem> sweeps;  // name shows the done/failed counts
};

// Reads names from a jointwear-study JSON document; empty outline and `error` set on failure.
StudyOutline studyOutlineFromJson(const QByteArray& json, QString* error = nullptr);

}  // namespace jw::ui
