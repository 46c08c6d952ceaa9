#include "ui/report/report_charts.h"

#include <QApplication>
#include <QAreaSeries>
#include <QBuffer>
#include <QChart>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QSvgGenerator>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <functional>

namespace jw::report {

namespace {

bool defaultAngleAxis(const ChartSpec& spec) { return spec.xTitle.isEmpty() && spec.xMin == 0.0 && spec.xMax == 360.0 && !spec.xLog; }

// Values a logarithmic axis can show.
bool shown(double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); }

QAbstractAxis* makeAxis(bool log, const QFont& f, const QString& title) {
  QAbstractAxis* a = nullptr;
  if (log) {
    auto* l = new QLogValueAxis;
    l->setBase(10.0);
    l->setLabelFormat(QStringLiteral("%g"));
    l->setMinorTickCount(8);
    a = l;
  } else {
    a = new QValueAxis;
  }
  a->setTitleText(title);
  a->setLabelsFont(f);
  a->setTitleFont(f);
  return a;
}

// The range [lo, hi] padded (linear) or widened to whole decades' neighbourhood (log).
void setAxisRange(QAbstractAxis* a, bool log, double lo, double hi, bool nice) {
  if (!(std::isfinite(lo) && std::isfinite(hi))) return;
  if (log) {
    if (hi <= lo) hi = lo * 10.0;
    a->setRange(lo / 1.25, hi * 1.25);
    return;
  }
  auto* v = static_cast<QValueAxis*>(a);
  const double pad = 0.05 * std::max(hi - lo, 1e-9);
  v->setRange(lo - pad, hi + pad);
  if (nice) v->applyNiceNumbers();
}

// The chart lives in its own scene for one drawing.
void withChart(const ChartSpec& spec, const QSizeF& size, const std::function<void(QGraphicsScene&)>& draw) {
  QGraphicsScene scene;
  auto* chart = new QChart;  // owned by the scene
  scene.addItem(chart);
  chart->setAnimationOptions(QChart::NoAnimation);
  chart->setBackgroundRoundness(0);
  chart->setMargins(QMargins(4, 4, 4, 4));
  chart->setTitle(spec.title);
  QFont f(QStringLiteral("DejaVu Sans"), 9);
  QFont tf = f;
  tf.setBold(true);
  chart->setTitleFont(tf);
  chart->legend()->setAlignment(Qt::AlignBottom);
  QFont lf = f;
  lf.setPointSizeF(8);
  chart->legend()->setFont(lf);

  const bool angle = defaultAngleAxis(spec);
  QAbstractAxis* ax = makeAxis(spec.xLog, f, spec.xTitle.isEmpty() ? QObject::tr("crank angle [deg]") : spec.xTitle);
  if (angle) {
    auto* v = static_cast<QValueAxis*>(ax);
    v->setRange(0.0, 360.0);
    v->setTickCount(9);
    v->setLabelFormat(QStringLiteral("%.0f"));
  }
  QAbstractAxis* ay = makeAxis(spec.yLog, f, spec.yTitle);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);

  double lo = INFINITY, hi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
  auto seeX = [&](double x) {
    if (shown(x, spec.xLog)) xlo = std::min(xlo, x), xhi = std::max(xhi, x);
  };
  QAbstractSeries* anySeries = nullptr;
  for (const Series& s : spec.series) {
    const bool band = spec.band && s.spread_mps2.size() == s.accel_mps2.size() && !s.spread_mps2.empty();
    if (band) {
      auto* upper = new QLineSeries;
      auto* lower = new QLineSeries;
      for (size_t k = 0; k < s.angle_deg.size() && k < s.accel_mps2.size(); ++k) {
        const double u = s.accel_mps2[k] + s.spread_mps2[k], l = s.accel_mps2[k] - s.spread_mps2[k];
        if (!shown(s.angle_deg[k], spec.xLog) || !shown(u, spec.yLog) || !shown(l, spec.yLog)) continue;
        upper->append(s.angle_deg[k], u);
        lower->append(s.angle_deg[k], l);
        lo = std::min(lo, l);
        hi = std::max(hi, u);
        seeX(s.angle_deg[k]);
      }
      // QAreaSeries(upper, lower) does not own its bounds: the area does here (freed with the chart).
      auto* area = new QAreaSeries;
      upper->setParent(area);
      lower->setParent(area);
      area->setUpperSeries(upper);
      area->setLowerSeries(lower);
      area->setName(QObject::tr("trial spread (±1 SD)"));
      QColor c = s.colour;
      c.setAlpha(60);
      area->setBrush(c);
      area->setPen(Qt::NoPen);
      chart->addSeries(area);
      area->attachAxis(ax);
      area->attachAxis(ay);
    }
    auto* line = new QLineSeries;
    line->setUseOpenGL(false);
    line->setName(s.label);
    QList<QPointF> pts;
    pts.reserve(static_cast<qsizetype>(s.angle_deg.size()));
    for (size_t k = 0; k < s.angle_deg.size() && k < s.accel_mps2.size(); ++k) {
      if (!shown(s.angle_deg[k], spec.xLog) || !shown(s.accel_mps2[k], spec.yLog)) continue;
      pts.append(QPointF(s.angle_deg[k], s.accel_mps2[k]));
      lo = std::min(lo, s.accel_mps2[k]);
      hi = std::max(hi, s.accel_mps2[k]);
      seeX(s.angle_deg[k]);
    }
    line->replace(pts);
    QPen pen(s.colour, s.dashed ? 1.2 : 1.4);
    if (s.dashed) pen.setStyle(Qt::DashLine);
    line->setPen(pen);
    chart->addSeries(line);
    line->attachAxis(ax);
    line->attachAxis(ay);
    anySeries = line;
  }
  setAxisRange(ay, spec.yLog, lo, hi, true);
  if (!angle) {
    const bool given = spec.xMax > spec.xMin && (!spec.xLog || spec.xMin > 0.0);
    if (given) ax->setRange(spec.xMin, spec.xMax);
    else setAxisRange(ax, spec.xLog, xlo, xhi, true);
  }

  // Vertical markers: a two-point series each across the y range; one legend entry per legend text.
  std::vector<std::pair<QAbstractSeries*, const ChartMarker*>> markers;
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double ylo = spec.yLog ? lo / 1.25 : lo, yhi = spec.yLog ? hi * 1.25 : hi;
    QStringList legends;
    for (const ChartMarker& m : spec.markers) {
      if (!shown(m.x, spec.xLog)) continue;
      auto* v = new QLineSeries;
      v->append(m.x, ylo);
      v->append(m.x, yhi);
      QPen pen(m.colour, 1.0);
      if (m.dashed) pen.setStyle(Qt::DashLine);
      v->setPen(pen);
      v->setName(m.legend);
      chart->addSeries(v);
      v->attachAxis(ax);
      v->attachAxis(ay);
      const bool inLegend = !m.legend.isEmpty() && !legends.contains(m.legend);
      if (inLegend) legends << m.legend;
      for (QLegendMarker* lm : chart->legend()->markers(v)) lm->setVisible(inLegend);
      markers.push_back({v, &m});
    }
  }
  chart->setGeometry(QRectF(QPointF(0, 0), size));
  scene.setSceneRect(QRectF(QPointF(0, 0), size));
  if (chart->layout()) chart->layout()->activate();
  QCoreApplication::sendPostedEvents();
  QCoreApplication::processEvents();
  // Marker labels once the plot area is laid out: along the line (rotated), from the top of the plot.
  const QRectF plot = chart->plotArea();
  QFont mf = f;
  mf.setPointSizeF(7);
  for (const auto& [series, m] : markers) {
    if (m->label.isEmpty()) continue;
    const QPointF p = chart->mapToPosition(QPointF(m->x, 1.0), series);
    if (p.x() < plot.left() - 0.5 || p.x() > plot.right() + 0.5) continue;
    auto* text = new QGraphicsSimpleTextItem(m->label);  // owned by the scene
    text->setFont(mf);
    text->setBrush(m->colour.darker(130));
    text->setRotation(90.0);
    const QRectF b = text->boundingRect();
    text->setPos(p.x() + b.height() + 1.0, plot.top() + 2.0);
    text->setZValue(10.0);
    scene.addItem(text);
  }
  (void)anySeries;
  draw(scene);
}

}  // namespace

void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target) {
  drawChart(spec, painter, target, QSizeF(kChartWidth, kChartHeight));
}

void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target, const QSizeF& sceneSize) {
  const QSizeF size = sceneSize.isValid() && !sceneSize.isEmpty() ? sceneSize : QSizeF(kChartWidth, kChartHeight);
  withChart(spec, size, [&](QGraphicsScene& scene) {
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    scene.render(&painter, target, QRectF(QPointF(0, 0), size));
    painter.restore();
  });
}

QByteArray chartSvg(const ChartSpec& spec) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator gen;
  gen.setOutputDevice(&buffer);
  gen.setSize(QSize(static_cast<int>(kChartWidth), static_cast<int>(kChartHeight)));
  gen.setViewBox(QRectF(0, 0, kChartWidth, kChartHeight));
  gen.setTitle(spec.title);
  {
    QPainter p(&gen);
    drawChart(spec, p, QRectF(0, 0, kChartWidth, kChartHeight));
  }
  return bytes;
}

}  // namespace jw::report
