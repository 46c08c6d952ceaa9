#pragma once
// Preview of measured files before they are stored: each file parsed by core's
// readers (rig CSV, MATLAB .mat, wear tables and height maps), its trials,
// channels with units and sample counts, metadata and the angle source; a file
// that cannot be read shows the reader's error as it is (file:line:column: reason)
// and nothing can be stored.
#include <QDialog>
#include <QStringList>

class QTreeWidget;
class QLabel;
class QDialogButtonBox;

namespace jw::ui {

class ImportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ImportDialog(const QStringList& files, QWidget* parent = nullptr);
  bool ok() const { return errors_.isEmpty(); }
  const QStringList& errors() const { return errors_; }
  QTreeWidget* preview() const { return tree_; }

 private:
  QStringList errors_;
  QTreeWidget* tree_;
  QLabel* status_;
  QDialogButtonBox* buttons_;
};

}  // namespace jw::ui
