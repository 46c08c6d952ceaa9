#include "ui/wear_unwrapped_view.h"

#include <QPainter>
#include <QResizeEvent>

#include <algorithm>

#include "ui/report/wear_render.h"

namespace jw::ui {

WearUnwrappedView::WearUnwrappedView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip(tr("Wear depth unwrapped: azimuth about the socket x axis (from +y towards +z: the quadrants of the rig's "
                "measurements) against the angle from +x. Rings: the predicted maximum of each quadrant; discs: the "
                "rig's measured maximum, in its colour on the same scale."));
}

void WearUnwrappedView::setMaps(std::vector<Entry> maps, const std::array<double, 4>& measuredQuadrantMax_m,
                                double scaleMax_m) {
  maps_ = std::move(maps);
  measured_m_ = measuredQuadrantMax_m;
  scaleMax_m_ = scaleMax_m;
  images_.clear();
  renderedFor_ = QSize();
  update();
}

QRect WearUnwrappedView::cell(int i) const {
  const int n = std::max(1, mapsShown());
  const int w = width(), h = height();
  auto misfit = [](double cw, double ch) { return std::abs(std::log(std::max(1.0, cw) / std::max(1.0, ch) / 2.2)); };
  const bool stacked = misfit(w, h / double(n)) <= misfit(w / double(n), h);
  if (stacked) return QRect(0, i * h / n, w, (i + 1) * h / n - i * h / n);
  return QRect(i * w / n, 0, (i + 1) * w / n - i * w / n, h);
}

void WearUnwrappedView::render() {
  images_.clear();
  renderedFor_ = size();
  const qreal dpr = devicePixelRatioF();
  for (int i = 0; i < mapsShown(); ++i) {
    const QRect c = cell(i);
    report::WearImageOptions o;
    o.scaleMax_m = scaleMax_m_;
    o.measuredQuadrantMax_m = measured_m_;
    o.title = maps_[static_cast<size_t>(i)].title;
    QImage img = report::renderUnwrappedMap(maps_[static_cast<size_t>(i)].map, o, std::max(1, int(c.width() * dpr)),
                                            std::max(1, int(c.height() * dpr)));
    img.setDevicePixelRatio(dpr);
    images_.push_back(std::move(img));
  }
}

const std::vector<QImage>& WearUnwrappedView::images() {
  if (renderedFor_ != size() || int(images_.size()) != mapsShown()) render();
  return images_;
}

void WearUnwrappedView::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  update();  // drawn again at the new size on the next paint
}

void WearUnwrappedView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  const auto& imgs = images();
  for (int i = 0; i < int(imgs.size()); ++i) p.drawImage(cell(i).topLeft(), imgs[size_t(i)]);
}

}  // namespace jw::ui
