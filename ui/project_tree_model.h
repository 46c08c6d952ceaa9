#pragma once
// The project tree: Studies (with their schemes), Experiments, Simulations, Comparisons, Sweeps.
#include <QStandardItemModel>

#include <vector>

#include "ui/project_outline.h"

namespace jw::ui {

class ProjectTreeModel : public QStandardItemModel {
  Q_OBJECT
 public:
  enum Kind { GroupKind, StudyKind, SchemeKind, ExperimentKind, SimulationKind, ComparisonKind, EmptyKind, SweepKind };
  enum Role { KindRole = Qt::UserRole + 1, IdRole };

  explicit ProjectTreeModel(QObject* parent = nullptr);
  // Shows `outline`. Only the groups whose items changed are rebuilt (after a run, the
  // Simulations group): the others, and what is selected or expanded in them, stay.
  // Returns the rows of the groups rebuilt.
  std::vector<int> setOutline(const ProjectOutline& outline);
};

}  // namespace jw::ui
