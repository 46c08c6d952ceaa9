#pragma once
// The colour-bar scale of a wear map, chosen once for the workbench's 3D view and the
// report's render: a length unit that suits the depths (nm, µm or mm: the deepest
// value reads between 0.1 and 1000 of it), "nice" ticks (1, 2, 2.5 or 5 times a power
// of ten, at least four on the bar) and labels with at most 3 significant digits, so
// 0.2 µm deep wear no longer reads "0" everywhere. Pure: no VTK.
#include <QString>
#include <QStringList>

#include <vector>

namespace jw::report {

struct WearScale {
  QString unit;               // "nm", "µm", "mm"
  double metresPerUnit = 1e-6;
  double lo = 0.0, hi = 1.0;  // the bar's range, in `unit`
  std::vector<double> ticks;  // in `unit`, within [lo, hi]
  QStringList labels;         // the ticks as printed ("%.3g": "0", "0.05", "0.15")
  QString title;              // "wear depth (µm)"
};

// The scale of values lo_m..hi_m (metres); a range that is empty or not finite gets
// a bar of one unit above lo.
WearScale wearScale(double lo_m, double hi_m, const QString& quantity = QStringLiteral("wear depth"));

// Metres per unit of "nm", "µm" (or "um"), "mm", "m"; NaN for anything else.
double metresPerLengthUnit(const QString& unit);

}  // namespace jw::report
