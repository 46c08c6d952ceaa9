#include "ui/experiment_form.h"

#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include "db/experiment_store.h"

namespace jw::ui {

class SetSetupCommand : public QUndoCommand {
 public:
  SetSetupCommand(ExperimentForm* form, db::ExperimentInfo before, db::ExperimentInfo after, const QString& text)
      : QUndoCommand(text), form_(form), before_(std::move(before)), after_(std::move(after)) {}
  // The first redo() is the push: commit() has already stored the value (and reported a failure).
  void redo() override {
    if (pushed_) form_->store(after_, nullptr);
    pushed_ = true;
  }
  void undo() override { form_->store(before_, nullptr); }

 private:
  ExperimentForm* form_;
  db::ExperimentInfo before_, after_;
  bool pushed_ = false;
};

namespace {
struct FieldSpec {
  const char* key;
  const char* label;
  const char* placeholder;
};
const FieldSpec kFields[] = {{"name", "Name", "e.g. RSSP-1 scheme 2, December run"},
                             {"rig", "Rig", "e.g. RSSP-1"},
                             {"scheme", "Scheme", "key of a stored scheme: 0, 1, 2, 3 (empty: not stated)"},
                             {"date", "Date", "YYYY-MM-DD"},
                             {"operator", "Operator", ""},
                             {"notes", "Notes", "conditions, sensors, anything a reader needs"}};
}  // namespace

ExperimentForm::ExperimentForm(QWidget* parent) : QWidget(parent) {
  undo_ = new QUndoStack(this);
  auto* outer = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  title_ = new QLabel(tr("No experiment selected"));
  title_->setStyleSheet(QStringLiteral("font-weight: bold"));
  top->addWidget(title_, 1);
  auto* undoBtn = new QToolButton;
  undoBtn->setDefaultAction(undo_->createUndoAction(this, tr("Undo")));
  auto* redoBtn = new QToolButton;
  redoBtn->setDefaultAction(undo_->createRedoAction(this, tr("Redo")));
  top->addWidget(undoBtn);
  top->addWidget(redoBtn);
  outer->addLayout(top);
  auto* form = new QFormLayout;
  for (const FieldSpec& f : kFields) {
    const QString key = QString::fromLatin1(f.key);
    Row r;
    r.edit = new QLineEdit;
    r.edit->setObjectName(QStringLiteral("experiment_") + key);
    r.edit->setPlaceholderText(tr(f.placeholder));
    r.error = new QLabel;
    r.error->setStyleSheet(QStringLiteral("color: #b00020"));
    r.error->setWordWrap(true);
    r.error->hide();
    auto* box = new QVBoxLayout;
    box->setSpacing(1);
    box->addWidget(r.edit);
    box->addWidget(r.error);
    form->addRow(tr(f.label), box);
    connect(r.edit, &QLineEdit::editingFinished, this, [this, key] {
      const Row& row = rows_.at(key);
      if (row.edit->text() != member(info_, key)) commit(key, row.edit->text());
    });
    rows_[key] = r;
  }
  outer->addLayout(form);
  status_ = new QLabel;
  status_->setWordWrap(true);
  outer->addWidget(status_);
  outer->addStretch(1);
  setEnabled(false);
}

QString& ExperimentForm::member(db::ExperimentInfo& i, const QString& field) {
  if (field == QLatin1String("name")) return i.name;
  if (field == QLatin1String("rig")) return i.rig;
  if (field == QLatin1String("scheme")) return i.scheme;
  if (field == QLatin1String("date")) return i.date;
  if (field == QLatin1String("operator")) return i.operator_name;
  return i.notes;
}

void ExperimentForm::setExperiment(db::Project* project, qint64 id) {
  project_ = project;
  undo_->clear();
  info_ = {};
  if (project_ && id > 0) {
    try {
      info_ = db::loadExperiment(*project_, id);
    } catch (const std::exception& e) {
      status_->setText(QString::fromStdString(e.what()));
      info_ = {};
    }
  }
  setEnabled(info_.id > 0);
  showValues();
}

void ExperimentForm::showValues() {
  title_->setText(info_.id > 0 ? tr("Experiment %1: %2").arg(info_.id).arg(info_.name) : tr("No experiment selected"));
  for (auto& [key, r] : rows_) {
    r.edit->setText(member(info_, key));
    r.error->hide();
  }
}

QLineEdit* ExperimentForm::lineEdit(const QString& field) const {
  const auto it = rows_.find(field);
  return it == rows_.end() ? nullptr : it->second.edit;
}

QString ExperimentForm::fieldError(const QString& field) const {
  const auto it = rows_.find(field);
  return it == rows_.end() || it->second.error->isHidden() ? QString() : it->second.error->text();
}

bool ExperimentForm::editField(const QString& field, const QString& text) {
  if (!rows_.count(field)) return false;
  rows_.at(field).edit->setText(text);
  return commit(field, text);
}

bool ExperimentForm::commit(const QString& field, const QString& text) {
  if (!project_ || info_.id <= 0) return false;
  Row& row = rows_.at(field);
  db::ExperimentInfo candidate = info_;
  member(candidate, field) = field == QLatin1String("notes") ? text : text.trimmed();
  if (const auto bad = db::checkExperimentSetup(*project_, candidate, &info_)) {
    row.error->setText(bad->second);
    row.error->show();
    row.edit->setText(member(info_, field));  // the refused value stays out
    return false;
  }
  row.error->hide();
  const db::ExperimentInfo before = info_;
  QString error;
  if (!store(candidate, &error)) {
    row.error->setText(error);
    row.error->show();
    row.edit->setText(member(info_, field));
    return false;
  }
  undo_->push(new SetSetupCommand(this, before, candidate, tr("Set %1").arg(field)));
  return true;
}

bool ExperimentForm::store(const db::ExperimentInfo& info, QString* error) {
  try {
    db::updateExperimentSetup(*project_, info);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    status_->setText(QString::fromStdString(e.what()));
    return false;
  }
  info_ = info;
  showValues();
  status_->setText(tr("Stored in the project."));
  emit experimentChanged(info_.id);
  return true;
}

}  // namespace jw::ui
