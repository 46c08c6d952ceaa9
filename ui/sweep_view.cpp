#include "ui/sweep_view.h"

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QScatterSeries>
#include <QSplitter>
#include <QTableView>
#include <QValueAxis>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>

namespace jw::ui {

namespace {

// Unit suffixes of the engine's column names, longest first so "_mps2" wins over "_m".
struct Suffix {
  const char* suffix;
  const char* unit;
};
const Suffix kSuffixes[] = {
    {"_m2_per_N", "m²/N"}, {"_m2ps4", "m²/s⁴"}, {"_kgm2", "kg·m²"}, {"_mps2", "m/s²"}, {"_mps", "m/s"},
    {"_m3", "m³"},         {"_rpm", "r/min"},   {"_deg", "°"},      {"_Pa", "Pa"},     {"_hz", "Hz"},
    {"_Hz", "Hz"},         {"_kg", "kg"},       {"_rel", "–"},      {"_N", "N"},       {"_m", "m"},
    {"_s", "s"}};

const Suffix* suffixOf(const std::string& name) {
  for (const Suffix& s : kSuffixes) {
    const std::string suf = s.suffix;
    if (name.size() > suf.size() && name.compare(name.size() - suf.size(), suf.size(), suf) == 0) return &s;
  }
  return nullptr;
}

QString numberText(double v) { return std::isfinite(v) ? QString::number(v, 'g', 6) : QString(); }

QString valueText(const nlohmann::json& v) {
  if (v.is_null()) return {};
  if (v.is_number()) return numberText(v.get<double>());
  return QString::fromStdString(jw::sweep::SweepTable::text(v));
}

}  // namespace

QString sweepColumnLabel(const std::string& name, const std::string& pointer) {
  if (const Suffix* s = suffixOf(name))
    return QStringLiteral("%1 [%2]")
        .arg(QString::fromStdString(name.substr(0, name.size() - std::string(s->suffix).size())), QString::fromUtf8(s->unit));
  // A parameter named without a unit ("rpm"): the unit of the field it sets ("/driver/speed_rpm").
  const std::string leaf = pointer.substr(pointer.find_last_of('/') + 1);
  if (const Suffix* s = suffixOf(leaf)) return QStringLiteral("%1 [%2]").arg(QString::fromStdString(name), QString::fromUtf8(s->unit));
  return QString::fromStdString(name);
}

// --- SweepTableModel -----------------------------------------------------------

void SweepTableModel::setTable(const jw::sweep::SweepTable& t) {
  beginResetModel();
  t_ = t;
  endResetModel();
}

int SweepTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(t_.rows.size());
}

int SweepTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : errorColumn() + 1;
}

QVariant SweepTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto& r = t_.rows[static_cast<std::size_t>(index.row())];
  const int c = index.column();
  const int np = static_cast<int>(t_.parameter_names.size());
  const bool failed = r.status == "failed";
  switch (role) {
    case Qt::DisplayRole:
      if (c == 0) return r.run_index;
      if (c == 1) return QString::fromStdString(r.status);
      if (c < 2 + np) return valueText(r.parameters[static_cast<std::size_t>(c - 2)]);
      if (c < errorColumn()) return numberText(r.outputs[static_cast<std::size_t>(c - 2 - np)]);
      return QString::fromStdString(r.error);
    case Qt::ToolTipRole:
      if (failed) return tr("Run %1 failed: %2").arg(r.run_index).arg(QString::fromStdString(r.error));
      if (r.simulation_id > 0) return tr("Run %1: simulation %2 (double-click to open it)").arg(r.run_index).arg(r.simulation_id);
      return tr("Run %1: %2").arg(r.run_index).arg(QString::fromStdString(r.status));
    case Qt::BackgroundRole:
      if (failed) return QColor(255, 222, 222);
      if (r.status != "done") return QColor(238, 238, 238);
      return {};
    case Qt::ForegroundRole:
      if (failed && (c == 1 || c == errorColumn())) return QColor(160, 0, 0);
      return {};
    case Qt::TextAlignmentRole:
      if (c == 0 || (c >= 2 && c < errorColumn())) return int(Qt::AlignRight | Qt::AlignVCenter);
      return {};
    default:
      return {};
  }
}

QVariant SweepTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal || role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, o, role);
  const int np = static_cast<int>(t_.parameter_names.size());
  if (section == 0) return tr("run");
  if (section == 1) return tr("status");
  if (section < 2 + np)
    return sweepColumnLabel(t_.parameter_names[static_cast<std::size_t>(section - 2)],
                            t_.parameter_pointers.size() > static_cast<std::size_t>(section - 2)
                                ? t_.parameter_pointers[static_cast<std::size_t>(section - 2)]
                                : std::string());
  if (section < errorColumn()) return sweepColumnLabel(t_.output_names[static_cast<std::size_t>(section - 2 - np)]);
  if (section == errorColumn()) return tr("error");
  return {};
}

// --- SweepView -----------------------------------------------------------------

SweepView::SweepView(QWidget* parent) : QWidget(parent) {
  model_ = new SweepTableModel(this);
  title_ = new QLabel(tr("Select a sweep in the project tree."));
  QFont f = title_->font();
  f.setBold(true);
  title_->setFont(f);

  view_ = new QTableView;
  view_->setObjectName(QStringLiteral("sweepTable"));
  view_->setModel(model_);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view_->verticalHeader()->hide();
  view_->horizontalHeader()->setStretchLastSection(true);
  connect(view_, &QAbstractItemView::doubleClicked, this, [this](const QModelIndex& idx) {
    if (!idx.isValid()) return;
    const auto& r = table().rows.at(static_cast<std::size_t>(idx.row()));
    if (r.simulation_id > 0 && r.status == "done") emit openSimulationRequested(r.simulation_id);
  });

  x_ = new QComboBox;
  x_->setObjectName(QStringLiteral("sweepX"));
  y_ = new QComboBox;
  y_->setObjectName(QStringLiteral("sweepY"));
  group_ = new QComboBox;
  group_->setObjectName(QStringLiteral("sweepGroup"));
  for (QComboBox* c : {x_, y_, group_}) {
    c->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    connect(c, &QComboBox::currentIndexChanged, this, &SweepView::replot);
  }
  auto* csv = new QPushButton(tr("Export table (CSV)…"));
  csv->setObjectName(QStringLiteral("sweepCsvButton"));
  connect(csv, &QPushButton::clicked, this, &SweepView::exportCsvDialog);
  auto* png = new QPushButton(tr("Export chart (PNG)…"));
  png->setObjectName(QStringLiteral("sweepPngButton"));
  connect(png, &QPushButton::clicked, this, &SweepView::exportPngDialog);

  auto* controls = new QHBoxLayout;
  controls->addWidget(new QLabel(tr("Y (output):")));
  controls->addWidget(y_);
  controls->addSpacing(12);
  controls->addWidget(new QLabel(tr("X (parameter):")));
  controls->addWidget(x_);
  controls->addSpacing(12);
  controls->addWidget(new QLabel(tr("Colour by:")));
  controls->addWidget(group_);
  controls->addStretch(1);
  controls->addWidget(csv);
  controls->addWidget(png);

  auto* chart = new QChart;
  chart->legend()->setAlignment(Qt::AlignRight);
  chart->setMargins(QMargins(4, 4, 4, 4));
  chart_ = new QChartView(chart);
  chart_->setObjectName(QStringLiteral("sweepChart"));
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(220);

  auto* plot = new QWidget;
  auto* pl = new QVBoxLayout(plot);
  pl->setContentsMargins(0, 0, 0, 0);
  pl->addLayout(controls);
  pl->addWidget(chart_, 1);

  auto* split = new QSplitter(Qt::Vertical);
  split->setChildrenCollapsible(false);
  split->addWidget(view_);
  split->addWidget(plot);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(title_);
  layout->addWidget(split, 1);
}

void SweepView::setTable(const jw::sweep::SweepTable& table) {
  model_->setTable(table);
  int done = 0, failed = 0;
  for (const auto& r : table.rows) {
    done += r.status == "done";
    failed += r.status == "failed";
  }
  title_->setText(tr("Sweep %1 \"%2\": %3 runs, %4 done, %5 failed")
                      .arg(table.sweep_id)
                      .arg(QString::fromStdString(table.name))
                      .arg(table.rows.size())
                      .arg(done)
                      .arg(failed));
  view_->resizeColumnsToContents();
  fillCombos();
  replot();
}

void SweepView::fillCombos() {
  const auto& t = table();
  for (QComboBox* c : {x_, y_, group_}) {
    c->blockSignals(true);
    c->clear();
  }
  for (std::size_t p = 0; p < t.parameter_names.size(); ++p) {
    const QString label = sweepColumnLabel(t.parameter_names[p], p < t.parameter_pointers.size() ? t.parameter_pointers[p] : "");
    x_->addItem(label, static_cast<int>(p));
  }
  group_->addItem(tr("(none)"), -1);
  for (std::size_t p = 0; p < t.parameter_names.size(); ++p) group_->addItem(x_->itemText(static_cast<int>(p)), static_cast<int>(p));
  for (std::size_t o = 0; o < t.output_names.size(); ++o) y_->addItem(sweepColumnLabel(t.output_names[o]), static_cast<int>(o));
  // A useful first picture: the rms acceleration against the first parameter, coloured by the second.
  if (const int rms = t.outputColumn("accel_rms_mps2"); rms >= 0) y_->setCurrentIndex(rms);
  if (t.parameter_names.size() >= 2) group_->setCurrentIndex(2);
  for (QComboBox* c : {x_, y_, group_}) c->blockSignals(false);
}

std::vector<QScatterSeries*> SweepView::series() const {
  std::vector<QScatterSeries*> out;
  for (QAbstractSeries* s : chart_->chart()->series())
    if (auto* sc = qobject_cast<QScatterSeries*>(s)) out.push_back(sc);
  return out;
}

void SweepView::replot() {
  QChart* chart = chart_->chart();
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) {
    chart->removeAxis(a);
    delete a;
  }
  categories_.clear();
  const auto& t = table();
  const int xp = x_->currentData().isValid() ? x_->currentData().toInt() : -1;
  const int yo = y_->currentData().isValid() ? y_->currentData().toInt() : -1;
  int gp = group_->currentData().isValid() ? group_->currentData().toInt() : -1;
  if (gp == xp) gp = -1;  // colouring by the X parameter says nothing
  if (xp < 0 || yo < 0) {
    chart->setTitle(tr("No runs with outputs yet"));
    return;
  }
  const bool numeric = t.parameterIsNumeric(xp);
  if (!numeric)  // categories in first-appearance order
    for (const auto& r : t.rows) {
      const QString v = valueText(r.parameters[static_cast<std::size_t>(xp)]);
      if (!categories_.contains(v)) categories_ << v;
    }
  std::map<QString, QScatterSeries*> byGroup;
  std::vector<QScatterSeries*> order;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& r : t.rows) {
    const double y = r.outputs[static_cast<std::size_t>(yo)];
    const auto& xv = r.parameters[static_cast<std::size_t>(xp)];
    const double x = numeric ? jw::sweep::SweepTable::number(xv) : categories_.indexOf(valueText(xv));
    if (!std::isfinite(x) || !std::isfinite(y)) continue;  // failed or not run: no point
    const QString key = gp >= 0 ? valueText(r.parameters[static_cast<std::size_t>(gp)]) : QString();
    QScatterSeries*& s = byGroup[key];
    if (!s) {
      s = new QScatterSeries;
      s->setMarkerSize(10);
      s->setName(gp >= 0 ? QStringLiteral("%1 = %2").arg(group_->currentText(), key) : y_->currentText());
      order.push_back(s);
    }
    s->append(x, y);
    xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  }
  chart->setTitle(tr("%1 against %2").arg(y_->currentText(), x_->currentText()));
  chart->legend()->setVisible(gp >= 0);
  auto* ay = new QValueAxis;
  ay->setTitleText(y_->currentText());
  QAbstractAxis* ax = nullptr;
  if (numeric) {
    auto* v = new QValueAxis;
    if (order.empty()) xmin = 0, xmax = 1;
    const double pad = xmax > xmin ? 0.05 * (xmax - xmin) : std::max(1e-12, 0.05 * std::abs(xmax));
    v->setRange(xmin - pad, xmax + pad);
    v->applyNiceNumbers();  // round tick values
    ax = v;
  } else {
    auto* c = new QCategoryAxis;
    c->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
    for (int i = 0; i < categories_.size(); ++i) c->append(categories_[i], i);
    c->setRange(-0.5, std::max<qsizetype>(1, categories_.size()) - 0.5);
    ax = c;
  }
  ax->setTitleText(x_->currentText());
  if (order.empty()) {
    ymin = 0, ymax = 1;
  }
  const double ypad = ymax > ymin ? 0.08 * (ymax - ymin) : std::max(1e-12, 0.05 * std::abs(ymax));
  ay->setRange(ymin - ypad, ymax + ypad);
  ay->applyNiceNumbers();
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (QScatterSeries* s : order) {
    chart->addSeries(s);
    s->attachAxis(ax);
    s->attachAxis(ay);
  }
}

bool SweepView::exportCsv(const QString& path, QString* error) const {
  QSaveFile f(path);  // written under a temporary name, renamed only once complete
  if (!f.open(QIODevice::WriteOnly) || f.write(QByteArray::fromStdString(table().toCsv())) < 0 || !f.commit()) {
    if (error) *error = tr("Cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

bool SweepView::exportPng(const QString& path, QString* error) {
  const QImage img = chart_->grab().toImage();
  if (img.isNull() || !img.save(path, "PNG")) {
    if (error) *error = tr("Cannot write %1").arg(path);
    return false;
  }
  return true;
}

void SweepView::exportCsvDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export Sweep Table"), QStringLiteral("sweep.csv"),
                                                    tr("CSV (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportCsv(path, &error)) QMessageBox::warning(this, tr("Export Sweep Table"), error);
}

void SweepView::exportPngDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export Sweep Chart"), QStringLiteral("sweep.png"),
                                                    tr("PNG image (*.png)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportPng(path, &error)) QMessageBox::warning(this, tr("Export Sweep Chart"), error);
}

}  // namespace jw::ui
