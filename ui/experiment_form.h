#pragma once
// Experiment setup: the record of a rig experiment (name, rig, scheme, date,
// operator, notes), created before its data is imported or edited after. Each
// field is checked when it is confirmed (db::checkExperimentSetup); a refused
// value stays out and the reason is shown at the field. An accepted edit is
// written to the project at once and is a QUndoStack command (undo writes the
// previous value back).
#include <QString>
#include <QWidget>

#include <map>

#include "db/project_items.h"

class QLabel;
class QLineEdit;
class QUndoStack;

namespace jw::db {
class Project;
}

namespace jw::ui {

class ExperimentForm : public QWidget {
  Q_OBJECT
 public:
  explicit ExperimentForm(QWidget* parent = nullptr);

  // Shows experiment `id` of `project` (which must outlive the form or be cleared with id 0).
  void setExperiment(db::Project* project, qint64 id);
  qint64 experimentId() const { return info_.id; }
  const db::ExperimentInfo& setup() const { return info_; }
  QUndoStack* undoStack() const { return undo_; }

  // Fields: "name", "rig", "scheme", "date", "operator", "notes".
  QLineEdit* lineEdit(const QString& field) const;
  QString fieldError(const QString& field) const;
  // Applies `text` to the field as if typed and confirmed; false if refused.
  bool editField(const QString& field, const QString& text);

 signals:
  void experimentChanged(qint64 id);  // stored (an edit, an undo or a redo)

 private:
  friend class SetSetupCommand;
  struct Row {
    QLineEdit* edit = nullptr;
    QLabel* error = nullptr;
  };
  static QString& member(db::ExperimentInfo& info, const QString& field);
  bool commit(const QString& field, const QString& text);
  bool store(const db::ExperimentInfo& info, QString* error);  // writes; no undo entry
  void showValues();

  db::Project* project_ = nullptr;
  db::ExperimentInfo info_;
  std::map<QString, Row> rows_;
  QUndoStack* undo_ = nullptr;
  QLabel* title_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace jw::ui
