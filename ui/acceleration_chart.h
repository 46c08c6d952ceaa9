#pragma once
// A curve-over-crank-angle chart (Qt Charts): slider acceleration by default, or any
// quantity (displacement, velocity, residual) through setValueAxisTitle. Displays the
// curves it is given; it computes nothing itself.
//
// Interaction: a crank-angle cursor follows the mouse and reads out every curve at
// that angle; left drag zooms the angle range, the wheel zooms about the cursor,
// middle (or Shift+left) drag pans, double-click or resetZoom() shows 0-360 degrees.
//
// The legend is the chart's own (Qt Charts' legend cuts names to one row with "…"):
// one entry per curve in as many rows below the plot as needed, each name in full
// (wrapped at spaces when it is wider than the chart), the full name as its tooltip. A
// click on an entry hides or shows the curve (its spread band with it); the value axis
// is fitted to the curves shown.
#include <QChartView>
#include <QPointer>
#include <QSet>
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
  // Removes a curve added before (with its band and legend entry) and deletes it.
  void removeCurve(QLineSeries* series);

  // Hides or shows a curve and its band, as a click on its legend entry does, and fits the
  // value axis to the curves shown. A keyed curve's state is kept by key across setCurves
  // (until setCurves is given a list without that key).
  void setCurveVisible(QLineSeries* series, bool visible);
  void setKeyVisible(const QString& key, bool visible);  // also for a key not drawn yet
  bool isKeyVisible(const QString& key) const { return !hiddenKeys_.contains(key); }

  // The legend as drawn: entries in curve order; text with its line breaks as spaces.
  int legendEntryCount() const { return static_cast<int>(legend_.size()); }
  QString legendText(int i) const;
  QString legendToolTip(int i) const;
  QRect legendEntryRect(int i) const;  // in viewport coordinates (where to click)
  QLineSeries* legendSeries(int i) const;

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
  // A click on the legend hid or showed a keyed curve (not sent for setKeyVisible).
  void curveVisibilityToggled(const QString& key, bool visible);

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
  void showCurve(QLineSeries* series, bool visible);  // series and band, legend style; no refit
  QString keyOf(const QLineSeries* series) const;

  struct LegendEntry {
    QPointer<QLineSeries> line;
    QPointer<QAreaSeries> band;
    QGraphicsRectItem* box = nullptr;  // hit area and tooltip; holds the swatch and the text
    QGraphicsLineItem* swatch = nullptr;
    QGraphicsSimpleTextItem* text = nullptr;
  };
  void addLegendEntry(QLineSeries* line, QAreaSeries* band);
  void removeLegendEntry(const QLineSeries* line);
  void styleLegendEntry(LegendEntry& entry);
  void layoutLegend();  // rows below the plot; the chart's bottom margin makes room for them
  int legendEntryAt(const QPoint& viewportPos) const;
  std::vector<LegendEntry> legend_;
  QSet<QString> hiddenKeys_;
  bool legendPressed_ = false;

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
