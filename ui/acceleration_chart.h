#pragma once
// Slider acceleration over crank angle (Qt Charts). Displays curves it is given; it
// computes nothing itself.
#include <QChartView>
#include <QString>

#include <vector>

class QLineSeries;
class QValueAxis;

namespace jw::ui {

struct AccelerationCurve {
  QString name;                       // legend text
  std::vector<double> crankAngle_deg; // abscissa, 0..360
  std::vector<double> accel_mps2;     // slider acceleration along the guide
  QColor colour;                      // invalid: next colour of the chart theme
  bool dashed = false;                // reference curves are dashed when drawn with others
};

class AccelerationChart : public QChartView {
  Q_OBJECT
 public:
  explicit AccelerationChart(QWidget* parent = nullptr);

  void setTitle(const QString& title);
  void addCurve(const AccelerationCurve& curve);
  void clearCurves();
  int curveCount() const;

  QSize sizeHint() const override { return {640, 520}; }
  QSize minimumSizeHint() const override { return {280, 200}; }

 private:
  void fitAxes();

  QValueAxis* axisAngle_ = nullptr;
  QValueAxis* axisAccel_ = nullptr;
};

}  // namespace jw::ui
