#include "ui/import_dialog.h"

#include <QComboBox>
#include <QCryptographicHash>
#include <QDialogButtonBox>
#include <QFileInfo>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QTableWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

namespace jw::ui {

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

const io::ColumnRole kRoles[] = {io::ColumnRole::Unused, io::ColumnRole::Time,  io::ColumnRole::Angle,
                                 io::ColumnRole::Pulse,  io::ColumnRole::Trial, io::ColumnRole::Acceleration};

QStringList unitsFor(io::ColumnRole role) {
  switch (role) {
    case io::ColumnRole::Time: return {"s", "ms"};
    case io::ColumnRole::Angle: return {"deg", "rad"};
    case io::ColumnRole::Acceleration: return {"m/s^2", "mm/s^2", "g"};
    default: return {};
  }
}

QString roleLabel(io::ColumnRole role) {
  return role == io::ColumnRole::Unused ? ImportDialog::tr("none") : ImportDialog::tr(io::roleName(role));
}

}  // namespace

QString ImportDialog::mappingSettingsKey(const std::string& headerText) {
  const QByteArray h = QCryptographicHash::hash(QByteArray::fromStdString(headerText), QCryptographicHash::Sha1);
  return QStringLiteral("import/mappings/") + QString::fromLatin1(h.toHex());
}

// Stored as <key>/header (the exact text, so a hash collision cannot apply a
// wrong mapping) and <key>/columns ("role:unit" per column).
ColumnMappings ImportDialog::storedMappings() {
  ColumnMappings out;
  QSettings s;
  s.beginGroup(QStringLiteral("import/mappings"));
  for (const QString& g : s.childGroups()) {
    const std::string header = s.value(g + QStringLiteral("/header")).toString().toStdString();
    io::ColumnMapping m;
    bool good = !header.empty();
    for (const QString& c : s.value(g + QStringLiteral("/columns")).toStringList()) {
      io::MappedColumn col;
      good = good && io::roleFromName(c.section(':', 0, 0).toStdString(), col.role);
      col.unit = c.section(':', 1).toStdString();
      m.columns.push_back(col);
    }
    if (good && io::checkColumnMapping(m, m.columns.size()).empty()) out[header] = m;
  }
  return out;
}

void ImportDialog::storeChosenMappings() const {
  QSettings s;
  for (const auto& [header, m] : chosen_) {
    const QString key = mappingSettingsKey(header);
    QStringList cols;
    for (const auto& c : m.columns) cols << QString::fromLatin1(io::roleName(c.role)) + ':' + qs(c.unit);
    s.setValue(key + QStringLiteral("/header"), qs(header));
    s.setValue(key + QStringLiteral("/columns"), cols);
  }
}

ImportDialog::ImportDialog(const QStringList& files, QWidget* parent, const QString& projectPath)
    : QDialog(parent), files_(files), projectPath_(projectPath), stored_(storedMappings()) {
  setWindowTitle(tr("Import Measured Data"));
  setObjectName(QStringLiteral("importDialog"));
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("importPreview"));
  tree_->setHeaderLabels({tr("File / trial / channel"), tr("Unit"), tr("Samples"), tr("Rate [Hz]"), tr("Details")});
  status_ = new QLabel;
  status_->setObjectName(QStringLiteral("importStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  progress_ = new QProgressBar;
  progress_->setObjectName(QStringLiteral("importProgress"));
  progress_->setRange(0, 1000);
  progress_->hide();
  buttons_ = new QDialogButtonBox(QDialogButtonBox::Cancel);
  store_ = buttons_->addButton(tr("Store in project"), QDialogButtonBox::AcceptRole);
  store_->setObjectName(QStringLiteral("storeImport"));
  store_->setEnabled(false);
  connect(buttons_, &QDialogButtonBox::accepted, this, &ImportDialog::startImport);
  connect(buttons_, &QDialogButtonBox::rejected, this, &ImportDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tree_, 1);
  mappingLayout_ = new QVBoxLayout;
  layout->addLayout(mappingLayout_);
  layout->addWidget(status_);
  layout->addWidget(progress_);
  layout->addWidget(buttons_);
  resize(820, 520);
  startPreview();
}

ImportDialog::~ImportDialog() {
  // The workers reference nothing of the dialog but its progress bar through a
  // queued call (dropped once the bar is gone); wait so no thread outlives us.
  if (cancel_) cancel_->store(true);
  if (importWatcher_) importWatcher_->waitForFinished();
  previewFuture_.waitForFinished();
}

bool ImportDialog::ok() {
  settle();
  return errors_.isEmpty();
}

const QStringList& ImportDialog::errors() {
  settle();
  return errors_;
}

QTreeWidget* ImportDialog::preview() {
  settle();
  return tree_;
}

void ImportDialog::startPreview() {
  const int gen = ++generation_;
  store_->setEnabled(false);
  status_->setText(tr("Reading %1 file(s)…").arg(files_.size()));
  ColumnMappings all = stored_;
  for (const auto& [k, m] : chosen_) all[k] = m;  // this dialog's choice wins over an earlier one
  previewFuture_ = QtConcurrent::run([files = files_, all] { return previewFiles(files, all); });
  auto* watcher = new QFutureWatcher<std::vector<FilePreview>>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, gen] {
    watcher->deleteLater();
    if (gen == generation_ && shown_ != gen) showPreview(watcher->result());
  });
  watcher->setFuture(previewFuture_);
}

void ImportDialog::settle() {
  if (shown_ == generation_) return;
  previewFuture_.waitForFinished();
  showPreview(previewFuture_.result());
}

void ImportDialog::showPreview(const std::vector<FilePreview>& previews) {
  shown_ = generation_;
  errors_.clear();
  tree_->clear();
  bool unmapped = false;
  for (const FilePreview& fp : previews) {
    auto* top = new QTreeWidgetItem(tree_, {QFileInfo(fp.path).fileName()});
    top->setToolTip(0, fp.path);
    auto addMeta = [&](const std::vector<std::pair<std::string, std::string>>& md) {
      auto* meta = new QTreeWidgetItem(top, {tr("metadata")});
      for (const auto& [k, v] : md) new QTreeWidgetItem(meta, {qs(k), {}, {}, {}, qs(v)});
    };
    if (fp.needs_mapping || (fp.mapped && chosen_.count(fp.header.text))) addMappingTable(fp);
    if (!fp.error.isEmpty()) {
      errors_ << fp.error;
      unmapped = unmapped || fp.needs_mapping;
      top->setText(4, fp.needs_mapping ? tr("%1 — map its columns below").arg(fp.error) : fp.error);
      top->setForeground(4, QColor(0xb0, 0x00, 0x20));
      top->setForeground(0, QColor(0xb0, 0x00, 0x20));
    } else if (fp.recording) {
      const io::RigRecording& rec = *fp.recording;
      QString details = tr("%1, %2 trial(s)").arg(qs(rec.format)).arg(rec.trials.size());
      if (fp.mapped)
        details += chosen_.count(fp.header.text) ? tr(", columns mapped here") : tr(", mapping from an earlier import");
      top->setText(4, details);
      addMeta(rec.metadata);
      for (const auto& t : rec.trials) {
        auto* trial = new QTreeWidgetItem(top, {tr("trial %1").arg(t.number), {}, {}, {}, tr("angle from %1").arg(qs(t.angle_source))});
        for (const auto& c : t.channels)
          new QTreeWidgetItem(trial, {qs(c.name), qs(c.unit), QString::number(c.values.size()),
                                      QString::number(c.sample_rate_hz, 'g', 6), {}});
      }
    } else if (fp.wear) {
      const io::WearMeasurement& w = *fp.wear;
      top->setText(4, tr("wear %1, max depth %2 µm")
                          .arg(w.kind == io::WearMeasurement::Kind::Regions ? tr("regions") : tr("height map"))
                          .arg(w.max_depth_m * 1e6, 0, 'f', 2));
      addMeta(w.metadata);
      for (const auto& r : w.regions)
        new QTreeWidgetItem(top, {tr("%1–%2°").arg(r.from_deg).arg(r.to_deg), "m", "1", {},
                                  tr("max depth %1 µm").arg(r.max_depth_m * 1e6, 0, 'f', 2)});
    }
  }
  tree_->expandToDepth(1);
  tree_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  store_->setEnabled(errors_.isEmpty() && !importing());
  status_->setText(errors_.isEmpty()
                       ? tr("%1 file(s) read. Check channels and units, then store.").arg(files_.size())
                       : tr("<span style='color:#b00020'>Cannot import: %1</span><br>%2")
                             .arg(errors_.join(QStringLiteral("<br>")).toHtmlEscaped(),
                                  unmapped ? tr("Choose the time, angle or pulse and acceleration columns below.")
                                           : tr("Nothing will be stored.")));
}

// Row 0: the role of each column, row 1: its unit, then the file's first rows.
void ImportDialog::addMappingTable(const FilePreview& fp) {
  if (tables_.count(fp.header.text)) return;
  const auto& h = fp.header;
  auto* box = new QGroupBox(tr("Columns of %1: what each one is").arg(QFileInfo(fp.path).fileName()));
  auto* table = new QTableWidget(2 + static_cast<int>(h.rows.size()), static_cast<int>(h.cells.size()));
  table->setObjectName(QStringLiteral("columnMapping"));
  table->setProperty("headerText", qs(h.text));
  QStringList names, rows{tr("role"), tr("unit")};
  for (const auto& c : h.cells) names << qs(c);
  for (std::size_t r = 0; r < h.rows.size(); ++r) rows << tr("row %1").arg(r + 1);
  table->setHorizontalHeaderLabels(names);
  table->setVerticalHeaderLabels(rows);
  for (int c = 0; c < table->columnCount(); ++c) {
    auto* role = new QComboBox;
    role->setObjectName(QStringLiteral("mappingRole_%1").arg(c));
    for (io::ColumnRole r : kRoles) role->addItem(roleLabel(r), static_cast<int>(r));
    auto* unit = new QComboBox;
    unit->setObjectName(QStringLiteral("mappingUnit_%1").arg(c));
    unit->setEnabled(false);
    connect(role, &QComboBox::currentIndexChanged, this, [this, table, role, unit] {
      const QStringList units = unitsFor(static_cast<io::ColumnRole>(role->currentData().toInt()));
      const QSignalBlocker block(unit);  // one re-preview per edit, not two
      unit->clear();
      unit->addItems(units);
      unit->setEnabled(!units.isEmpty());
      mappingEdited(table);
    });
    connect(unit, &QComboBox::currentIndexChanged, this, [this, table] { mappingEdited(table); });
    table->setCellWidget(0, c, role);
    table->setCellWidget(1, c, unit);
    for (std::size_t r = 0; r < h.rows.size(); ++r)
      table->setItem(2 + static_cast<int>(r), c, new QTableWidgetItem(QString::number(h.rows[r][c], 'g', 8)));
  }
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->resizeColumnsToContents();
  table->setMinimumHeight(table->verticalHeader()->length() + table->horizontalHeader()->height() + 6);
  auto* why = new QLabel(tr("Choose a time column, an angle or a pulse column and at least one acceleration."));
  why->setObjectName(QStringLiteral("mappingHint"));
  table->setProperty("hint", QVariant::fromValue(static_cast<QObject*>(why)));
  auto* l = new QVBoxLayout(box);
  l->addWidget(table);
  l->addWidget(why);
  mappingLayout_->addWidget(box);
  tables_[h.text] = table;
}

void ImportDialog::mappingEdited(QTableWidget* table) {
  const std::string header = table->property("headerText").toString().toStdString();
  io::ColumnMapping m;
  for (int c = 0; c < table->columnCount(); ++c) {
    auto* role = static_cast<QComboBox*>(table->cellWidget(0, c));
    auto* unit = static_cast<QComboBox*>(table->cellWidget(1, c));
    m.columns.push_back({static_cast<io::ColumnRole>(role->currentData().toInt()), unit->currentText().toStdString()});
  }
  const std::string why = io::checkColumnMapping(m, table->columnCount());
  if (auto* hint = qobject_cast<QLabel*>(table->property("hint").value<QObject*>()))
    hint->setText(why.empty() ? tr("Mapping complete: the preview above reads the file with it.") : qs(why));
  const bool had = chosen_.erase(header) > 0;
  if (why.empty()) chosen_[header] = m;
  if (why.empty() || had) startPreview();  // an incomplete mapping changes nothing until it is complete
}

void ImportDialog::startImport() {
  if (!ok() || importing()) return;
  if (projectPath_.isEmpty()) {
    accept();
    return;
  }
  store_->setEnabled(false);
  for (auto& [k, t] : tables_) t->setEnabled(false);
  progress_->setValue(0);
  progress_->show();
  status_->setText(tr("Reading and storing %1 file(s)… Cancel stops before anything is stored.").arg(files_.size()));
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  ColumnMappings all = stored_;
  for (const auto& [k, m] : chosen_) all[k] = m;
  QProgressBar* bar = progress_;
  auto onProgress = [bar](double f) {
    QMetaObject::invokeMethod(bar, [bar, f] { bar->setValue(static_cast<int>(f * 1000)); }, Qt::QueuedConnection);
  };
  importWatcher_ = new QFutureWatcher<ImportOutcome>(this);
  connect(importWatcher_, &QFutureWatcherBase::finished, this, [this] {
    const ImportOutcome out = importWatcher_->result();
    importWatcher_->deleteLater();
    importWatcher_ = nullptr;
    importDone(out);
  });
  importWatcher_->setFuture(QtConcurrent::run(
      [path = projectPath_, files = files_, all, cancel = cancel_, onProgress] {
        return importWithMappings(path, files, all, cancel, onProgress);
      }));
}

void ImportDialog::importDone(const ImportOutcome& outcome) {
  progress_->hide();
  for (auto& [k, t] : tables_) t->setEnabled(true);
  if (outcome.ok) {
    report_ = outcome.report;
    storeChosenMappings();  // only a mapping that imported is offered again
    QDialog::accept();
    return;
  }
  store_->setEnabled(errors_.isEmpty());
  status_->setText(outcome.cancelled
                       ? tr("Import cancelled: nothing stored.")
                       : tr("<span style='color:#b00020'>Import failed, nothing stored: %1</span>")
                             .arg(outcome.error.toHtmlEscaped()));
}

void ImportDialog::reject() {
  if (importing()) {
    cancel_->store(true);
    status_->setText(tr("Cancelling…"));
    return;
  }
  QDialog::reject();
}

}  // namespace jw::ui
