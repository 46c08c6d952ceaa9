#include "ui/project_tree_model.h"

#include <QApplication>
#include <QPalette>
#include <QStyle>

namespace jw::ui {

namespace {

QStandardItem* makeItem(const QString& text, ProjectTreeModel::Kind kind, const QString& id, const QString& tip,
                        QStyle::StandardPixmap icon) {
  auto* item = new QStandardItem(QApplication::style()->standardIcon(icon), text);
  item->setEditable(false);
  item->setData(kind, ProjectTreeModel::KindRole);
  item->setData(id, ProjectTreeModel::IdRole);
  if (!tip.isEmpty()) item->setToolTip(tip);
  return item;
}

QStandardItem* makeGroup(const QString& title, int count) {
  auto* item = makeItem(QStringLiteral("%1 (%2)").arg(title).arg(count), ProjectTreeModel::GroupKind, title, {},
                        QStyle::SP_DirIcon);
  QFont f = item->font();
  f.setBold(true);
  item->setFont(f);
  return item;
}

// A grey line under an empty group, so the user sees the group exists but holds nothing yet.
void addEmptyNote(QStandardItem* group, const QString& text) {
  auto* note = new QStandardItem(text);
  note->setEditable(false);
  note->setSelectable(false);
  note->setData(ProjectTreeModel::EmptyKind, ProjectTreeModel::KindRole);
  note->setForeground(QApplication::palette().brush(QPalette::Disabled, QPalette::Text));
  QFont f = note->font();
  f.setItalic(true);
  note->setFont(f);
  group->appendRow(note);
}

void addLeaves(QStandardItem* group, const std::vector<OutlineItem>& items, ProjectTreeModel::Kind kind,
               QStyle::StandardPixmap icon, const QString& emptyText) {
  for (const OutlineItem& it : items) group->appendRow(makeItem(it.name, kind, it.id, it.description, icon));
  if (items.empty()) addEmptyNote(group, emptyText);
}

}  // namespace

ProjectTreeModel::ProjectTreeModel(QObject* parent) : QStandardItemModel(parent) {
  setHorizontalHeaderLabels({tr("Project")});
}

void ProjectTreeModel::setOutline(const ProjectOutline& outline) {
  clear();
  setHorizontalHeaderLabels({outline.projectName.isEmpty() ? tr("Project") : outline.projectName});

  QStandardItem* studies = makeGroup(tr("Studies"), static_cast<int>(outline.studies.size()));
  for (const StudyOutline& s : outline.studies) {
    QStandardItem* study = makeItem(s.study.name, StudyKind, s.study.id, s.study.description,
                                    QStyle::SP_FileDialogDetailedView);
    addLeaves(study, s.schemes, SchemeKind, QStyle::SP_FileIcon, tr("no schemes"));
    studies->appendRow(study);
  }
  if (outline.studies.empty()) addEmptyNote(studies, tr("no studies"));
  appendRow(studies);

  QStandardItem* experiments = makeGroup(tr("Experiments"), static_cast<int>(outline.experiments.size()));
  addLeaves(experiments, outline.experiments, ExperimentKind, QStyle::SP_DriveHDIcon, tr("none imported yet"));
  appendRow(experiments);

  QStandardItem* simulations = makeGroup(tr("Simulations"), static_cast<int>(outline.simulations.size()));
  addLeaves(simulations, outline.simulations, SimulationKind, QStyle::SP_MediaPlay, tr("none run yet"));
  appendRow(simulations);

  QStandardItem* comparisons = makeGroup(tr("Comparisons"), static_cast<int>(outline.comparisons.size()));
  addLeaves(comparisons, outline.comparisons, ComparisonKind, QStyle::SP_FileDialogContentsView,
            tr("none made yet"));
  appendRow(comparisons);

  QStandardItem* sweeps = makeGroup(tr("Sweeps"), static_cast<int>(outline.sweeps.size()));
  addLeaves(sweeps, outline.sweeps, SweepKind, QStyle::SP_FileDialogListView, tr("none run yet (jointwear-cli sweep)"));
  appendRow(sweeps);
}

}  // namespace jw::ui
