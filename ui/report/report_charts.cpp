#include "ui/report/report_charts.h"

#include <QApplication>
#include <QAreaSeries>
#include <QBuffer>
#include <QChart>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QLegendMarker>
#include <QLineSeries>
#include <QSvgGenerator>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace jw::report {

namespace {

// The chart lives in its own scene for one drawing.
void withChart(const ChartSpec& spec, const std::function<void(QGraphicsScene&)>& draw) {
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

  auto* ax = new QValueAxis;
  ax->setRange(0.0, 360.0);
  ax->setTickCount(9);
  ax->setLabelFormat(QStringLiteral("%.0f"));
  ax->setTitleText(QObject::tr("crank angle [deg]"));
  ax->setLabelsFont(f);
  ax->setTitleFont(f);
  auto* ay = new QValueAxis;
  ay->setTitleText(spec.yTitle);
  ay->setLabelsFont(f);
  ay->setTitleFont(f);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);

  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : spec.series) {
    const bool band = spec.band && s.spread_mps2.size() == s.accel_mps2.size() && !s.spread_mps2.empty();
    if (band) {
      auto* upper = new QLineSeries;
      auto* lower = new QLineSeries;
      for (size_t k = 0; k < s.angle_deg.size(); ++k) {
        upper->append(s.angle_deg[k], s.accel_mps2[k] + s.spread_mps2[k]);
        lower->append(s.angle_deg[k], s.accel_mps2[k] - s.spread_mps2[k]);
        lo = std::min(lo, s.accel_mps2[k] - s.spread_mps2[k]);
        hi = std::max(hi, s.accel_mps2[k] + s.spread_mps2[k]);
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
      pts.append(QPointF(s.angle_deg[k], s.accel_mps2[k]));
      lo = std::min(lo, s.accel_mps2[k]);
      hi = std::max(hi, s.accel_mps2[k]);
    }
    line->replace(pts);
    QPen pen(s.colour, s.dashed ? 1.2 : 1.4);
    if (s.dashed) pen.setStyle(Qt::DashLine);
    line->setPen(pen);
    chart->addSeries(line);
    line->attachAxis(ax);
    line->attachAxis(ay);
  }
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double pad = 0.05 * std::max(hi - lo, 1e-9);
    ay->setRange(lo - pad, hi + pad);
    ay->applyNiceNumbers();
  }
  chart->setGeometry(QRectF(0, 0, kChartWidth, kChartHeight));
  scene.setSceneRect(0, 0, kChartWidth, kChartHeight);
  if (chart->layout()) chart->layout()->activate();
  QCoreApplication::sendPostedEvents();
  QCoreApplication::processEvents();
  draw(scene);
}

}  // namespace

void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target) {
  withChart(spec, [&](QGraphicsScene& scene) {
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    scene.render(&painter, target, QRectF(0, 0, kChartWidth, kChartHeight));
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
