#include "ui/comparison_view.h"

#include "ui/analysis_panel.h"

#include <QApplication>
#include <QClipboard>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QLineSeries>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QSaveFile>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolBar>
#include <QVBoxLayout>

#include <cmath>

#include "ui/acceleration_chart.h"

namespace jw::ui {

ComparisonView::ComparisonView(QWidget* parent) : QWidget(parent) {
  accel_ = new AccelerationChart;
  accel_->setObjectName(QStringLiteral("accelerationChart"));
  disp_ = new AccelerationChart;
  disp_->setObjectName(QStringLiteral("displacementChart"));
  disp_->setValueAxisTitle(tr("Slider displacement x [mm]"));
  vel_ = new AccelerationChart;
  vel_->setObjectName(QStringLiteral("velocityChart"));
  vel_->setValueAxisTitle(tr("Slider velocity v [m/s]"));
  resid_ = new AccelerationChart;
  resid_->setObjectName(QStringLiteral("residualChart"));
  resid_->setValueAxisTitle(tr("Residual Δa [m/s²]"));

  table_ = new QTableWidget;
  table_->setObjectName(QStringLiteral("statisticsTable"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  notes_ = new QPlainTextEdit;
  notes_->setReadOnly(true);
  notes_->setMaximumBlockCount(500);
  notes_->setPlaceholderText(tr("Notes on the data used appear here."));
  auto* statsPage = new QSplitter(Qt::Vertical);
  statsPage->addWidget(table_);
  statsPage->addWidget(notes_);
  statsPage->setStretchFactor(0, 3);
  statsPage->setStretchFactor(1, 1);

  tabs_ = new QTabWidget;
  tabs_->setObjectName(QStringLiteral("comparisonTabs"));
  tabs_->addTab(accel_, tr("Acceleration"));
  tabs_->addTab(disp_, tr("Displacement"));
  tabs_->addTab(vel_, tr("Velocity"));
  tabs_->addTab(resid_, tr("Residual"));
  tabs_->addTab(statsPage, tr("Statistics (Table 7)"));
  analysis_ = new AnalysisPanel;
  analysis_->setObjectName(QStringLiteral("analysisPanel"));
  tabs_->addTab(analysis_, tr("Loop closure"));

  auto* bar = new QToolBar;
  bar->setObjectName(QStringLiteral("comparisonToolBar"));
  bar->setIconSize(QSize(16, 16));
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  QAction* z = bar->addAction(tr("Zoom 120–240°"), this, &ComparisonView::zoomToDeadCentreRange);
  z->setObjectName(QStringLiteral("zoomDeadCentre"));
  z->setToolTip(tr("Show crank angles 120-240 degrees on every chart"));
  bar->addAction(tr("0–360°"), this, &ComparisonView::resetZoom)->setObjectName(QStringLiteral("zoomReset"));
  bar->addSeparator();
  bar->addAction(tr("Export chart…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Chart"), {}, tr("PNG image (*.png);;SVG drawing (*.svg)"));
    if (path.isEmpty()) return;
    QString error;
    if (!exportCurrentChart(path, &error)) QMessageBox::warning(this, tr("Export Chart"), error);
  });
  bar->addAction(tr("Copy table"), this, &ComparisonView::copyStatistics)->setObjectName(QStringLiteral("copyTable"));
  bar->addAction(tr("Export table CSV…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Table"), {}, tr("CSV (*.csv)"));
    if (path.isEmpty()) return;
    QString error;
    if (!exportStatisticsCsv(path, &error)) QMessageBox::warning(this, tr("Export Table"), error);
  });
  bar->addSeparator();
  bar->addAction(tr("Save comparison"), this, &ComparisonView::saveComparisonRequested)
      ->setObjectName(QStringLiteral("saveComparison"));

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addWidget(bar);
  layout->addWidget(tabs_, 1);

  connect(tabs_, &QTabWidget::currentChanged, this, &ComparisonView::applyPending);
  // One crank-angle cursor and one angle range across the tabs.
  for (AccelerationChart* c : {accel_, disp_, vel_, resid_}) {
    connect(c, &AccelerationChart::cursorMoved, this, [this, c](double a) {
      if (syncing_) return;
      syncing_ = true;
      for (AccelerationChart* o : {accel_, disp_, vel_, resid_})
        if (o != c) o->setCursorAngle(a);
      syncing_ = false;
    });
    connect(c, &AccelerationChart::angleRangeChanged, this, [this, c](double lo, double hi) {
      if (syncing_) return;
      syncing_ = true;
      for (AccelerationChart* o : {accel_, disp_, vel_, resid_})
        if (o != c) o->zoomToAngles(lo, hi);
      syncing_ = false;
    });
  }
  // A source hidden from the legend of one quantity is hidden from the others (the same
  // key on the acceleration, displacement and velocity tabs; residuals have their own).
  for (AccelerationChart* c : {accel_, disp_, vel_})
    connect(c, &AccelerationChart::curveVisibilityToggled, this, [this, c](const QString& key, bool visible) {
      if (visible) hidden_.remove(key);
      else hidden_.insert(key);
      for (AccelerationChart* o : {accel_, disp_, vel_})
        if (o != c) o->setKeyVisible(key, visible);
    });
}

AccelerationChart* ComparisonView::currentChart() const {
  switch (tabs_->currentIndex()) {
    case DisplacementTab: return disp_;
    case VelocityTab: return vel_;
    case ResidualTab: return resid_;
    default: return accel_;
  }
}

namespace {
std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v);
  for (double& x : out) x *= k;
  return out;
}
}  // namespace

void ComparisonView::setData(const ComparisonData& data, const QString& title) {
  data_ = data;
  const double lo = accel_->visibleFrom_deg(), hi = accel_->visibleTo_deg();
  accel_->setTitle(tr("Slider acceleration — %1").arg(title));
  disp_->setTitle(tr("Slider displacement — %1").arg(title));
  vel_->setTitle(tr("Slider velocity — %1").arg(title));
  resid_->setTitle(data.sources.size() > 1 && data.sources[1].kind == QLatin1String("experiment")
                       ? tr("Residual: measured minus simulated")
                       : tr("Residual: simulated minus ideal joints"));
  std::vector<std::pair<QString, AccelerationCurve>> a, x, v, r;
  QSet<QString> keys;
  for (const SourceCurves& s : data.sources) {
    const QString key = QStringLiteral("%1/%2/%3/%4").arg(s.kind).arg(s.id).arg(s.label).arg(s.angle_deg.size());
    keys.insert(key);
    AccelerationCurve c;
    c.name = s.label;
    c.colour = s.colour;
    c.dashed = s.dashed;
    c.width = s.kind == QLatin1String("experiment") ? 2.4 : (s.dashed ? 1.6 : 1.4);
    c.crankAngle_deg = s.angle_deg;
    if (!s.accel_mps2.empty()) {
      c.accel_mps2 = s.accel_mps2;
      c.spread = s.accelSpread_mps2;
      a.push_back({key, c});
    }
    c.spread.clear();
    if (s.disp_m.size() == s.angle_deg.size() && !s.disp_m.empty()) {
      c.accel_mps2 = scaled(s.disp_m, 1e3);
      x.push_back({key, c});
    }
    if (s.vel_mps.size() == s.angle_deg.size() && !s.vel_mps.empty()) {
      c.accel_mps2 = s.vel_mps;
      v.push_back({key, c});
    }
  }
  for (const ResidualCurve& rc : data.residuals) {
    AccelerationCurve c;
    c.name = rc.label;
    c.colour = rc.colour;
    c.width = 1.2;
    c.crankAngle_deg = rc.angle_deg;
    c.accel_mps2 = rc.residual_mps2;
    r.push_back({rc.label + QString::number(rc.angle_deg.size()), c});
  }
  hidden_.intersect(keys);  // a source no longer shown is forgotten: shown again, it is visible
  pending_[AccelerationTab] = std::move(a);
  pending_[DisplacementTab] = std::move(x);
  pending_[VelocityTab] = std::move(v);
  pending_[ResidualTab] = std::move(r);
  for (bool& d : dirty_) d = true;
  applyPending(tabs_->currentIndex());
  fillTable();
  analysis_->setData(data);
  notes_->setPlainText(data.notes.join('\n'));
  setAngleRange(lo, hi);
}

void ComparisonView::applyPending(int tab) {
  if (tab < 0 || tab > ResidualTab || !dirty_[tab]) return;
  AccelerationChart* charts[] = {accel_, disp_, vel_, resid_};
  if (tab != ResidualTab)  // what the legends of the other quantities hid
    for (const auto& [key, curve] : pending_[tab]) charts[tab]->setKeyVisible(key, !hidden_.contains(key));
  charts[tab]->setCurves(pending_[tab]);
  charts[tab]->zoomToAngles(accel_->visibleFrom_deg(), accel_->visibleTo_deg());
  dirty_[tab] = false;
}

void ComparisonView::fillTable() {
  const QStringList headers = {tr("Scheme"), tr("Source"), tr("max [m/s²]"), tr("min [m/s²]"), tr("mean |a| [m/s²]"),
                               tr("RMS [m/s²]"), tr("MSD from ideal [m²/s⁴]")};
  table_->clear();
  table_->setColumnCount(headers.size());
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(data_.rows.size() + data_.changes.size()));
  auto num = [](double v, bool pct) {
    if (!std::isfinite(v)) return QStringLiteral("–");
    return pct ? QStringLiteral("%1 %").arg(v, 0, 'f', 2) : QString::number(v, 'g', 5);
  };
  int row = 0;
  auto put = [&](const QString& scheme, const QString& source, const signal::CurveStatistics& s, bool pct,
                 const QColor& colour) {
    const QStringList cells = {scheme, source, num(s.max_mps2, pct), num(s.min_mps2, pct), num(s.mean_abs_mps2, pct),
                               num(s.rms_mps2, pct), num(s.msd_from_ideal_m2ps4, pct)};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (c >= 2) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      if (c == 0 && colour.isValid()) item->setForeground(colour);
      if (pct) {
        QFont f = item->font();
        f.setItalic(true);
        item->setFont(f);
      }
      table_->setItem(row, c, item);
    }
    ++row;
  };
  for (const auto& r : data_.rows) {
    const QString scheme = QString::fromStdString(r.scheme);
    put(scheme, QString::fromStdString(r.source), r.stats, false,
        schemeColour(scheme, r.source.rfind("experiment", 0) == 0));
  }
  // Change rows as core labels them ("coating: 2 -> 3"); the paper's figure in the source column.
  for (const auto& c : data_.changes) {
    QString source = tr("change, %1 → %2")
                         .arg(QString::fromStdString(data_.rows[c.from].source), QString::fromStdString(data_.rows[c.to].source));
    if (std::isfinite(c.paper_msd_percent)) source += tr("; paper: MSD %1 %").arg(c.paper_msd_percent, 0, 'f', 2);
    put(QString::fromStdString(c.label).replace(QStringLiteral("->"), QStringLiteral("→")), source, c.percent, true, {});
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
}

void ComparisonView::appendLive(qint64 id, const QString& label, const QColor& colour,
                                const std::vector<double>& angle, const std::vector<double>& accel,
                                const std::vector<double>& disp, const std::vector<double>& vel) {
  if (angle.empty()) return;
  auto it = std::find_if(live_.begin(), live_.end(), [id](const Live& l) { return l.id == id; });
  if (it == live_.end()) {
    Live l;
    l.id = id;
    l.curve.name = tr("%1 (running)").arg(label);
    l.curve.colour = colour;
    l.curve.width = 1.4;
    live_.push_back(l);
    it = live_.end() - 1;
  }
  // Split at a new revolution: the curve then shows the cycle being computed. The whole
  // revolution is handed over with replace(): QXYSeries::append() of many points costs
  // O(n) per point in Qt Charts and would stall the GUI thread.
  Live& L = *it;
  L.received += angle.size();
  for (size_t i = 0; i < angle.size(); ++i) {
    if (L.lastAngle >= 0 && angle[i] < L.lastAngle - 180.0) {
      L.a.clear(), L.x.clear(), L.v.clear();
    }
    // A live preview: one point per degree is plenty (the stored run replaces it).
    const bool keep = L.lastAngle < 0 || angle[i] < L.lastAngle || angle[i] - L.lastAngle >= 1.0;
    if (!keep) continue;
    L.lastAngle = angle[i];
    L.a.append(QPointF(angle[i], accel[i]));
    if (i < disp.size()) L.x.append(QPointF(angle[i], disp[i] * 1e3));
    if (i < vel.size()) L.v.append(QPointF(angle[i], vel[i]));
  }
  // Drawn on the chart shown only; a chart's live series is made when its tab is first
  // shown during the run (each new series costs Qt Charts a legend and layout pass).
  const int tab = tabs_->currentIndex();
  auto draw = [&L](AccelerationChart* chart, QLineSeries*& series, const QList<QPointF>& points) {
    if (!series) series = chart->addCurve(L.curve);
    chart->appendPoints(series, points, true);
  };
  if (tab == AccelerationTab || tab > VelocityTab) draw(accel_, L.accel, L.a);
  if (tab == DisplacementTab) draw(disp_, L.disp, L.x);
  if (tab == VelocityTab) draw(vel_, L.vel, L.v);
}

void ComparisonView::removeLive(qint64 id) {
  auto it = std::find_if(live_.begin(), live_.end(), [id](const Live& l) { return l.id == id; });
  if (it == live_.end()) return;
  for (auto [chart, s] : {std::pair{accel_, it->accel}, {disp_, it->disp}, {vel_, it->vel}}) chart->removeCurve(s);
  live_.erase(it);
}

size_t ComparisonView::liveSamplesReceived(qint64 id) const {
  for (const Live& l : live_)
    if (l.id == id) return l.received;
  return 0;
}

int ComparisonView::livePointCount(qint64 id) const {
  for (const Live& l : live_)
    if (l.id == id) return l.accel ? static_cast<int>(l.accel->count()) : 0;
  return 0;
}

void ComparisonView::setAngleRange(double lo, double hi) {
  syncing_ = true;
  for (AccelerationChart* c : {accel_, disp_, vel_, resid_}) c->zoomToAngles(lo, hi);
  syncing_ = false;
}

void ComparisonView::zoomToDeadCentreRange() { setAngleRange(120.0, 240.0); }
void ComparisonView::resetZoom() { setAngleRange(0.0, 360.0); }

QString ComparisonView::statisticsText() const {
  QString text = tr("Slider acceleration over one steady crank cycle (%1 r/min), m/s^2; msd from the ideal-joint "
                    "curve in m^2/s^4\n")
                     .arg(data_.crankSpeed_rpm, 0, 'g', 4);
  return text + data_.tableText;
}

void ComparisonView::copyStatistics() const { QApplication::clipboard()->setText(statisticsText()); }

bool ComparisonView::exportStatisticsCsv(const QString& path, QString* error) const {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) {
    if (error) *error = tr("Cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  f.write(statisticsCsv(data_).toUtf8());
  if (!f.commit()) {
    if (error) *error = tr("Cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

bool ComparisonView::exportCurrentChart(const QString& path, QString* error) {
  AccelerationChart* c = currentChart();
  return QFileInfo(path).suffix().compare(QLatin1String("svg"), Qt::CaseInsensitive) == 0 ? c->exportSvg(path, error)
                                                                                         : c->exportPng(path, error);
}

}  // namespace jw::ui
