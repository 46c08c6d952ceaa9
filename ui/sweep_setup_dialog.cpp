#include "ui/sweep_setup_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <functional>

#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_run.h"
#include "ui/sweep_view.h"

namespace jw::ui {

using json = nlohmann::json;

namespace {

QString joinNames(std::size_t from, std::size_t to) {
  QStringList out;
  const auto& n = sweep::outputNames();
  for (std::size_t i = from; i < to && i < n.size(); ++i) out << QString::fromStdString(n[i]);
  return out.join(QStringLiteral(", "));
}

// The study as a run of this scheme sees it (what the sweep's pointers address).
json resolved(const json& study, int scheme) {
  json base = study;
  if (scheme >= 0 && study.contains("schemes") && study["schemes"].contains(std::to_string(scheme))) {
    const json& sc = study["schemes"][std::to_string(scheme)];
    if (sc.contains("patch")) base.merge_patch(sc["patch"]);
  }
  base.erase("schemes");
  return base;
}

QString lastToken(const std::string& pointer) {
  const auto k = pointer.rfind('/');
  return QString::fromStdString(k == std::string::npos ? pointer : pointer.substr(k + 1));
}

// "0.1, 0.2; 0.3" -> numbers; false if a piece is not one.
bool parseList(const QString& text, json& out) {
  out = json::array();
  for (const QString& piece : text.split(QRegularExpression(QStringLiteral("[,;\\s]+")), Qt::SkipEmptyParts)) {
    bool ok = false;
    const double v = piece.toDouble(&ok);
    if (!ok) return false;
    out.push_back(v);
  }
  return !out.empty();
}

}  // namespace

std::vector<std::pair<std::string, double>> numericStudyFields(const json& study) {
  std::vector<std::pair<std::string, double>> out;
  std::function<void(const json&, const std::string&)> walk = [&](const json& j, const std::string& at) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string key = it.key();  // RFC 6901 escapes
      for (std::size_t p = 0; (p = key.find('~', p)) != std::string::npos; p += 2) key.replace(p, 1, "~0");
      for (std::size_t p = 0; (p = key.find('/', p)) != std::string::npos; p += 2) key.replace(p, 1, "~1");
      const std::string ptr = at + "/" + key;
      if (it->is_object()) walk(*it, ptr);
      else if (it->is_number()) out.emplace_back(ptr, it->get<double>());
    }
  };
  if (study.is_object()) walk(study, "");
  return out;
}

SweepSetupDialog::SweepSetupDialog(const json& studyDoc, const QString& studyName, QWidget* parent)
    : QDialog(parent), study_(studyDoc) {
  setWindowTitle(tr("New Sweep"));
  setObjectName(QStringLiteral("sweepSetupDialog"));
  auto* layout = new QVBoxLayout(this);
  auto* top = new QFormLayout;
  name_ = new QLineEdit(tr("Sweep of %1").arg(studyName));
  top->addRow(tr("&Name:"), name_);
  scheme_ = new QComboBox;
  scheme_->addItem(tr("Base study"), -1);
  if (study_.contains("schemes") && study_["schemes"].is_object())
    for (auto it = study_["schemes"].begin(); it != study_["schemes"].end(); ++it) {
      bool isInt = false;  // the sweep format names a scheme by an integer key
      const int key = QString::fromStdString(it.key()).toInt(&isInt);
      if (isInt) scheme_->addItem(tr("Scheme %1: %2").arg(key).arg(QString::fromStdString(it->value("name", ""))), key);
    }
  top->addRow(tr("&Scheme:"), scheme_);
  layout->addLayout(top);

  table_ = new QTableWidget(0, 7);
  table_->setHorizontalHeaderLabels({tr("Vary"), tr("Field"), tr("Now"), tr("From"), tr("To"), tr("Count"), tr("Values")});
  table_->horizontalHeaderItem(ValuesColumn)->setToolTip(tr("A list of values (\"0.1, 0.2\"); when empty, the range From..To"));
  table_->horizontalHeader()->setSectionResizeMode(PointerColumn, QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setMinimumHeight(260);
  layout->addWidget(table_, 1);

  auto* designBox = new QGroupBox(tr("Design"));
  auto* df = new QFormLayout(designBox);
  design_ = new QComboBox;
  design_->addItem(tr("Full factorial"), QStringLiteral("full_factorial"));
  design_->addItem(tr("Latin hypercube"), QStringLiteral("latin_hypercube"));
  df->addRow(tr("&Type:"), design_);
  samples_ = new QSpinBox;
  samples_->setRange(1, 100000);
  samples_->setValue(16);
  df->addRow(tr("S&amples:"), samples_);
  seed_ = new QSpinBox;
  seed_->setRange(0, 2147483647);
  seed_->setValue(1);
  df->addRow(tr("S&eed:"), seed_);
  cycles_ = new QSpinBox;
  cycles_->setRange(0, 1000);
  cycles_->setSpecialValueText(tr("study's"));
  df->addRow(tr("Recorded &cycles:"), cycles_);
  settling_ = new QSpinBox;
  settling_->setRange(-1, 1000);
  settling_->setValue(-1);
  settling_->setSpecialValueText(tr("study's"));
  df->addRow(tr("Se&ttling cycles:"), settling_);
  layout->addWidget(designBox);

  auto* outBox = new QGroupBox(tr("Outputs"));
  auto* of = new QFormLayout(outBox);
  statistics_ = new QCheckBox(tr("Acceleration statistics and contact summary"));
  statistics_->setChecked(true);
  statistics_->setToolTip(joinNames(0, 12));
  series_ = new QCheckBox(tr("Sampled channels (open a run's curves)"));
  series_->setChecked(true);
  wear_ = new QCheckBox(tr("Wear prediction summary over"));
  wear_->setToolTip(joinNames(12, 20));
  wearHours_ = new QDoubleSpinBox;
  wearHours_->setRange(0.01, 1000.0);
  wearHours_->setValue(7.5);
  wearHours_->setSuffix(tr(" h"));
  of->addRow(statistics_);
  of->addRow(series_);
  of->addRow(wear_, wearHours_);
  layout->addWidget(outBox);

  error_ = new QLabel;
  error_->setObjectName(QStringLiteral("sweepSetupError"));
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #b00020"));
  layout->addWidget(error_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &SweepSetupDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);

  connect(scheme_, &QComboBox::currentIndexChanged, this, &SweepSetupDialog::fillParameters);
  connect(design_, &QComboBox::currentIndexChanged, this, &SweepSetupDialog::updateDesign);
  connect(wear_, &QCheckBox::toggled, wearHours_, &QWidget::setEnabled);
  wearHours_->setEnabled(false);
  fillParameters();
  updateDesign();
  resize(760, 680);
}

void SweepSetupDialog::fillParameters() {
  const json base = resolved(study_, scheme_->currentData().toInt());
  table_->setRowCount(0);
  for (const auto& [ptr, value] : numericStudyFields(base)) {
    const int r = table_->rowCount();
    table_->insertRow(r);
    auto* use = new QTableWidgetItem;
    use->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    use->setCheckState(Qt::Unchecked);
    table_->setItem(r, UseColumn, use);
    auto* field = new QTableWidgetItem(QString::fromStdString(ptr));
    field->setFlags(Qt::ItemIsEnabled);
    field->setToolTip(sweepColumnLabel(lastToken(ptr).toStdString(), ptr));  // the unit, from the name's suffix
    table_->setItem(r, PointerColumn, field);
    auto* now = new QTableWidgetItem(QString::number(value, 'g', 10));
    now->setFlags(Qt::ItemIsEnabled);
    table_->setItem(r, CurrentColumn, now);
    table_->setItem(r, FromColumn, new QTableWidgetItem(QString::number(value * 0.5, 'g', 10)));
    table_->setItem(r, ToColumn, new QTableWidgetItem(QString::number(value == 0 ? 1.0 : value * 1.5, 'g', 10)));
    table_->setItem(r, CountColumn, new QTableWidgetItem(QStringLiteral("3")));
    table_->setItem(r, ValuesColumn, new QTableWidgetItem);
  }
  table_->resizeColumnToContents(UseColumn);
}

void SweepSetupDialog::updateDesign() {
  const bool lhs = design_->currentData().toString() == QLatin1String("latin_hypercube");
  samples_->setEnabled(lhs);
  seed_->setEnabled(lhs);
  table_->setColumnHidden(CountColumn, lhs);  // a Latin hypercube samples the range: no count
}

int SweepSetupDialog::rowOf(const QString& pointer) const {
  for (int r = 0; r < table_->rowCount(); ++r)
    if (table_->item(r, PointerColumn)->text() == pointer) return r;
  return -1;
}

json SweepSetupDialog::sweepDocument(QString* error) const {
  auto failWith = [&](const QString& why) {
    if (error) *error = why;
    return json();
  };
  const bool lhs = design_->currentData().toString() == QLatin1String("latin_hypercube");
  json params = json::array();
  std::vector<QString> names;
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, UseColumn)->checkState() != Qt::Checked) continue;
    const QString ptr = table_->item(r, PointerColumn)->text();
    // The field's own name when it is unique among the varied ones (a readable column), else the pointer.
    QString name = lastToken(ptr.toStdString());
    for (int q = 0; q < table_->rowCount(); ++q)
      if (q != r && table_->item(q, UseColumn)->checkState() == Qt::Checked &&
          lastToken(table_->item(q, PointerColumn)->text().toStdString()) == name)
        name = ptr;
    json p{{"name", name.toStdString()}, {"pointer", ptr.toStdString()}};
    const QString values = table_->item(r, ValuesColumn)->text().trimmed();
    if (!values.isEmpty()) {
      json list;
      if (!parseList(values, list)) return failWith(tr("%1: the values must be numbers separated by commas").arg(ptr));
      p["values"] = list;
    } else {
      bool okF = false, okT = false, okC = false;
      const double from = table_->item(r, FromColumn)->text().toDouble(&okF);
      const double to = table_->item(r, ToColumn)->text().toDouble(&okT);
      const int count = table_->item(r, CountColumn)->text().toInt(&okC);
      if (!okF || !okT) return failWith(tr("%1: From and To must be numbers").arg(ptr));
      json range{{"from", from}, {"to", to}};
      if (!lhs) {
        if (!okC) return failWith(tr("%1: Count must be a whole number").arg(ptr));
        range["count"] = count;
      }
      p["range"] = range;
    }
    params.push_back(p);
  }
  if (params.empty()) return failWith(tr("Tick at least one field to vary."));
  json doc{{"format", "jointwear-sweep"},
           {"format_version", 1},
           {"name", name_->text().trimmed().toStdString()},
           {"study", study_},  // inline: the stored study, so the sweep does not depend on a file
           {"parameters", params},
           {"design", lhs ? json{{"type", "latin_hypercube"}, {"samples", samples_->value()}, {"seed", seed_->value()}}
                          : json{{"type", "full_factorial"}}}};
  if (scheme_->currentData().toInt() >= 0) doc["scheme"] = scheme_->currentData().toInt();
  json outputs{{"statistics", statistics_->isChecked()}, {"series", series_->isChecked()}, {"wear_summary", false}};
  if (wear_->isChecked()) outputs["wear_summary"] = json{{"hours", wearHours_->value()}};
  doc["outputs"] = outputs;
  json run = json::object();
  if (cycles_->value() > 0) run["cycles"] = cycles_->value();
  if (settling_->value() >= 0) run["settling_cycles"] = settling_->value();
  if (!run.empty()) doc["run"] = run;
  if (name_->text().trimmed().isEmpty()) return failWith(tr("Give the sweep a name."));
  try {
    sweep::parseSweep(doc.dump(), ".", "sweep");  // the CLI's own check: what it refuses is refused here
  } catch (const std::exception& e) {
    return failWith(QString::fromStdString(e.what()));
  }
  return doc;
}

void SweepSetupDialog::accept() {
  QString why;
  json doc = sweepDocument(&why);
  if (doc.is_null()) {
    error_->setText(why);
    return;
  }
  accepted_ = std::move(doc);
  QDialog::accept();
}

}  // namespace jw::ui
