#include "ui/import_dialog.h"

#include <QDialogButtonBox>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "core/io/mat_reader.h"
#include "core/io/rig_recording.h"
#include "core/io/text_table.h"
#include "core/io/wear_measurement.h"

namespace jw::ui {

namespace {

bool looksLikeWear(const std::string& text, const std::string& file) {
  try {
    std::string_view head(text);
    std::size_t cut = 0;
    for (int lines = 0; cut < head.size() && lines < 64; ++lines) {
      const auto nl = head.find('\n', cut);
      cut = nl == std::string_view::npos ? head.size() : nl + 1;
    }
    return io::isWearHeader(io::parseTextTable(head.substr(0, cut), file, {}).header);
  } catch (const io::ParseError&) {
    return false;
  }
}

QString qs(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

ImportDialog::ImportDialog(const QStringList& files, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Import Measured Data"));
  setObjectName(QStringLiteral("importDialog"));
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("importPreview"));
  tree_->setHeaderLabels({tr("File / trial / channel"), tr("Unit"), tr("Samples"), tr("Rate [Hz]"), tr("Details")});
  status_ = new QLabel;
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  for (const QString& path : files) {
    auto* top = new QTreeWidgetItem(tree_, {QFileInfo(path).fileName()});
    top->setToolTip(0, path);
    try {
      const std::string p = path.toStdString();
      auto addMeta = [&](const std::vector<std::pair<std::string, std::string>>& md) {
        auto* meta = new QTreeWidgetItem(top, {tr("metadata")});
        for (const auto& [k, v] : md) new QTreeWidgetItem(meta, {qs(k), {}, {}, {}, qs(v)});
      };
      auto addRecording = [&](const io::RigRecording& rec) {
        top->setText(4, tr("%1, %2 trial(s)").arg(qs(rec.format)).arg(rec.trials.size()));
        addMeta(rec.metadata);
        for (const auto& t : rec.trials) {
          auto* trial = new QTreeWidgetItem(top, {tr("trial %1").arg(t.number), {}, {}, {}, tr("angle from %1").arg(qs(t.angle_source))});
          for (const auto& c : t.channels)
            new QTreeWidgetItem(trial, {qs(c.name), qs(c.unit), QString::number(c.values.size()),
                                        QString::number(c.sample_rate_hz, 'g', 6), {}});
        }
      };
      if (io::looksLikeMatFile(p)) {
        addRecording(io::readMatFile(p));
      } else {
        const std::string text = io::readTextFile(p, {});
        if (looksLikeWear(text, p)) {
          const io::WearMeasurement w = io::parseWearMeasurement(text, p, {});
          top->setText(4, tr("wear %1, max depth %2 µm")
                              .arg(w.kind == io::WearMeasurement::Kind::Regions ? tr("regions") : tr("height map"))
                              .arg(w.max_depth_m * 1e6, 0, 'f', 2));
          addMeta(w.metadata);
          for (const auto& r : w.regions)
            new QTreeWidgetItem(top, {tr("%1–%2°").arg(r.from_deg).arg(r.to_deg), "m", "1", {},
                                      tr("max depth %1 µm").arg(r.max_depth_m * 1e6, 0, 'f', 2)});
        } else {
          addRecording(io::parseRigCsv(text, p, {}));
        }
      }
    } catch (const std::exception& e) {
      const QString why = qs(e.what());
      errors_ << why;
      top->setText(4, why);
      top->setForeground(4, QColor(0xb0, 0x00, 0x20));
      top->setForeground(0, QColor(0xb0, 0x00, 0x20));
    }
  }
  tree_->expandToDepth(1);
  tree_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  buttons_ = new QDialogButtonBox(QDialogButtonBox::Cancel);
  QPushButton* store = buttons_->addButton(tr("Store in project"), QDialogButtonBox::AcceptRole);
  store->setObjectName(QStringLiteral("storeImport"));
  store->setEnabled(errors_.isEmpty());
  connect(buttons_, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);
  status_->setText(errors_.isEmpty() ? tr("%1 file(s) read. Check channels and units, then store.").arg(files.size())
                                     : tr("<span style='color:#b00020'>Cannot import: %1</span><br>Nothing will be stored.")
                                           .arg(errors_.join(QStringLiteral("<br>")).toHtmlEscaped()));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tree_, 1);
  layout->addWidget(status_);
  layout->addWidget(buttons_);
  resize(820, 480);
}

}  // namespace jw::ui
