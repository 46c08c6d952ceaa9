#pragma once
// The wear-map side of the comparison: the socket shells of the selected runs
// side by side in one VTK view (e.g. uncoated and coated), coloured by wear depth
// on one common scale with a colour bar in micrometres, the rig's measured
// quadrant depths marked on every shell as spheres coloured on the same scale,
// and the quadrant table (measured against predicted) beside the view. Without
// any stored wear map the view shows the plain shell as a labelled placeholder.
#include <QWidget>

#include <vector>

#include <vtkSmartPointer.h>

#include "ui/comparison_data.h"

class QLabel;
class QTableWidget;
class vtkBillboardTextActor3D;
class vtkPolyData;

namespace jw::ui {

class VtkView;

class WearPanel : public QWidget {
  Q_OBJECT
 public:
  explicit WearPanel(QWidget* parent = nullptr);

  void showComparison(const ComparisonData& data);
  VtkView* view() const { return view_; }
  QTableWidget* quadrantTable() const { return table_; }
  int shellsShown() const { return shells_; }
  // The table as CSV (units in the header).
  QString quadrantCsv() const;

 private:
  void fillTable(const ComparisonData& data);

  VtkView* view_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* note_ = nullptr;
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> labels_;
  QString key_;  // what is shown, to skip redrawing the same
  int shells_ = 0;
};

// The scene: each map on the shell sphere (mm), placed side by side, plus a marker
// sphere at the centre of every measured quadrant of every shell; point field
// kWearScalarName in micrometres throughout. `centres_mm` receives each shell's centre.
vtkSmartPointer<vtkPolyData> makeWearComparisonScene(const std::vector<ShellWearMap>& maps, double shellRadius_m,
                                                     const std::array<double, 4>& measured_m,
                                                     std::vector<std::array<double, 3>>* centres_mm = nullptr);

}  // namespace jw::ui
