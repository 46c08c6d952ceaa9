#include "ui/report_chart_view.h"

#include <QPaintEvent>
#include <QPainter>
#include <QResizeEvent>
#include <QTimer>

namespace jw::ui {

ReportChartView::ReportChartView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  timer_ = new QTimer(this);
  timer_->setSingleShot(true);
  timer_->setInterval(0);
  connect(timer_, &QTimer::timeout, this, [this] {
    if (dirty_) render();
  });
}

void ReportChartView::setSpec(const report::ChartSpec& spec) {
  spec_ = spec;
  hasChart_ = true;
  setToolTip(spec.title);
  dirty_ = true;
  timer_->start();
  update();
}

void ReportChartView::clear(const QString& placeholder) {
  spec_ = {};
  hasChart_ = false;
  placeholder_ = placeholder;
  setToolTip(QString());
  dirty_ = true;
  timer_->start();
  update();
}

QImage ReportChartView::image() {
  if (dirty_ || image_.size() != size() * devicePixelRatioF()) render();
  return image_;
}

void ReportChartView::render() {
  if (rendering_ || width() <= 0 || height() <= 0) return;
  rendering_ = true;
  const qreal dpr = devicePixelRatioF();
  QImage img(size() * dpr, QImage::Format_ARGB32_Premultiplied);
  img.setDevicePixelRatio(dpr);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    const QRectF r(0, 0, width(), height());
    if (hasChart_) {
      report::drawChart(spec_, p, r, r.size());
    } else {
      p.setPen(palette().color(QPalette::PlaceholderText));
      p.drawText(r.adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, placeholder_);
    }
  }
  image_ = img;
  dirty_ = false;
  rendering_ = false;
  update();
}

void ReportChartView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  if (image_.isNull()) {
    p.fillRect(rect(), Qt::white);
  } else {
    // a stale picture scaled until the new one is drawn (right after this event)
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.drawImage(QRectF(rect()), image_);
  }
  if (dirty_) timer_->start();
}

void ReportChartView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  dirty_ = true;
  timer_->start();
}

}  // namespace jw::ui
