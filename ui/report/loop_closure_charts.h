#pragma once
// The loop-closure analysis as charts, shared by the workbench's Loop closure
// tab and the report: built from the curves the analysis stores with its
// numbers (core/analysis/explain.h, LoopClosureCurves), drawn by drawChart.
#include <vector>

#include "core/analysis/explain.h"
#include "ui/report/report_charts.h"

namespace jw::report {

// [0] measured mean with its spread band, nominal and refitted model over crank angle;
// [1] residual before and after over crank angle, on one axis;
// [2] residual amplitude spectrum before and after, found and unexplained lines marked and labelled.
// Empty when the curves are (an analysis stored before it kept its curves).
std::vector<ChartSpec> loopClosureCharts(const analysis::LoopClosureCurves& curves);

}  // namespace jw::report
