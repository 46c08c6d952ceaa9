#include "ui/item_actions.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QItemSelectionModel>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QTabWidget>
#include <QTreeView>
#include <QUndoCommand>
#include <QUndoStack>

#include <set>

#include "db/project_items.h"
#include "ui/experiment_form.h"
#include "ui/log_panel.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/run_panel.h"
#include "ui/run_queue.h"
#include "ui/study_form.h"
#include "ui/sweep_view.h"

namespace jw::ui {

namespace {

int treeKindOf(db::ItemKind k) {
  switch (k) {
    case db::ItemKind::Study: return ProjectTreeModel::StudyKind;
    case db::ItemKind::Experiment: return ProjectTreeModel::ExperimentKind;
    case db::ItemKind::Simulation: return ProjectTreeModel::SimulationKind;
    case db::ItemKind::Comparison: return ProjectTreeModel::ComparisonKind;
    case db::ItemKind::Sweep: return ProjectTreeModel::SweepKind;
    case db::ItemKind::Report: break;
  }
  return -1;  // reports are not in the tree
}

// The ids of `kind` that the deletion took (the item and what went with it).
std::set<qint64> deletedIds(const db::DeleteTicket& t, db::ItemKind kind) {
  std::set<qint64> ids;
  const QString table = db::tableOf(kind);
  for (const db::RowSnapshot& s : t.deleted)
    if (s.table == table)
      for (const QVariantList& row : s.rows) ids.insert(row.at(s.key).toLongLong());
  return ids;
}

// The button that agrees to what deleteDependents asked, named after what goes too.
QString withDependentsLabel(db::ItemKind kind) {
  switch (kind) {
    case db::ItemKind::Experiment: return QObject::tr("Delete With Its Comparisons");
    case db::ItemKind::Simulation: return QObject::tr("Delete and Drop It From Comparisons");
    default: return QObject::tr("Delete With Its Runs");
  }
}

// One deletion. The first redo is the deletion already made when pushed.
class DeleteCommand : public QUndoCommand {
 public:
  DeleteCommand(ItemActions* actions, db::DeleteTicket ticket, bool withDependents, const QString& text)
      : QUndoCommand(text), actions_(actions), ticket_(std::move(ticket)), withDependents_(withDependents) {}
  void undo() override {
    if (!actions_->restore(ticket_)) setObsolete(true);  // the stack drops a step that cannot be undone
  }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    if (!actions_->deleteAgain(ticket_, withDependents_)) setObsolete(true);
  }

 private:
  ItemActions* actions_;
  db::DeleteTicket ticket_;
  bool withDependents_;
  bool first_ = true;
};

}  // namespace

ItemActions::ItemActions(MainWindow* window) : QObject(window), w_(window) {
  chooseStudyFile = [this](const QString& title, const QString& suggested, bool save) {
    const QString filter = tr("JointWear studies (*.json);;All files (*)");
    return save ? QFileDialog::getSaveFileName(w_, title, w_->dialogFolder() + QLatin1Char('/') + suggested, filter)
                : QFileDialog::getOpenFileName(w_, title, w_->dialogFolder(), filter);
  };

  newReference_ = new QAction(tr("From the &Reference Rig"), this);
  newReference_->setObjectName(QStringLiteral("newReferenceStudyAction"));
  connect(newReference_, &QAction::triggered, this, [this] { newStudy(db::StudyTemplate::Reference); });
  newBlank_ = new QAction(tr("&Blank R-S-S-P Template"), this);
  newBlank_->setObjectName(QStringLiteral("newBlankStudyAction"));
  connect(newBlank_, &QAction::triggered, this, [this] { newStudy(db::StudyTemplate::Blank); });
  import_ = new QAction(tr("Import &Study…"), this);
  import_->setObjectName(QStringLiteral("importStudyAction"));
  connect(import_, &QAction::triggered, this, [this] { importStudyDialog(); });
  export_ = new QAction(tr("Export Stu&dy…"), this);
  export_->setObjectName(QStringLiteral("exportStudyAction"));
  connect(export_, &QAction::triggered, this, [this] { exportStudyDialog(); });

  // F2 and Del act on the tree's current item, only while the tree has the focus (Del
  // in a form's field deletes text, not a study).
  rename_ = new QAction(tr("&Rename…"), this);
  rename_->setObjectName(QStringLiteral("renameItemAction"));
  rename_->setShortcut(QKeySequence(Qt::Key_F2));
  rename_->setShortcutContext(Qt::WidgetShortcut);
  connect(rename_, &QAction::triggered, this, [this] {
    if (const auto it = currentItem()) renameAsking(it->kind, it->id);
  });
  delete_ = new QAction(tr("&Delete…"), this);
  delete_->setObjectName(QStringLiteral("deleteItemAction"));
  delete_->setShortcut(QKeySequence(Qt::Key_Delete));
  delete_->setShortcutContext(Qt::WidgetShortcut);
  connect(delete_, &QAction::triggered, this, [this] {
    if (const auto it = currentItem()) removeAsking(it->kind, it->id);
  });
  w_->tree_->addAction(rename_);
  w_->tree_->addAction(delete_);

  undo_ = new QUndoStack(this);
  undoAct_ = undo_->createUndoAction(this, tr("&Undo"));
  undoAct_->setObjectName(QStringLiteral("undoDeleteAction"));
  undoAct_->setShortcuts(QKeySequence::Undo);
  redoAct_ = undo_->createRedoAction(this, tr("&Redo"));
  redoAct_->setObjectName(QStringLiteral("redoDeleteAction"));
  redoAct_->setShortcuts(QKeySequence::Redo);
  // Not a window-wide shortcut: the Study and Experiment docks have their own Ctrl+Z
  // for field edits, and two enabled actions on one key would both be refused by Qt.
  for (QAction* a : {undoAct_, redoAct_}) {
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    for (QWidget* where : std::initializer_list<QWidget*>{w_->tree_, w_->centralTabs_, w_->log_, w_->runPanel_})
      where->addAction(a);
  }

  connect(w_->tree_->selectionModel(), &QItemSelectionModel::currentChanged, this, [this] { updateActions(); });
  updateActions();
}

void ItemActions::addFileEntries(QMenu* file) {
  QMenu* newStudy = file->addMenu(tr("New S&tudy"));
  newStudy->setObjectName(QStringLiteral("newStudyMenu"));
  newStudy->addAction(newReference_);
  newStudy->addAction(newBlank_);
  file->addAction(import_);
  file->addAction(export_);
  connect(file, &QMenu::aboutToShow, this, [this] { updateActions(); });
}

void ItemActions::addEditEntries(QMenu* edit) {
  edit->addAction(undoAct_);
  edit->addAction(redoAct_);
  edit->addSeparator();
  edit->addAction(rename_);
  edit->addAction(delete_);
  connect(edit, &QMenu::aboutToShow, this, [this] { updateActions(); });
}

void ItemActions::addContextEntries(QMenu& menu, const QModelIndex& idx) {
  const auto it = itemAt(idx);
  if (!it) return;
  // The shared actions act on the current item: make it the one clicked.
  if (w_->tree_->currentIndex() != idx) w_->tree_->setCurrentIndex(idx);
  updateActions();
  if (!menu.isEmpty()) menu.addSeparator();
  if (it->kind == db::ItemKind::Study) menu.addAction(export_);
  menu.addAction(rename_);
  menu.addAction(delete_);
}

std::optional<ItemActions::Item> ItemActions::itemAt(const QModelIndex& idx) {
  if (!idx.isValid()) return std::nullopt;
  const int kind = idx.data(ProjectTreeModel::KindRole).toInt();
  const qint64 id = idx.data(ProjectTreeModel::IdRole).toLongLong();
  for (db::ItemKind k : {db::ItemKind::Study, db::ItemKind::Experiment, db::ItemKind::Simulation,
                         db::ItemKind::Comparison, db::ItemKind::Sweep})
    if (treeKindOf(k) == kind && id > 0) return Item{k, id};
  return std::nullopt;
}

std::optional<ItemActions::Item> ItemActions::currentItem() const {
  if (!w_->session_) return std::nullopt;
  return itemAt(w_->tree_->currentIndex());
}

void ItemActions::updateActions() {
  const bool open = w_->session_ != nullptr;
  const auto it = currentItem();
  for (QAction* a : {newReference_, newBlank_, import_}) a->setEnabled(open);
  export_->setEnabled(it && it->kind == db::ItemKind::Study);
  rename_->setEnabled(it.has_value());
  delete_->setEnabled(it.has_value());
}

QString ItemActions::itemName(db::ItemKind kind, qint64 id) const {
  for (const db::ItemSummary& s : db::listItems(w_->session_->project(), kind))
    if (s.id == id) return s.name;
  throw db::DbError(tr("%1 %2 is not in the project").arg(db::toString(kind)).arg(id).toStdString());
}

void ItemActions::showError(const QString& title, const QString& message) {
  QMessageBox box(QMessageBox::Warning, title, message, QMessageBox::Ok, w_);
  box.setObjectName(QStringLiteral("itemErrorBox"));
  box.exec();
}

void ItemActions::projectChanged() {
  undo_->clear();
  updateActions();
}

qint64 ItemActions::newStudy(db::StudyTemplate t) {
  if (!w_->session_) return 0;
  try {
    const qint64 id = db::newStudy(w_->session_->project(), t);
    w_->log_->append(tr("Stored new study %1 \"%2\" from the %3")
                         .arg(id)
                         .arg(itemName(db::ItemKind::Study, id),
                              t == db::StudyTemplate::Reference ? tr("reference rig") : tr("blank R-S-S-P template")));
    w_->openStoredStudy(id);
    return id;
  } catch (const std::exception& e) {
    w_->log_->append(tr("Cannot create the study: %1").arg(QString::fromStdString(e.what())), LogPanel::Level::Error);
    return 0;
  }
}

qint64 ItemActions::importStudy(const QString& path, QString* error) {
  if (!w_->session_) return 0;
  try {
    const qint64 id = db::importStudyFile(w_->session_->project(), path);
    w_->log_->append(tr("Imported study %1 \"%2\" from %3").arg(id).arg(itemName(db::ItemKind::Study, id), path));
    w_->openStoredStudy(id);
    return id;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());  // names the file and the JSON path
    w_->log_->append(tr("Study not imported, nothing stored: %1").arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return 0;
  }
}

bool ItemActions::exportStudy(qint64 studyId, const QString& path, QString* error) {
  if (!w_->session_) return false;
  try {
    db::exportStudyFile(w_->session_->project(), studyId, path);
    w_->log_->append(tr("Exported study %1 to %2").arg(studyId).arg(path));
    return true;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    w_->log_->append(tr("Study %1 not exported: %2").arg(studyId).arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
}

bool ItemActions::rename(db::ItemKind kind, qint64 id, const QString& name, QString* error) {
  if (!w_->session_) return false;
  try {
    db::renameItem(w_->session_->project(), kind, id, name);
    w_->log_->append(tr("Renamed %1 %2 to \"%3\"").arg(db::toString(kind)).arg(id).arg(name.trimmed()));
    w_->refreshTree();
    w_->selectTreeItem(treeKindOf(kind), id);  // the rebuilt group lost the selection
    return true;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    w_->log_->append(tr("Cannot rename %1 %2: %3").arg(db::toString(kind)).arg(id).arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
}

// A run writes its results into its simulation row: deleting the row (or its study)
// under a queued or running job would leave the job writing into nothing.
void ItemActions::refuseWhileRunning(db::ItemKind kind, qint64 id) const {
  if (kind != db::ItemKind::Study && kind != db::ItemKind::Simulation && kind != db::ItemKind::Sweep) return;
  const RunQueue* q = w_->queue_;
  for (int r = 0; q && r < q->count(); ++r) {
    const RunJob& j = q->job(r);
    if (j.state != RunState::Queued && j.state != RunState::Running) continue;
    // 0: still being stored (its study is not known yet), or a sweep run, which stores its simulation last.
    bool busy = j.simulationId == 0;
    if (kind == db::ItemKind::Sweep) busy = static_cast<bool>(j.task);  // a sweep run writes into its sweep's rows
    if (!busy && kind == db::ItemKind::Simulation) busy = j.simulationId == id;
    if (!busy && kind == db::ItemKind::Study) {
      try {
        busy = db::loadSimulation(w_->session_->project(), j.simulationId).study_id == id;
      } catch (const std::exception&) {
      }
    }
    if (busy)
      throw db::DbError(tr("%1 %2 has runs in the queue; wait for them or cancel them (Simulation > Cancel All Runs) first")
                            .arg(db::toString(kind))
                            .arg(id)
                            .toStdString());
  }
}

bool ItemActions::remove(db::ItemKind kind, qint64 id, bool withDependents, QString* error) {
  if (!w_->session_) return false;
  try {
    refuseWhileRunning(kind, id);
    const QString name = itemName(kind, id);
    db::DeleteTicket t = db::deleteItem(w_->session_->project(), kind, id, withDependents);
    w_->log_->append(tr("%1 (\"%2\"); Edit > Undo brings it back").arg(t.summary, name));
    w_->refreshTree();
    forgetDeleted(t);
    undo_->push(new DeleteCommand(this, std::move(t), withDependents, tr("delete %1 \"%2\"").arg(db::toString(kind), name)));
    return true;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    w_->log_->append(tr("Not deleted: %1").arg(why), LogPanel::Level::Error);
    if (error) *error = why;
    return false;
  }
}

bool ItemActions::restore(const db::DeleteTicket& t) {
  if (!w_->session_) return false;
  try {
    db::undoDelete(w_->session_->project(), t);
    w_->log_->append(tr("Undone: %1").arg(t.summary));
    w_->refreshTree();
    w_->selectTreeItem(treeKindOf(t.kind), t.id);
    return true;
  } catch (const std::exception& e) {
    w_->log_->append(tr("Cannot undo \"%1\": %2").arg(t.summary, QString::fromStdString(e.what())),
                     LogPanel::Level::Error);
    return false;
  }
}

bool ItemActions::deleteAgain(db::DeleteTicket& t, bool withDependents) {
  if (!w_->session_) return false;
  try {
    refuseWhileRunning(t.kind, t.id);
    t = db::deleteItem(w_->session_->project(), t.kind, t.id, withDependents);
    w_->log_->append(tr("Redone: %1").arg(t.summary));
    w_->refreshTree();
    forgetDeleted(t);
    return true;
  } catch (const std::exception& e) {
    w_->log_->append(tr("Cannot redo the deletion of %1 %2: %3")
                         .arg(db::toString(t.kind))
                         .arg(t.id)
                         .arg(QString::fromStdString(e.what())),
                     LogPanel::Level::Error);
    return false;
  }
}

// What a view shows of a deleted item goes with it.
void ItemActions::forgetDeleted(const db::DeleteTicket& t) {
  MainWindow& w = *w_;
  const auto studies = deletedIds(t, db::ItemKind::Study);
  const auto experiments = deletedIds(t, db::ItemKind::Experiment);
  const auto simulations = deletedIds(t, db::ItemKind::Simulation);
  const auto comparisons = deletedIds(t, db::ItemKind::Comparison);
  const auto sweeps = deletedIds(t, db::ItemKind::Sweep);
  for (qint64 id : simulations) w.simulationSchemes_.erase(id);
  // Emptied until a study is selected again (its edited copy cannot be stored as a
  // variant of a study that is gone).
  if (studies.count(w.studyForm_->studyId())) w.studyForm_->clear();
  if (experiments.count(w.experimentForm_->experimentId())) w.experimentForm_->setExperiment(nullptr, 0);
  if (sweeps.count(w.sweepView_->table().sweep_id)) w.sweepView_->setTable({});

  const bool comparisonGone = comparisons.count(w.currentComparisonId_) > 0;
  if (comparisonGone) w.currentComparisonId_ = 0;
  ComparisonSelection s = w.selection_;
  std::erase_if(s.simulationIds, [&](qint64 id) { return simulations.count(id) > 0; });
  if (experiments.count(s.experimentId)) s.experimentId = 0;
  if (s.experimentId != w.selection_.experimentId || s.simulationIds != w.selection_.simulationIds)
    w.setSelection(s);  // redraws the comparison without them
  else if (comparisonGone)
    w.refreshComparison();  // the analysis panel no longer points at it
}

void ItemActions::importStudyDialog() {
  if (!w_->session_) return;
  const QString path = chooseStudyFile(tr("Import Study"), {}, false);
  if (path.isEmpty()) return;
  QString error;
  if (!importStudy(path, &error)) showError(tr("Import Study"), error);
}

void ItemActions::exportStudyDialog(qint64 studyId) {
  if (!w_->session_) return;
  if (studyId <= 0) {
    const auto it = currentItem();
    if (!it || it->kind != db::ItemKind::Study) return;
    studyId = it->id;
  }
  QString name;
  try {
    name = itemName(db::ItemKind::Study, studyId);
  } catch (const std::exception& e) {
    showError(tr("Export Study"), QString::fromStdString(e.what()));
    return;
  }
  // A file name from the study's name, without what a file system refuses.
  QString suggested = name;
  suggested.replace(QRegularExpression(QStringLiteral("[/\\\\:*?\"<>|]")), QStringLiteral("_"));
  QString path = chooseStudyFile(tr("Export Study"), suggested + QStringLiteral(".json"), true);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".json");
  QString error;
  if (!exportStudy(studyId, path, &error)) showError(tr("Export Study"), error);
}

void ItemActions::renameAsking(db::ItemKind kind, qint64 id) {
  if (!w_->session_) return;
  QString current;
  try {
    current = itemName(kind, id);
  } catch (const std::exception& e) {
    showError(tr("Rename"), QString::fromStdString(e.what()));
    return;
  }
  QInputDialog dialog(w_);
  dialog.setObjectName(QStringLiteral("renameDialog"));
  dialog.setWindowTitle(tr("Rename"));
  dialog.setLabelText(tr("New name of %1 %2:").arg(db::toString(kind)).arg(id));
  dialog.setTextValue(current);
  if (dialog.exec() != QDialog::Accepted) return;
  const QString name = dialog.textValue();
  if (name.trimmed() == current) return;
  QString error;
  if (!rename(kind, id, name, &error)) showError(tr("Rename"), error);
}

void ItemActions::removeAsking(db::ItemKind kind, qint64 id) {
  if (!w_->session_) return;
  QString name, question;
  try {
    name = itemName(kind, id);
    question = db::deleteDependents(w_->session_->project(), kind, id);
  } catch (const std::exception& e) {
    showError(tr("Delete"), QString::fromStdString(e.what()));
    return;
  }
  QMessageBox box(QMessageBox::Question, tr("Delete"), tr("Delete %1 \"%2\"?").arg(db::toString(kind), name),
                  QMessageBox::Cancel, w_);
  box.setObjectName(QStringLiteral("deleteItemBox"));
  const QString undoNote = tr("Edit > Undo brings it back until the project is closed.");
  box.setInformativeText(question.isEmpty() ? undoNote : question + QStringLiteral("\n\n") + undoNote);
  QPushButton* yes =
      box.addButton(question.isEmpty() ? tr("Delete") : withDependentsLabel(kind), QMessageBox::DestructiveRole);
  yes->setObjectName(QStringLiteral("confirmDelete"));
  box.setDefaultButton(QMessageBox::Cancel);
  box.exec();
  if (box.clickedButton() != yes) return;
  QString error;
  if (!remove(kind, id, !question.isEmpty(), &error)) showError(tr("Delete"), error);
}

}  // namespace jw::ui
