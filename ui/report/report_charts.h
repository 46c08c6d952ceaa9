#pragma once
// The report's charts (Qt Charts, no OpenGL) drawn into any QPainter: a PDF
// page (vector) or an SVG generator for the HTML report.
#include <QByteArray>
#include <QPainter>
#include <QRectF>
#include <QString>

#include <vector>

#include "ui/report/report_data.h"

namespace jw::report {

struct ChartSpec {
  QString title, yTitle;
  std::vector<Series> series;
  bool band = false;  // draw each series' spread_mps2 as a band
};

// Size of the chart in its own (scene) units; drawn scaled into the target rect.
inline constexpr double kChartWidth = 760.0, kChartHeight = 400.0;

void drawChart(const ChartSpec& spec, QPainter& painter, const QRectF& target);
QByteArray chartSvg(const ChartSpec& spec);  // kChartWidth x kChartHeight

}  // namespace jw::report
