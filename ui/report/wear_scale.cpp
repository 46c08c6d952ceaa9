#include "ui/report/wear_scale.h"

#include <algorithm>
#include <cmath>

namespace jw::report {

double metresPerLengthUnit(const QString& unit) {
  const QString u = unit.trimmed();
  if (u == QLatin1String("nm")) return 1e-9;
  if (u == QStringLiteral("µm") || u == QStringLiteral("μm") || u == QLatin1String("um")) return 1e-6;
  if (u == QLatin1String("mm")) return 1e-3;
  if (u == QLatin1String("m")) return 1.0;
  return NAN;
}

WearScale wearScale(double lo_m, double hi_m, const QString& quantity) {
  WearScale s;
  if (!std::isfinite(lo_m)) lo_m = 0.0;
  if (!std::isfinite(hi_m)) hi_m = lo_m;
  // The unit: the largest in which the deepest value is at least 0.1 (0.209 µm, not 209 nm).
  const double top = std::max(std::abs(lo_m), std::abs(hi_m));
  if (top >= 1e-4) {
    s.unit = QStringLiteral("mm");
    s.metresPerUnit = 1e-3;
  } else if (top >= 1e-7 || top == 0.0) {
    s.unit = QStringLiteral("µm");
    s.metresPerUnit = 1e-6;
  } else {
    s.unit = QStringLiteral("nm");
    s.metresPerUnit = 1e-9;
  }
  s.lo = lo_m / s.metresPerUnit;
  s.hi = hi_m / s.metresPerUnit;
  if (!(s.hi > s.lo)) s.hi = s.lo + 1.0;  // a uniform field still needs a bar
  s.title = QStringLiteral("%1 (%2)").arg(quantity, s.unit);

  // The ticks: the largest step 1, 2, 2.5 or 5 x 10^k leaving at least four ticks on the bar.
  const double span = s.hi - s.lo;
  double step = std::pow(10.0, std::floor(std::log10(span)) - 2.0);
  for (double decade = step; decade < 10.0 * span; decade *= 10.0)
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      const double c = m * decade;
      const double n = std::floor(s.hi / c + 1e-9) - std::ceil(s.lo / c - 1e-9) + 1.0;
      if (n >= 4.0) step = c;
    }
  for (double k = std::ceil(s.lo / step - 1e-9); k * step <= s.hi * (1.0 + 1e-12) + 1e-12 * span; k += 1.0) {
    const double t = k == 0.0 ? 0.0 : k * step;
    s.ticks.push_back(t);
    s.labels << QString::asprintf("%.3g", t);
  }
  return s;
}

}  // namespace jw::report
