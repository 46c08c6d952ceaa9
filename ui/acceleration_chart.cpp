#include "ui/acceleration_chart.h"

#include <QChart>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace jw::ui {

AccelerationChart::AccelerationChart(QWidget* parent) : QChartView(parent) {
  auto* chart = new QChart;
  chart->setTheme(QChart::ChartThemeLight);
  chart->setMargins(QMargins(8, 8, 12, 4));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setShowToolTips(true);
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
  chart->addAxis(axisAngle_, Qt::AlignBottom);
  chart->addAxis(axisAccel_, Qt::AlignLeft);

  setChart(chart);
  setRenderHint(QPainter::Antialiasing);
  setFrameShape(QFrame::NoFrame);
  setBackgroundBrush(chart->backgroundBrush());
  setRubberBand(QChartView::RectangleRubberBand);
}

void AccelerationChart::setTitle(const QString& title) { chart()->setTitle(title); }

void AccelerationChart::addCurve(const AccelerationCurve& curve) {
  auto* series = new QLineSeries;
  series->setName(curve.name);
  QList<QPointF> points;
  const size_t n = std::min(curve.crankAngle_deg.size(), curve.accel_mps2.size());
  points.reserve(static_cast<qsizetype>(n));
  for (size_t i = 0; i < n; ++i) points.append(QPointF(curve.crankAngle_deg[i], curve.accel_mps2[i]));
  series->replace(points);
  chart()->addSeries(series);
  series->attachAxis(axisAngle_);
  series->attachAxis(axisAccel_);
  QPen pen = series->pen();  // the theme's colour, unless the caller chose one
  if (curve.colour.isValid()) pen.setColor(curve.colour);
  pen.setWidthF(2.0);
  if (curve.dashed) pen.setStyle(Qt::DashLine);
  series->setPen(pen);
  fitAxes();
}

void AccelerationChart::clearCurves() {
  chart()->removeAllSeries();
  fitAxes();
}

int AccelerationChart::curveCount() const { return static_cast<int>(chart()->series().size()); }

void AccelerationChart::fitAxes() {
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (QAbstractSeries* s : chart()->series()) {
    for (const QPointF& p : static_cast<QLineSeries*>(s)->points()) {
      if (!std::isfinite(p.y())) continue;
      lo = any ? std::min(lo, p.y()) : p.y();
      hi = any ? std::max(hi, p.y()) : p.y();
      any = true;
    }
  }
  if (!any || hi <= lo) {
    axisAccel_->setRange(-1.0, 1.0);
    return;
  }
  const double pad = 0.08 * (hi - lo);
  axisAccel_->setRange(lo - pad, hi + pad);
  axisAccel_->applyNiceNumbers();
}

}  // namespace jw::ui
