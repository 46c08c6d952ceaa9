#pragma once
// A curve-over-crank-angle chart (Qt Charts): slider acceleration by default, or any
// quantity (displacement, velocity, residual) through setValueAxisTitle. Displays the
// curves it is given; it computes nothing itself.
//
// Interaction: a crank-angle cursor follows the mouse and reads out every curve at
// that angle; left drag zooms the angle range, the wheel zooms about the cursor,
// middle (or Shift+left) drag pans, double-click or resetZoom() shows 0-360 degrees.
#include <QChartView>
#include <QString>
#include <QStringList>

#include <vector>

class QAreaSeries;
class QGraphicsLineItem;
class QGraphicsSimpleTextItem;
class QGraphicsRectItem;
class QLineSeries;
class QValueAxis;

namespace jw::ui {

struct AccelerationCurve {
  QString name;                       // legend text
  std::vector<double> crankAngle_deg; // abscissa, 0..360
  std::vector<double> accel_mps2;     // ordinate (slider acceleration, or the chart's quantity)
  QColor colour;                      // invalid: next colour of the chart theme
  bool dashed = false;                // reference curves are dashed when drawn with others
  std::vector<double> spread;         // optional: +-spread drawn as a translucent band (same length)
  double width = 2.0;
};

class AccelerationChart : public QChartView {
  Q_OBJECT
 public:
  explicit AccelerationChart(QWidget* parent = nullptr);

  void setTitle(const QString& title);
  void setValueAxisTitle(const QString& title);
  // Adds a curve; returns its line series (for live appends).
  QLineSeries* addCurve(const AccelerationCurve& curve);
  void clearCurves();
  // Shows exactly `curves` (each with a key naming its data), reusing what is already
  // drawn: curves whose key is gone are removed, new keys added; when the first
  // (reference) key changes all keyed curves are redrawn. Unkeyed (live) curves stay.
  void setCurves(const std::vector<std::pair<QString, AccelerationCurve>>& curves);
  // At most `maxPoints` points for drawing: per bucket its first, min and max sample in
  // order, so peaks survive. Display only; statistics use the full data.
  static AccelerationCurve decimatedForDisplay(const AccelerationCurve& c, int maxPoints = 1200);
  int curveCount() const;  // line series only (bands are not counted)
  QLineSeries* curve(int i) const;

  // Appends points to a curve added before; keeps the value axis fitted.
  void appendPoints(QLineSeries* series, const QList<QPointF>& points, bool replace = false);

  // Angle range shown; y is refitted to what is visible.
  void zoomToAngles(double from_deg, double to_deg);
  void resetZoom();
  void panByAngle(double delta_deg);
  double visibleFrom_deg() const;
  double visibleTo_deg() const;

  // Moves the cursor to `angle_deg`; the readout lists "name: value" of each curve there.
  void setCursorAngle(double angle_deg);
  double cursorAngle() const { return cursorAngle_; }
  QStringList cursorReadout() const { return readout_; }

  bool exportPng(const QString& path, QString* error = nullptr);
  bool exportSvg(const QString& path, QString* error = nullptr);

  QSize sizeHint() const override { return {640, 520}; }
  QSize minimumSizeHint() const override { return {280, 200}; }

 signals:
  void cursorMoved(double angle_deg);
  void angleRangeChanged(double from_deg, double to_deg);

 protected:
  void mouseMoveEvent(QMouseEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  void fitAxes();
  QLineSeries* addCurveUnfitted(const AccelerationCurve& curve);  // addCurve without fitting the value axis
  void updateCursorGraphics();
  void setAngleRange(double from_deg, double to_deg);

  struct Keyed {
    QString key;
    QLineSeries* line = nullptr;
    QAreaSeries* band = nullptr;
  };
  std::vector<Keyed> keyed_;
  QAreaSeries* lastBand_ = nullptr;
  QValueAxis* axisAngle_ = nullptr;
  QValueAxis* axisAccel_ = nullptr;
  QGraphicsLineItem* cursorLine_ = nullptr;
  QGraphicsRectItem* readoutBox_ = nullptr;
  QGraphicsSimpleTextItem* readoutText_ = nullptr;
  double cursorAngle_ = -1.0;
  QStringList readout_;
  bool panning_ = false;
  QPointF panLast_;
};

}  // namespace jw::ui
