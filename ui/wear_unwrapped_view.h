#pragma once
// The unwrapped wear maps beside the 3D shells: each map drawn by
// report::renderUnwrappedMap (the report's drawing code, so screen and paper match),
// all on one colour scale, stacked or side by side as the widget's shape suits, and
// drawn again at the new size when the widget is resized.
#include <QImage>
#include <QString>
#include <QWidget>

#include <array>
#include <cmath>
#include <vector>

#include "core/results/simulation_result.h"

namespace jw::ui {

class WearUnwrappedView : public QWidget {
  Q_OBJECT
 public:
  struct Entry {
    results::WearMap map;
    QString title;  // "Scheme 2 (sim 5)"
  };

  explicit WearUnwrappedView(QWidget* parent = nullptr);

  // The maps to show (none: an empty widget), the rig's quadrant depths (NaN: not
  // measured) and the top of the common colour scale (metres).
  void setMaps(std::vector<Entry> maps, const std::array<double, 4>& measuredQuadrantMax_m, double scaleMax_m);
  int mapsShown() const { return static_cast<int>(maps_.size()); }
  // The images as drawn at the widget's present size (drawing them now if needed), one per map.
  const std::vector<QImage>& images();

  QSize sizeHint() const override { return {520, 300}; }
  QSize minimumSizeHint() const override { return {200, 120}; }

 protected:
  void paintEvent(QPaintEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  // The cell of map i (logical pixels): side by side or stacked, whichever gives cells
  // closer to the image's natural shape (about 2.2 : 1).
  QRect cell(int i) const;
  void render();

  std::vector<Entry> maps_;
  std::array<double, 4> measured_m_{NAN, NAN, NAN, NAN};
  double scaleMax_m_ = NAN;
  std::vector<QImage> images_;
  QSize renderedFor_;  // widget size the images were drawn for
};

}  // namespace jw::ui
