#pragma once
// The report's charts (Qt Charts, no OpenGL) drawn into any QPainter: a PDF
// page (vector) or an SVG generator for the HTML report.
#include <QByteArray>
#include <QColor>
#include <QPainter>
#include <QRectF>
#include <QSizeF>
#include <QString>

#include <vector>

#include "ui/report/report_data.h"

namespace jw::report {

// A vertical line across the plot at x, labelled at its top (e.g. a frequency an effect explains).
struct ChartMarker {
  double x = 0.0;
  QString label;
  QColor colour = QColor(90, 90, 90);
  bool dashed = true;
  QString legend;  // markers with the same non-empty legend text share one legend entry
};

struct ChartSpec {
  QString title, yTitle;
  // x: Series::angle_deg (the crank angle; any other quantity when xTitle names it), y: Series::accel_mps2
  std::vector<Series> series;
  bool band = false;  // draw each series' spread_mps2 as a band
  QString xTitle;     // empty: "crank angle [deg]"
  double xMin = 0.0, xMax = 360.0;  // xMax <= xMin: the data's range
  bool xLog = false, yLog = false;  // logarithmic axes (values <= 0 are left out)
  std::vector<ChartMarker> markers;
};

// Size of the chart in its own (scene) units; drawn scaled into the target rect.
inline constexpr double kChartWidth = 760.0, kChartHeight = 400.0;

void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target);
// Laid out at sceneSize (e.g. a widget's size, so that text keeps its size), drawn into target.
void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target, const QSizeF& sceneSize);
QByteArray chartSvg(const ChartSpec& spec);  // kChartWidth x kChartHeight

}  // namespace jw::report
