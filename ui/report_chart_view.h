#pragma once
// A widget that shows one of the report's charts (report::ChartSpec, drawn by
// report::drawChart), laid out at the widget's size so that its text keeps its
// size when the widget is resized. The picture is drawn outside paintEvent
// (drawChart runs the chart's own layout events) into an image the paint shows.
#include <QImage>
#include <QString>
#include <QWidget>

#include "ui/report/report_charts.h"

class QTimer;

namespace jw::ui {

class ReportChartView : public QWidget {
  Q_OBJECT
 public:
  explicit ReportChartView(QWidget* parent = nullptr);

  void setSpec(const report::ChartSpec& spec);
  void clear(const QString& placeholder);  // no chart: the text instead
  const report::ChartSpec& spec() const { return spec_; }
  bool hasChart() const { return hasChart_; }

  // The picture at the widget's current size (drawn now if out of date).
  QImage image();

  QSize sizeHint() const override { return {420, 300}; }
  QSize minimumSizeHint() const override { return {220, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void render();
  report::ChartSpec spec_;
  bool hasChart_ = false;
  QString placeholder_;
  QImage image_;
  bool dirty_ = true, rendering_ = false;
  QTimer* timer_ = nullptr;
};

}  // namespace jw::ui
