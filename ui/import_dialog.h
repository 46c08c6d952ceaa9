#pragma once
// Preview of measured files before they are stored: each file parsed by core's
// readers (rig CSV, MATLAB .mat, wear tables and height maps), its trials,
// channels with units and sample counts, metadata and the angle source; a file
// that cannot be read shows the reader's error as it is (file:line:column: reason)
// and nothing can be stored.
//
// A rig file whose header the reader does not understand gets a column-mapping
// table (core/io/column_mapping.h): a role and unit per column, previewed with
// its first rows. A mapping that imported is kept in QSettings under
// "import/mappings/<sha1 of the header>" and applied to the next file with the
// same header. Previews and the import run on worker threads (ui/import_worker.h);
// the import shows a progress bar, and Cancel while files are read stores nothing.
#include <QDialog>
#include <QFutureWatcher>
#include <QStringList>

#include <atomic>
#include <map>
#include <memory>
#include <set>

#include "ui/import_worker.h"

class QTreeWidget;
class QLabel;
class QDialogButtonBox;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QVBoxLayout;

namespace jw::ui {

class ImportDialog : public QDialog {
  Q_OBJECT
 public:
  // projectPath "": preview only, "Store in project" just accepts.
  // Otherwise "Store" imports into that project on a worker and accepts when done.
  explicit ImportDialog(const QStringList& files, QWidget* parent = nullptr, const QString& projectPath = {});
  ~ImportDialog() override;
  // These wait for the preview running, so that callers see its outcome.
  bool ok();
  const QStringList& errors();
  QTreeWidget* preview();
  bool previewReady() const { return shown_ == generation_; }
  bool importing() const { return importWatcher_ != nullptr; }
  const db::ImportReport& report() const { return report_; }

  static QString mappingSettingsKey(const std::string& headerText);  // "import/mappings/<sha1>"
  static ColumnMappings storedMappings();

 public slots:
  void reject() override;  // while importing: cancel the import (nothing stored), stay open

 private:
  void startPreview();
  void settle();
  void showPreview(const std::vector<FilePreview>& previews);
  void addMappingTable(const FilePreview& fp);
  void mappingEdited(QTableWidget* table);
  void startImport();
  void importDone(const ImportOutcome& outcome);
  void storeChosenMappings() const;

  QStringList files_;
  QString projectPath_;
  ColumnMappings stored_, chosen_;  // from QSettings; made in this dialog (valid ones only)
  std::map<std::string, QTableWidget*> tables_;
  int generation_ = 0, shown_ = -1;
  QFuture<std::vector<FilePreview>> previewFuture_;
  QFutureWatcher<ImportOutcome>* importWatcher_ = nullptr;
  std::shared_ptr<std::atomic<bool>> cancel_;
  db::ImportReport report_;
  QStringList errors_;
  QTreeWidget* tree_;
  QVBoxLayout* mappingLayout_;
  QLabel* status_;
  QProgressBar* progress_;
  QDialogButtonBox* buttons_;
  QPushButton* store_;
};

}  // namespace jw::ui
