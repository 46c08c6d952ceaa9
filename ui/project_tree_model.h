#pragma once
// The project tree: Studies (with their schemes), Experiments, Simulations, Comparisons, Sweeps.
#include <QStandardItemModel>

#include "ui/project_outline.h"

namespace jw::ui {

class ProjectTreeModel : public QStandardItemModel {
  Q_OBJECT
 public:
  enum Kind { GroupKind, StudyKind, SchemeKind, ExperimentKind, SimulationKind, ComparisonKind, EmptyKind, SweepKind };
  enum Role { KindRole = Qt::UserRole + 1, IdRole };

  explicit ProjectTreeModel(QObject* parent = nullptr);
  void setOutline(const ProjectOutline& outline);
};

}  // namespace jw::ui
