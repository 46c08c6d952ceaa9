#pragma once
// The wear-map side of the comparison: the socket shells of the selected runs
// side by side in one VTK view (e.g. uncoated and coated), coloured by wear depth
// on one common scale with a colour bar, the camera looking at them from the
// direction of the deepest wear (its home: View > Reset 3D Camera or "r" return
// there), the rig's measured quadrant depths marked on every shell as spheres
// coloured on the same scale; beside it the same maps unwrapped (azimuth about the
// socket x axis against the angle from +x, quadrant borders, predicted and measured
// quadrant maxima), and the quadrant table (measured against predicted) below.
// Without any stored wear map the view shows no shell, only a note saying so.
#include <QWidget>

#include <vector>

#include <vtkSmartPointer.h>

#include "ui/comparison_data.h"

class QLabel;
class QSplitter;
class QTableWidget;
class vtkBillboardTextActor3D;
class vtkPolyData;

namespace jw::ui {

class VtkView;
class WearUnwrappedView;

// What the 3D view shows for a comparison: built by WearPanel::buildScene, which only
// processes VTK data (no rendering, no widgets) and may run on a worker thread.
struct WearScene {
  QString key;  // what it shows, to skip redrawing the same
  vtkSmartPointer<vtkPolyData> surface;          // null: no wear map to show
  std::vector<std::array<double, 3>> centres_mm;  // each shell's centre
  // The home camera: from the shells' centre towards the eye (the deepest wear of all maps
  // shown faces the viewer), screen up, and screen right (the shells lie along it).
  std::array<double, 3> towardsViewer{0, 0, 1}, up{0, 0, 1}, right{1, 0, 0};
  double scaleTop_m = 0.0;  // top of the common colour scale: deepest map or measured depth
};

class WearPanel : public QWidget {
  Q_OBJECT
 public:
  explicit WearPanel(QWidget* parent = nullptr);

  static QString sceneKey(const ComparisonData& data);
  // The shells of `data` side by side (none without wear maps); any thread.
  static WearScene buildScene(const ComparisonData& data);
  // Shows `data`, building its scene here (on the GUI thread) when it changed.
  void showComparison(const ComparisonData& data);
  // Shows `data` with its scene built beforehand (e.g. by the comparison worker).
  void showComparison(const ComparisonData& data, const WearScene& scene);
  VtkView* view() const { return view_; }
  WearUnwrappedView* unwrappedView() const { return unwrapped_; }
  // The note shown in the view instead of shells ("" while shells are shown).
  QString message() const { return message_; }
  QTableWidget* quadrantTable() const { return table_; }
  int shellsShown() const { return shells_; }
  // The table as CSV (units in the header).
  QString quadrantCsv() const;

 protected:
  void resizeEvent(QResizeEvent* e) override;

 private:
  void fillTable(const ComparisonData& data);

  VtkView* view_ = nullptr;
  WearUnwrappedView* unwrapped_ = nullptr;
  QSplitter* maps_ = nullptr;  // the 3D view and the unwrapped maps
  QString message_;
  QTableWidget* table_ = nullptr;
  QLabel* note_ = nullptr;
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> labels_;
  QString key_;  // what is shown, to skip redrawing the same
  int shells_ = 0;
};

// The scene: each map on the shell sphere (mm), placed side by side along `side` (a unit
// vector: the screen's horizontal of the camera, so they do not hide each other), plus a
// marker sphere for every measured quadrant of every shell, just outside the shell: off the
// quadrant's centre, or, given the camera's `towardsViewer` (unit), beside the outline the
// camera sees, on the quadrant's side. Point field kWearScalarName in micrometres throughout.
// `centres_mm` receives each shell's centre.
vtkSmartPointer<vtkPolyData> makeWearComparisonScene(const std::vector<ShellWearMap>& maps, double shellRadius_m,
                                                     const std::array<double, 4>& measured_m,
                                                     std::vector<std::array<double, 3>>* centres_mm = nullptr,
                                                     const std::array<double, 3>& side = {1.0, 0.0, 0.0},
                                                     const std::array<double, 3>& towardsViewer = {0.0, 0.0, 0.0});

// The text the view shows when no run shown has a wear map.
QString noWearMessage();

}  // namespace jw::ui
