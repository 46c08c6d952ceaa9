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

// What the 3D view shows for a comparison: built by WearPanel::buildScene, which only
// processes VTK data (no rendering, no widgets) and may run on a worker thread.
struct WearScene {
  QString key;  // what it shows, to skip redrawing the same
  vtkSmartPointer<vtkPolyData> surface;
  std::vector<std::array<double, 3>> centres_mm;  // each shell's centre (none: the placeholder)
};

class WearPanel : public QWidget {
  Q_OBJECT
 public:
  explicit WearPanel(QWidget* parent = nullptr);

  static QString sceneKey(const ComparisonData& data);
  // The shells of `data` side by side (or the placeholder shell); any thread.
  static WearScene buildScene(const ComparisonData& data);
  // Shows `data`, building its scene here (on the GUI thread) when it changed.
  void showComparison(const ComparisonData& data);
  // Shows `data` with its scene built beforehand (e.g. by the comparison worker).
  void showComparison(const ComparisonData& data, const WearScene& scene);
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
