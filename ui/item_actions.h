#pragma once
// The workbench's actions on project items: File > New Study (from a bundled
// template), Import Study…, Export Study…; Rename… (F2) and Delete… (Del) on the
// tree's studies, experiments, simulations, comparisons and sweeps; Edit > Undo /
// Redo of deletions until the project is closed or another is opened.
//
// Undo scope: the Study and Experiment docks keep their own undo of field edits
// (Ctrl+Z while the focus is in them); everywhere else in the window Ctrl+Z undoes
// the last deletion. The Edit menu names what it undoes ("Undo delete study …").
#include <QObject>
#include <QString>

#include <functional>
#include <optional>

#include "db/item_edit.h"
#include "db/study_files.h"

class QAction;
class QMenu;
class QModelIndex;
class QUndoStack;

namespace jw::ui {

class MainWindow;

class ItemActions : public QObject {
 public:
  explicit ItemActions(MainWindow* window);  // after the window's tree, docks and panels exist

  // Menu entries (File: new study, import, export; Edit: undo, redo, rename, delete).
  void addFileEntries(QMenu* file);
  void addEditEntries(QMenu* edit);
  // Rename…, Delete… (and Export Study… on a study) for the tree's item at `idx`.
  void addContextEntries(QMenu& menu, const QModelIndex& idx);

  // Without dialogs; on failure a log line and `error`, nothing stored.
  qint64 newStudy(db::StudyTemplate t);  // stored, selected in the tree, opened in the Study dock
  qint64 importStudy(const QString& path, QString* error = nullptr);
  bool exportStudy(qint64 studyId, const QString& path, QString* error = nullptr);
  bool rename(db::ItemKind kind, qint64 id, const QString& name, QString* error = nullptr);
  // Deletes (an undo step on undoStack()) and clears every view that showed what went.
  bool remove(db::ItemKind kind, qint64 id, bool withDependents, QString* error = nullptr);

  // With dialogs: what the menus and keys call.
  void importStudyDialog();
  void exportStudyDialog(qint64 studyId = 0);  // 0: the study selected in the tree
  void renameAsking(db::ItemKind kind, qint64 id);
  void removeAsking(db::ItemKind kind, qint64 id);

  QUndoStack* undoStack() const { return undo_; }
  void projectChanged();  // another project is open: its ids mean other items, the undo steps go

  // The undo command's steps (undo puts the rows back; redo deletes them again).
  bool restore(const db::DeleteTicket& ticket);
  bool deleteAgain(db::DeleteTicket& ticket, bool withDependents);

  // Chooses a study file (`save`: to write, `suggested` its name); QFileDialog unless
  // a test sets it. "" = cancelled.
  std::function<QString(const QString& title, const QString& suggested, bool save)> chooseStudyFile;

 private:
  struct Item {
    db::ItemKind kind;
    qint64 id;
  };
  static std::optional<Item> itemAt(const QModelIndex& idx);
  std::optional<Item> currentItem() const;
  void updateActions();
  QString itemName(db::ItemKind kind, qint64 id) const;
  void refuseWhileRunning(db::ItemKind kind, qint64 id) const;  // throws
  void forgetDeleted(const db::DeleteTicket& ticket);
  void showError(const QString& title, const QString& message);

  MainWindow* w_;
  QUndoStack* undo_ = nullptr;
  QAction* newReference_ = nullptr;
  QAction* newBlank_ = nullptr;
  QAction* import_ = nullptr;
  QAction* export_ = nullptr;
  QAction* rename_ = nullptr;
  QAction* delete_ = nullptr;
  QAction* undoAct_ = nullptr;
  QAction* redoAct_ = nullptr;
};

}  // namespace jw::ui
