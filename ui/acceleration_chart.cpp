#include "ui/acceleration_chart.h"

#include <QAreaSeries>
#include <QChart>
#include <QFileInfo>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QSvgGenerator>
#include <QValueAxis>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace jw::ui {

// The chart is given to the base constructor: QChartView(parent) would make a default chart
// that a later setChart() releases without deleting (a leak).
AccelerationChart::AccelerationChart(QWidget* parent) : QChartView(new QChart, parent) {
  QChart* chart = this->chart();
  chart->setTheme(QChart::ChartThemeLight);
  chart->setMargins(QMargins(8, 8, 12, 4));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  chart->legend()->hide();  // our own legend below (layoutLegend): Qt's cuts long names to "…"
  QFont titleFont = chart->titleFont();
  titleFont.setPointSizeF(titleFont.pointSizeF() + 1.0);
  titleFont.setBold(true);
  chart->setTitleFont(titleFont);

  axisAngle_ = new QValueAxis;
  axisAngle_->setTitleText(QStringLiteral("Crank angle θ [deg]"));
  axisAngle_->setRange(0.0, 360.0);
  axisAngle_->setTickCount(9);  // every 45 deg
  axisAngle_->setMinorTickCount(2);
  axisAngle_->setLabelFormat("%.0f");
  axisAccel_ = new QValueAxis;
  axisAccel_->setTitleText(QStringLiteral("Slider acceleration a [m/s²]"));
  axisAccel_->setLabelFormat("%.1f");
  axisAccel_->setMinorTickCount(1);
  axisAccel_->setRange(-1.0, 1.0);
  axisAccel_->setTickInterval(0.5);  // (fitAxes sets it for what is drawn)
  axisAccel_->setTickAnchor(0.0);
  axisAccel_->setTickType(QValueAxis::TicksDynamic);  // ticks at round values inside the fitted range
  chart->addAxis(axisAngle_, Qt::AlignBottom);
  chart->addAxis(axisAccel_, Qt::AlignLeft);

  setRenderHint(QPainter::Antialiasing);
  setFrameShape(QFrame::NoFrame);
  setBackgroundBrush(chart->backgroundBrush());
  setRubberBand(QChartView::HorizontalRubberBand);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);

  cursorLine_ = new QGraphicsLineItem(chart);
  cursorLine_->setPen(QPen(QColor(60, 60, 60, 160), 1.0, Qt::DashLine));
  cursorLine_->setZValue(20);
  cursorLine_->hide();
  readoutBox_ = new QGraphicsRectItem(chart);
  readoutBox_->setBrush(QColor(255, 255, 255, 225));
  readoutBox_->setPen(QPen(QColor(150, 150, 150)));
  readoutBox_->setZValue(21);
  readoutBox_->hide();
  readoutText_ = new QGraphicsSimpleTextItem(readoutBox_);
  QFont f = readoutText_->font();
  f.setPointSizeF(f.pointSizeF() - 0.5);
  readoutText_->setFont(f);
  connect(axisAngle_, &QValueAxis::rangeChanged, this, [this](qreal lo, qreal hi) {
    updateCursorGraphics();
    emit angleRangeChanged(lo, hi);
  });
}

void AccelerationChart::setTitle(const QString& title) { chart()->setTitle(title); }
void AccelerationChart::setValueAxisTitle(const QString& title) { axisAccel_->setTitleText(title); }

QLineSeries* AccelerationChart::addCurve(const AccelerationCurve& curve) {
  QLineSeries* series = addCurveUnfitted(curve);
  layoutLegend();
  fitAxes();
  return series;
}

QLineSeries* AccelerationChart::addCurveUnfitted(const AccelerationCurve& curve) {
  const size_t n = std::min(curve.crankAngle_deg.size(), curve.accel_mps2.size());
  lastBand_ = nullptr;
  auto* series = new QLineSeries;
  series->setName(curve.name);
  QList<QPointF> points;
  points.reserve(static_cast<qsizetype>(n));
  for (size_t i = 0; i < n; ++i) points.append(QPointF(curve.crankAngle_deg[i], curve.accel_mps2[i]));

  if (curve.spread.size() == n && n > 0) {
    // The band first, so the line is drawn over it.
    QList<QPointF> up, down;
    up.reserve(static_cast<qsizetype>(n));
    down.reserve(static_cast<qsizetype>(n));
    for (size_t i = 0; i < n; ++i) {
      up.append(QPointF(curve.crankAngle_deg[i], curve.accel_mps2[i] + curve.spread[i]));
      down.append(QPointF(curve.crankAngle_deg[i], curve.accel_mps2[i] - curve.spread[i]));
    }
    auto* upper = new QLineSeries;
    auto* lower = new QLineSeries;
    upper->replace(up);
    lower->replace(down);
    // QAreaSeries(upper, lower) leaves the two bounds to the caller: the band owns them here,
    // so the chart's removeSeries + delete (and removeAllSeries) free them with it.
    auto* band = new QAreaSeries;
    upper->setParent(band);
    lower->setParent(band);
    band->setUpperSeries(upper);
    band->setLowerSeries(lower);
    band->setName(curve.name + tr(" ±1σ between trials"));
    QColor fill = curve.colour.isValid() ? curve.colour : QColor(120, 120, 200);
    fill.setAlpha(60);
    band->setBrush(fill);
    band->setPen(Qt::NoPen);
    chart()->addSeries(band);
    lastBand_ = band;
    band->attachAxis(axisAngle_);
    band->attachAxis(axisAccel_);
  }
  // Added and attached while empty, then filled: Qt Charts lays the points out once, not
  // again for each axis attached and for the pen.
  chart()->addSeries(series);
  series->attachAxis(axisAngle_);
  series->attachAxis(axisAccel_);
  QPen pen = series->pen();  // the theme's colour, unless the caller chose one
  if (curve.colour.isValid()) pen.setColor(curve.colour);
  pen.setWidthF(curve.width);
  if (curve.dashed) pen.setStyle(Qt::DashLine);
  series->setPen(pen);
  series->replace(points);
  addLegendEntry(series, lastBand_);
  return series;
}

void AccelerationChart::appendPoints(QLineSeries* series, const QList<QPointF>& points, bool replace) {
  if (!series) return;
  if (replace) series->replace(points);
  else series->append(points);
  if (!series->isVisible()) return;  // a hidden curve does not set the value range
  // Refit only when a new point leaves the value range (fitting walks every series).
  for (const QPointF& p : points)
    if (std::isfinite(p.y()) && (p.y() < axisAccel_->min() || p.y() > axisAccel_->max())) {
      fitAxes();
      break;
    }
}

void AccelerationChart::setCurves(const std::vector<std::pair<QString, AccelerationCurve>>& curves) {
  auto drop = [this](const Keyed& k) {
    removeLegendEntry(k.line);
    for (QAbstractSeries* s : {static_cast<QAbstractSeries*>(k.line), static_cast<QAbstractSeries*>(k.band)}) {
      if (!s) continue;
      chart()->removeSeries(s);
      delete s;
    }
  };
  // The first curve is the reference: if it changes, everything is redrawn so it stays first.
  const bool sameFirst = !keyed_.empty() && !curves.empty() && keyed_.front().key == curves.front().first;
  if (!sameFirst) {
    for (const Keyed& k : keyed_) drop(k);
    keyed_.clear();
  }
  // Otherwise only what changed: curves no longer wanted go, new ones are added.
  std::vector<Keyed> kept;
  for (const Keyed& k : keyed_) {
    const bool wanted = std::any_of(curves.begin(), curves.end(), [&](const auto& c) { return c.first == k.key; });
    if (wanted) kept.push_back(k);
    else drop(k);
  }
  keyed_ = std::move(kept);
  // A hidden curve stays hidden while its key is given; a key no longer given is forgotten
  // (checked again in the project tree, a curve comes back shown).
  QSet<QString> given;
  for (const auto& c : curves) given.insert(c.first);
  hiddenKeys_.intersect(given);
  for (const auto& [key, curve] : curves) {
    const bool shown = std::any_of(keyed_.begin(), keyed_.end(), [&](const Keyed& k) { return k.key == key; });
    if (shown) continue;
    QLineSeries* line = addCurveUnfitted(decimatedForDisplay(curve));  // fitted once, below
    keyed_.push_back({key, line, lastBand_});
    if (hiddenKeys_.contains(key)) showCurve(line, false);
  }
  layoutLegend();
  fitAxes();
}

AccelerationCurve AccelerationChart::decimatedForDisplay(const AccelerationCurve& c, int maxPoints) {
  const size_t n = std::min(c.crankAngle_deg.size(), c.accel_mps2.size());
  if (n <= static_cast<size_t>(maxPoints) || maxPoints < 6) return c;
  AccelerationCurve out = c;
  out.crankAngle_deg.clear();
  out.accel_mps2.clear();
  out.spread.clear();
  const bool spread = c.spread.size() == n;
  const size_t buckets = static_cast<size_t>(maxPoints) / 3;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = b * n / buckets, hi = std::max(lo + 1, (b + 1) * n / buckets);
    size_t imin = lo, imax = lo;
    for (size_t i = lo; i < hi; ++i) {
      if (c.accel_mps2[i] < c.accel_mps2[imin]) imin = i;
      if (c.accel_mps2[i] > c.accel_mps2[imax]) imax = i;
    }
    std::vector<size_t> pick{lo, imin, imax};
    std::sort(pick.begin(), pick.end());
    pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
    for (size_t i : pick) {
      out.crankAngle_deg.push_back(c.crankAngle_deg[i]);
      out.accel_mps2.push_back(c.accel_mps2[i]);
      if (spread) out.spread.push_back(c.spread[i]);
    }
  }
  out.crankAngle_deg.push_back(c.crankAngle_deg[n - 1]);
  out.accel_mps2.push_back(c.accel_mps2[n - 1]);
  if (spread) out.spread.push_back(c.spread[n - 1]);
  return out;
}

void AccelerationChart::clearCurves() {
  keyed_.clear();
  for (const LegendEntry& e : legend_) delete e.box;  // with its swatch and text
  legend_.clear();
  hiddenKeys_.clear();
  chart()->removeAllSeries();
  readout_.clear();
  layoutLegend();
  fitAxes();
  updateCursorGraphics();
}

void AccelerationChart::removeCurve(QLineSeries* series) {
  if (!series) return;
  QAreaSeries* band = nullptr;
  for (const LegendEntry& e : legend_)
    if (e.line == series) band = e.band;
  keyed_.erase(std::remove_if(keyed_.begin(), keyed_.end(), [series](const Keyed& k) { return k.line == series; }),
               keyed_.end());
  removeLegendEntry(series);
  for (QAbstractSeries* s : {static_cast<QAbstractSeries*>(series), static_cast<QAbstractSeries*>(band)}) {
    if (!s || !chart()->series().contains(s)) continue;
    chart()->removeSeries(s);
    delete s;
  }
  layoutLegend();
  fitAxes();
}

QString AccelerationChart::keyOf(const QLineSeries* series) const {
  for (const Keyed& k : keyed_)
    if (k.line == series) return k.key;
  return {};
}

void AccelerationChart::showCurve(QLineSeries* series, bool visible) {
  if (!series) return;
  series->setVisible(visible);
  for (LegendEntry& e : legend_)
    if (e.line == series) {
      if (e.band) e.band->setVisible(visible);
      styleLegendEntry(e);
    }
}

void AccelerationChart::setCurveVisible(QLineSeries* series, bool visible) {
  if (!series) return;
  const QString key = keyOf(series);
  if (!key.isEmpty()) {
    if (visible) hiddenKeys_.remove(key);
    else hiddenKeys_.insert(key);
  }
  showCurve(series, visible);
  fitAxes();
  if (cursorAngle_ >= 0.0) setCursorAngle(cursorAngle_);  // the readout lists the curves shown
}

void AccelerationChart::setKeyVisible(const QString& key, bool visible) {
  if (visible) hiddenKeys_.remove(key);
  else hiddenKeys_.insert(key);
  for (const Keyed& k : keyed_)
    if (k.key == key && k.line && k.line->isVisible() != visible) setCurveVisible(k.line, visible);
}

namespace {
// `text` in lines no wider than `maxWidth`, broken at spaces (a longer word keeps its line).
QStringList wrappedLines(const QString& text, const QFontMetricsF& fm, double maxWidth) {
  if (fm.horizontalAdvance(text) <= maxWidth) return {text};
  QStringList lines;
  QString line;
  for (const QString& word : text.split(QLatin1Char(' '))) {
    const QString candidate = line.isEmpty() ? word : line + QLatin1Char(' ') + word;
    if (!line.isEmpty() && fm.horizontalAdvance(candidate) > maxWidth) {
      lines << line;
      line = word;
    } else {
      line = candidate;
    }
  }
  lines << line;
  return lines;
}

constexpr double kLegendSide_px = 10.0;    // free space left and right of the rows
constexpr double kLegendSwatch_px = 22.0;  // the line sample
constexpr double kLegendGap_px = 5.0;      // sample to text
constexpr double kLegendSpacing_px = 18.0; // between entries of a row
constexpr double kLegendRowGap_px = 3.0;
constexpr int kBottomMargin_px = 4;        // below the legend (the chart's margin without one)
}  // namespace

void AccelerationChart::addLegendEntry(QLineSeries* line, QAreaSeries* band) {
  LegendEntry e;
  e.line = line;
  e.band = band;
  e.box = new QGraphicsRectItem(chart());
  e.box->setPen(Qt::NoPen);
  e.box->setBrush(Qt::NoBrush);
  e.box->setZValue(10);
  e.box->setCursor(Qt::PointingHandCursor);
  e.swatch = new QGraphicsLineItem(e.box);
  e.text = new QGraphicsSimpleTextItem(e.box);
  legend_.push_back(e);
  styleLegendEntry(legend_.back());
}

void AccelerationChart::removeLegendEntry(const QLineSeries* line) {
  for (auto it = legend_.begin(); it != legend_.end(); ++it)
    if (it->line == line) {
      delete it->box;
      legend_.erase(it);
      return;
    }
}

void AccelerationChart::styleLegendEntry(LegendEntry& e) {
  if (!e.line) return;
  const bool shown = e.line->isVisible();
  QPen pen = e.line->pen();
  pen.setWidthF(std::min(pen.widthF(), 3.0));
  if (!shown) pen.setColor(QColor(190, 190, 190));
  e.swatch->setPen(pen);
  e.text->setBrush(shown ? chart()->legend()->labelColor() : QColor(150, 150, 150));
  QString tip = e.line->name();
  if (e.band) tip += QLatin1Char('\n') + tr("Shaded: ±1σ between trials");
  tip += QLatin1Char('\n') + (shown ? tr("Click to hide this curve") : tr("Hidden: click to show it"));
  for (QGraphicsItem* item : {static_cast<QGraphicsItem*>(e.box), static_cast<QGraphicsItem*>(e.swatch),
                              static_cast<QGraphicsItem*>(e.text)})
    item->setToolTip(tip);
}

void AccelerationChart::layoutLegend() {
  // Entries of curves deleted by others (removeSeries + delete) go first.
  for (auto it = legend_.begin(); it != legend_.end();) {
    if (it->line) {
      ++it;
      continue;
    }
    delete it->box;
    it = legend_.erase(it);
  }
  const QFont font = chart()->legend()->font();
  const QFontMetricsF fm(font);
  const double chartWidth = chart()->size().width();
  const double rowWidth = std::max(120.0, chartWidth - 2.0 * kLegendSide_px);
  const double textWidth = rowWidth - kLegendSwatch_px - kLegendGap_px;
  std::vector<QSizeF> sizes;
  for (LegendEntry& e : legend_) {
    e.text->setFont(font);
    e.text->setText(wrappedLines(e.line->name(), fm, textWidth).join(QLatin1Char('\n')));
    const QRectF tb = e.text->boundingRect();
    sizes.emplace_back(kLegendSwatch_px + kLegendGap_px + tb.width(), std::max(tb.height(), fm.height()));
  }
  // Rows: as many entries as fit side by side.
  std::vector<std::pair<size_t, size_t>> rows;  // [first, last)
  double x = 0.0;
  size_t first = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const double w = (i > first ? kLegendSpacing_px : 0.0) + sizes[i].width();
    if (i > first && x + w > rowWidth) {
      rows.emplace_back(first, i);
      first = i;
      x = sizes[i].width();
    } else {
      x += w;
    }
  }
  if (first < sizes.size()) rows.emplace_back(first, sizes.size());
  double total = 0.0;
  std::vector<double> rowHeights;
  for (const auto& [a, b] : rows) {
    double h = 0.0;
    for (size_t i = a; i < b; ++i) h = std::max(h, sizes[i].height());
    rowHeights.push_back(h);
    total += h + (total > 0.0 ? kLegendRowGap_px : 0.0);
  }
  double y = chart()->size().height() - kBottomMargin_px - total;
  for (size_t r = 0; r < rows.size(); ++r) {
    double w = 0.0;
    for (size_t i = rows[r].first; i < rows[r].second; ++i) w += sizes[i].width() + (i > rows[r].first ? kLegendSpacing_px : 0.0);
    double left = std::max(kLegendSide_px, 0.5 * (chartWidth - w));  // rows centred
    for (size_t i = rows[r].first; i < rows[r].second; ++i) {
      LegendEntry& e = legend_[i];
      e.box->setRect(0.0, 0.0, sizes[i].width(), sizes[i].height());
      e.box->setPos(left, y + 0.5 * (rowHeights[r] - sizes[i].height()));
      e.swatch->setLine(1.0, 0.5 * fm.height(), kLegendSwatch_px - 1.0, 0.5 * fm.height());
      e.text->setPos(kLegendSwatch_px + kLegendGap_px, 0.0);
      left += sizes[i].width() + kLegendSpacing_px;
    }
    y += rowHeights[r] + kLegendRowGap_px;
  }
  // The plot and its axes stay above the rows.
  QMargins m = chart()->margins();
  const int bottom = kBottomMargin_px + (rows.empty() ? 0 : static_cast<int>(std::ceil(total)) + 8);
  if (m.bottom() != bottom) {
    m.setBottom(bottom);
    chart()->setMargins(m);
  }
}

int AccelerationChart::legendEntryAt(const QPoint& viewportPos) const {
  const QPointF p = mapToScene(viewportPos);
  for (size_t i = 0; i < legend_.size(); ++i)
    if (legend_[i].line && legend_[i].box->sceneBoundingRect().contains(p)) return static_cast<int>(i);
  return -1;
}

QString AccelerationChart::legendText(int i) const {
  if (i < 0 || i >= legendEntryCount()) return {};
  return legend_[static_cast<size_t>(i)].text->text().replace(QLatin1Char('\n'), QLatin1Char(' '));
}

QString AccelerationChart::legendToolTip(int i) const {
  return i < 0 || i >= legendEntryCount() ? QString() : legend_[static_cast<size_t>(i)].box->toolTip();
}

QRect AccelerationChart::legendEntryRect(int i) const {
  if (i < 0 || i >= legendEntryCount()) return {};
  return mapFromScene(legend_[static_cast<size_t>(i)].box->sceneBoundingRect()).boundingRect();
}

QLineSeries* AccelerationChart::legendSeries(int i) const {
  return i < 0 || i >= legendEntryCount() ? nullptr : legend_[static_cast<size_t>(i)].line.data();
}

int AccelerationChart::curveCount() const {
  int n = 0;
  for (QAbstractSeries* s : chart()->series()) n += qobject_cast<QLineSeries*>(s) != nullptr;
  return n;
}

QLineSeries* AccelerationChart::curve(int i) const {
  int n = 0;
  for (QAbstractSeries* s : chart()->series())
    if (auto* l = qobject_cast<QLineSeries*>(s)) {
      if (n == i) return l;
      ++n;
    }
  return nullptr;
}

void AccelerationChart::fitAxes() {
  const double x0 = axisAngle_->min(), x1 = axisAngle_->max();
  double lo = 0.0, hi = 0.0;
  bool any = false;
  auto take = [&](const QList<QPointF>& pts) {
    for (const QPointF& p : pts) {
      if (!std::isfinite(p.y()) || p.x() < x0 || p.x() > x1) continue;
      lo = any ? std::min(lo, p.y()) : p.y();
      hi = any ? std::max(hi, p.y()) : p.y();
      any = true;
    }
  };
  for (QAbstractSeries* s : chart()->series()) {
    if (!s->isVisible()) continue;  // a hidden curve (legend click) does not set the scale
    if (auto* l = qobject_cast<QLineSeries*>(s)) take(l->points());
    if (auto* a = qobject_cast<QAreaSeries*>(s)) {
      take(a->upperSeries()->points());
      if (a->lowerSeries()) take(a->lowerSeries()->points());
    }
  }
  if (!any || hi <= lo) {
    lo = any ? lo - 1.0 : -1.0;
    hi = any ? hi + 1.0 : 1.0;
  } else {
    // A small margin, exactly: the range is what is shown (no rounding outwards, which could
    // add most of a tick step), the ticks sit at round values inside it.
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 5.0;  // about five tick steps
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double q = raw / decade;
  const double step = (q < 1.5 ? 1.0 : q < 3.5 ? 2.0 : q < 7.5 ? 5.0 : 10.0) * decade;
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  axisAccel_->setRange(lo, hi);
  if (axisAccel_->tickInterval() != step) axisAccel_->setTickInterval(step);
  const QString format = QStringLiteral("%.%1f").arg(decimals);
  if (axisAccel_->labelFormat() != format) axisAccel_->setLabelFormat(format);
}

void AccelerationChart::setAngleRange(double from, double to) {
  if (to - from < 0.5) {
    const double mid = 0.5 * (from + to);
    from = mid - 0.25;
    to = mid + 0.25;
  }
  const double span = to - from;
  if (from < 0.0) from = 0.0, to = std::min(360.0, span);
  if (to > 360.0) to = 360.0, from = std::max(0.0, 360.0 - span);
  // The same range again (e.g. every comparison shown keeps the zoom): nothing to lay out
  // anew; the value axis is fitted whenever curves change.
  if (std::abs(axisAngle_->min() - from) < 1e-9 && std::abs(axisAngle_->max() - to) < 1e-9) return;
  axisAngle_->setRange(from, to);
  const double width = to - from;
  axisAngle_->setTickCount(width > 200 ? 9 : width > 60 ? 7 : 6);
  axisAngle_->setLabelFormat(width > 20 ? "%.0f" : "%.1f");
  fitAxes();
}

void AccelerationChart::zoomToAngles(double from_deg, double to_deg) { setAngleRange(from_deg, to_deg); }
void AccelerationChart::resetZoom() { setAngleRange(0.0, 360.0); }
void AccelerationChart::panByAngle(double d) { setAngleRange(axisAngle_->min() + d, axisAngle_->max() + d); }
double AccelerationChart::visibleFrom_deg() const { return axisAngle_->min(); }
double AccelerationChart::visibleTo_deg() const { return axisAngle_->max(); }

namespace {
// Value of a polyline at x by linear interpolation between its points (display only).
bool valueAt(const QList<QPointF>& pts, double x, double& y) {
  if (pts.size() < 1) return false;
  auto it = std::lower_bound(pts.begin(), pts.end(), x, [](const QPointF& p, double v) { return p.x() < v; });
  if (it == pts.end()) {
    if (x - pts.back().x() > 2.0) return false;
    y = pts.back().y();
    return true;
  }
  if (it == pts.begin()) {
    if (it->x() - x > 2.0) return false;
    y = it->y();
    return true;
  }
  const QPointF b = *it, a = *(it - 1);
  const double f = b.x() > a.x() ? (x - a.x()) / (b.x() - a.x()) : 0.0;
  y = a.y() + f * (b.y() - a.y());
  return true;
}
}  // namespace

void AccelerationChart::setCursorAngle(double angle_deg) {
  cursorAngle_ = angle_deg;
  readout_.clear();
  if (angle_deg >= 0.0) {
    readout_ << QStringLiteral("θ = %1°").arg(angle_deg, 0, 'f', 1);
    for (QAbstractSeries* s : chart()->series()) {
      auto* l = qobject_cast<QLineSeries*>(s);
      if (!l || !l->isVisible()) continue;
      double y = 0.0;
      if (valueAt(l->points(), angle_deg, y)) readout_ << QStringLiteral("%1: %2").arg(l->name()).arg(y, 0, 'f', 4);
    }
  }
  updateCursorGraphics();
  emit cursorMoved(angle_deg);
}

void AccelerationChart::updateCursorGraphics() {
  if (!cursorLine_) return;
  const QRectF area = chart()->plotArea();
  if (cursorAngle_ < axisAngle_->min() || cursorAngle_ > axisAngle_->max() || area.isEmpty()) {
    cursorLine_->hide();
    readoutBox_->hide();
    return;
  }
  const double x = chart()->mapToPosition(QPointF(cursorAngle_, axisAccel_->min())).x();
  cursorLine_->setLine(x, area.top(), x, area.bottom());
  cursorLine_->show();
  readoutText_->setText(readout_.join('\n'));
  const QRectF tb = readoutText_->boundingRect();
  readoutText_->setPos(5, 3);
  QRectF box(0, 0, tb.width() + 10, tb.height() + 6);
  double bx = x + 10;
  if (bx + box.width() > area.right()) bx = x - 10 - box.width();
  readoutBox_->setRect(box);
  readoutBox_->setPos(bx, area.top() + 6);
  readoutBox_->show();
}

void AccelerationChart::mouseMoveEvent(QMouseEvent* e) {
  if (panning_) {
    const QPointF now = e->position();
    const double perPixel = (axisAngle_->max() - axisAngle_->min()) / std::max(1.0, chart()->plotArea().width());
    panByAngle(-(now.x() - panLast_.x()) * perPixel);
    panLast_ = now;
    e->accept();
    return;
  }
  const QRectF area = chart()->plotArea();
  if (area.contains(e->position())) setCursorAngle(chart()->mapToValue(e->position()).x());
  QChartView::mouseMoveEvent(e);
}

void AccelerationChart::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier)) {
    const int i = legendEntryAt(e->position().toPoint());
    if (i >= 0) {  // a legend entry: hide or show its curve
      QLineSeries* line = legend_[static_cast<size_t>(i)].line;
      const bool show = !line->isVisible();
      setCurveVisible(line, show);
      const QString key = keyOf(line);
      if (!key.isEmpty()) emit curveVisibilityToggled(key, show);
      legendPressed_ = true;
      e->accept();
      return;
    }
  }
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier))) {
    panning_ = true;
    panLast_ = e->position();
    e->accept();
    return;
  }
  if (e->button() == Qt::RightButton) {  // no rubber-band zoom-out: right click is for menus
    e->accept();
    return;
  }
  QChartView::mousePressEvent(e);
}

void AccelerationChart::mouseReleaseEvent(QMouseEvent* e) {
  if (legendPressed_) {
    legendPressed_ = false;
    e->accept();
    return;
  }
  if (panning_) {
    panning_ = false;
    e->accept();
    return;
  }
  if (e->button() == Qt::RightButton) {
    e->accept();
    return;
  }
  QChartView::mouseReleaseEvent(e);  // rubber band: zooms the angle axis
  fitAxes();
}

void AccelerationChart::mouseDoubleClickEvent(QMouseEvent* e) {
  if (legendEntryAt(e->position().toPoint()) >= 0) {  // a second click on the legend, not a zoom reset
    e->accept();
    return;
  }
  resetZoom();
  e->accept();
}

void AccelerationChart::wheelEvent(QWheelEvent* e) {
  const double factor = e->angleDelta().y() > 0 ? 0.8 : 1.25;
  const double c = chart()->mapToValue(e->position()).x();
  const double lo = axisAngle_->min(), hi = axisAngle_->max();
  setAngleRange(c - (c - lo) * factor, c + (hi - c) * factor);
  e->accept();
}

void AccelerationChart::keyPressEvent(QKeyEvent* e) {
  const double span = axisAngle_->max() - axisAngle_->min();
  switch (e->key()) {
    case Qt::Key_Left: panByAngle(-0.1 * span); break;
    case Qt::Key_Right: panByAngle(0.1 * span); break;
    case Qt::Key_Plus: case Qt::Key_Equal: setAngleRange(axisAngle_->min() + 0.1 * span, axisAngle_->max() - 0.1 * span); break;
    case Qt::Key_Minus: setAngleRange(axisAngle_->min() - 0.125 * span, axisAngle_->max() + 0.125 * span); break;
    case Qt::Key_Home: resetZoom(); break;
    default: QChartView::keyPressEvent(e); return;
  }
  e->accept();
}

void AccelerationChart::resizeEvent(QResizeEvent* e) {
  QChartView::resizeEvent(e);
  layoutLegend();  // rows and wrapping follow the width
  updateCursorGraphics();
}

bool AccelerationChart::exportPng(const QString& path, QString* error) {
  const QImage img = grab().toImage();
  if (img.isNull() || !img.save(path, "PNG")) {
    if (error) *error = tr("Cannot write %1").arg(path);
    return false;
  }
  return true;
}

bool AccelerationChart::exportSvg(const QString& path, QString* error) {
  QSvgGenerator gen;
  gen.setFileName(path);
  gen.setSize(size());
  gen.setViewBox(QRect(QPoint(0, 0), size()));
  gen.setTitle(chart()->title());
  gen.setDescription(QStringLiteral("JointWear chart"));
  QPainter painter;
  if (!painter.begin(&gen)) {
    if (error) *error = tr("Cannot write %1").arg(path);
    return false;
  }
  const bool cursorShown = cursorLine_->isVisible();
  cursorLine_->hide();
  readoutBox_->hide();
  render(&painter);
  painter.end();
  if (cursorShown) updateCursorGraphics();
  if (!QFileInfo(path).exists() || QFileInfo(path).size() == 0) {
    if (error) *error = tr("Cannot write %1").arg(path);
    return false;
  }
  return true;
}

}  // namespace jw::ui
