#include "ui/report/loop_closure_charts.h"

#include <QObject>

#include <algorithm>

namespace jw::report {

namespace {

// Before: the nominal model (grey, dashed, as the ideal reference elsewhere); after: the refitted one.
const QColor kMeasured(30, 30, 30), kBefore(150, 150, 150), kAfter(31, 119, 180);
const QColor kFound(44, 160, 44), kUnexplained(214, 39, 40);

Series series(const QString& label, const QString& kind, const QColor& colour, const std::vector<double>& x,
              const std::vector<double>& y, bool dashed = false) {
  Series s;
  s.label = label;
  s.kind = kind;
  s.colour = colour;
  s.dashed = dashed;
  s.angle_deg = x;
  s.accel_mps2 = y;
  return s;
}

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(std::min(a.size(), b.size()));
  for (size_t i = 0; i < d.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

}  // namespace

std::vector<ChartSpec> loopClosureCharts(const analysis::LoopClosureCurves& c) {
  if (c.empty()) return {};
  std::vector<ChartSpec> out(3);

  ChartSpec& cycle = out[0];
  cycle.title = QObject::tr("Measured and model over one crank cycle");
  cycle.yTitle = QObject::tr("acceleration [m/s²]");
  cycle.band = true;
  Series m = series(QObject::tr("measured mean"), QStringLiteral("experiment"), kMeasured, c.angle_deg, c.measured_mean_mps2);
  if (c.measured_spread_mps2.size() == c.measured_mean_mps2.size()) m.spread_mps2 = c.measured_spread_mps2;
  cycle.series.push_back(std::move(m));
  cycle.series.push_back(series(QObject::tr("nominal model"), QStringLiteral("simulation"), kBefore,
                                c.angle_deg, c.nominal_mps2, true));
  cycle.series.push_back(series(QObject::tr("refitted model"), QStringLiteral("simulation"), kAfter,
                                c.angle_deg, c.refitted_mps2));

  ChartSpec& resid = out[1];
  resid.title = QObject::tr("Residual (measured − model) over one crank cycle");
  resid.yTitle = QObject::tr("residual [m/s²]");
  resid.series.push_back(series(QObject::tr("before (nominal model)"), QStringLiteral("residual"), kBefore, c.angle_deg,
                                difference(c.measured_mean_mps2, c.nominal_mps2)));
  resid.series.push_back(series(QObject::tr("after (refitted model)"), QStringLiteral("residual"), kAfter, c.angle_deg,
                                difference(c.measured_mean_mps2, c.refitted_mps2)));

  ChartSpec& spec = out[2];
  spec.title = QObject::tr("Residual spectrum, all samples");
  spec.yTitle = QObject::tr("amplitude [m/s²]");
  spec.xTitle = QObject::tr("frequency [Hz]");
  spec.xLog = spec.yLog = true;
  spec.xMin = 1.0;  // from the data's range
  spec.xMax = 0.0;
  spec.series.push_back(series(QObject::tr("before"), QStringLiteral("residual"), kBefore, c.frequency_hz, c.spectrum_before_mps2));
  spec.series.push_back(series(QObject::tr("after"), QStringLiteral("residual"), kAfter, c.frequency_hz, c.spectrum_after_mps2));
  for (const auto& l : c.lines) {
    ChartMarker mk;
    mk.x = l.frequency_hz;
    mk.label = QString::fromStdString(l.label);
    mk.colour = l.found ? kFound : kUnexplained;
    mk.dashed = !l.found;
    mk.legend = l.found ? QObject::tr("explained") : QObject::tr("unexplained");
    spec.markers.push_back(mk);
  }
  return out;
}

}  // namespace jw::report
