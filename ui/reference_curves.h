#pragma once
// Curves the chart shows before any simulation result exists, taken from core.
#include "core/rssp/rssp_closed_form.h"
#include "ui/acceleration_chart.h"

namespace jw::ui {

// Slider acceleration of the ideal-joint mechanism from core's closed form, sampled
// every 360/(samples-1) degrees of crank angle at constant crank speed.
AccelerationCurve idealAccelerationCurve(const jw::rssp::RsspGeometry& geometry, double crankSpeed_radps,
                                         int samples = 721);

}  // namespace jw::ui
