#include "ui/report/wear_colours.h"

#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkScalarBarActor.h>

#include <algorithm>
#include <cmath>

namespace jw::report {

namespace {

// Viridis (matplotlib's, by van der Walt and Smith) at 0, 1/9, ..., 1, as published.
constexpr unsigned kViridis[] = {0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e,
                                 0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725};

}  // namespace

QRgb viridisRgb(double fraction) {
  if (!std::isfinite(fraction)) return qRgb(160, 160, 160);
  constexpr int last = static_cast<int>(std::size(kViridis)) - 1;
  // Linear in RGB between the published samples (they are 1/9 apart: close enough).
  const double x = std::clamp(fraction, 0.0, 1.0) * last;
  const int k = std::min(static_cast<int>(std::floor(x)), last - 1);
  const double f = x - k;
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    const int shift = 16 - 8 * c;
    const double a = (kViridis[k] >> shift) & 0xff, b = (kViridis[k + 1] >> shift) & 0xff;
    rgb[c] = static_cast<int>(std::lround((1.0 - f) * a + f * b));
  }
  return qRgb(rgb[0], rgb[1], rgb[2]);
}

vtkSmartPointer<vtkLookupTable> makeViridisLookupTable(double lo, double hi) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  constexpr int n = 256;
  lut->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i) {
    const QRgb c = viridisRgb(static_cast<double>(i) / (n - 1));
    lut->SetTableValue(i, qRed(c) / 255.0, qGreen(c) / 255.0, qBlue(c) / 255.0, 1.0);
  }
  lut->SetTableRange(lo, hi > lo ? hi : lo + 1.0);
  return lut;
}

void setUpWearBar(vtkScalarBarActor* bar, const WearScale& scale, bool titleLines) {
  bar->SetLookupTable(makeViridisLookupTable(scale.lo, scale.hi));
  vtkNew<vtkDoubleArray> ticks;
  for (double t : scale.ticks) ticks->InsertNextValue(t);
  bar->SetCustomLabels(ticks);
  bar->UseCustomLabelsOn();
  bar->SetLabelFormat("%.3g");  // what scale.labels hold
  QString title = scale.title;
  if (titleLines) {
    const qsizetype open = title.lastIndexOf(QLatin1String(" ("));
    if (open > 0) title[open] = QLatin1Char('\n');
  }
  bar->SetTitle(title.toUtf8().constData());
}

}  // namespace jw::report
