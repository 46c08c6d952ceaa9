#include "ui/project_tree_model.h"

#include <QApplication>
#include <QPalette>
#include <QStyle>

#include <functional>
#include <iterator>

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

namespace {

constexpr int kFingerprintRole = Qt::UserRole + 10;  // what a group shows, to skip rebuilding it

void addFingerprint(QString& f, const OutlineItem& it) {
  f += it.id + QChar(0x1f) + it.name + QChar(0x1f) + it.description + QChar(0x1e);
}

QString fingerprint(const std::vector<OutlineItem>& items) {
  QString f;
  for (const OutlineItem& it : items) addFingerprint(f, it);
  return f;
}

QString fingerprint(const std::vector<StudyOutline>& studies) {
  QString f;
  for (const StudyOutline& s : studies) {
    addFingerprint(f, s.study);
    f += fingerprint(s.schemes) + QChar(0x1d);
  }
  return f;
}

}  // namespace

std::vector<int> ProjectTreeModel::setOutline(const ProjectOutline& outline) {
  const QString header = outline.projectName.isEmpty() ? tr("Project") : outline.projectName;
  struct Group {
    QString title;
    std::size_t count;
    QString fingerprint;
    std::function<void(QStandardItem*)> fill;
  };
  const Group groups[] = {
      {tr("Studies"), outline.studies.size(), fingerprint(outline.studies),
       [&](QStandardItem* studies) {
         for (const StudyOutline& s : outline.studies) {
           QStandardItem* study = makeItem(s.study.name, StudyKind, s.study.id, s.study.description,
                                           QStyle::SP_FileDialogDetailedView);
           addLeaves(study, s.schemes, SchemeKind, QStyle::SP_FileIcon, tr("no schemes"));
           studies->appendRow(study);
         }
         if (outline.studies.empty()) addEmptyNote(studies, tr("no studies"));
       }},
      {tr("Experiments"), outline.experiments.size(), fingerprint(outline.experiments),
       [&](QStandardItem* g) {
         addLeaves(g, outline.experiments, ExperimentKind, QStyle::SP_DriveHDIcon, tr("none imported yet"));
       }},
      {tr("Simulations"), outline.simulations.size(), fingerprint(outline.simulations),
       [&](QStandardItem* g) {
         addLeaves(g, outline.simulations, SimulationKind, QStyle::SP_MediaPlay, tr("none run yet"));
       }},
      {tr("Comparisons"), outline.comparisons.size(), fingerprint(outline.comparisons),
       [&](QStandardItem* g) {
         addLeaves(g, outline.comparisons, ComparisonKind, QStyle::SP_FileDialogContentsView, tr("none made yet"));
       }},
      {tr("Sweeps"), outline.sweeps.size(), fingerprint(outline.sweeps),
       [&](QStandardItem* g) {
         addLeaves(g, outline.sweeps, SweepKind, QStyle::SP_FileDialogListView,
                   tr("none run yet (jointwear-cli sweep)"));
       }},
  };
  constexpr int kGroups = static_cast<int>(std::size(groups));

  std::vector<int> rebuilt;
  const bool fresh = rowCount() != kGroups;
  if (fresh) clear();
  if (headerData(0, Qt::Horizontal).toString() != header) setHorizontalHeaderLabels({header});
  for (int g = 0; g < kGroups; ++g) {
    const Group& group = groups[g];
    QStandardItem* item = fresh ? makeGroup(group.title, static_cast<int>(group.count)) : this->item(g);
    if (!fresh && item->data(kFingerprintRole).toString() == group.fingerprint) continue;
    if (!fresh) {
      item->removeRows(0, item->rowCount());
      item->setText(QStringLiteral("%1 (%2)").arg(group.title).arg(group.count));
    }
    group.fill(item);
    item->setData(group.fingerprint, kFingerprintRole);
    if (fresh) appendRow(item);
    rebuilt.push_back(g);
  }
  return rebuilt;
}

}  // namespace jw::ui
