#pragma once
// The comparison view: acceleration, displacement, velocity and residual over crank
// angle on their own tabs (measured mean with its trial spread as a band, the
// ideal-joint reference dashed, one colour per scheme everywhere), and the Table-7
// statistics. Zoom 120-240 degrees in one click; charts to PNG/SVG, table to CSV or
// to the clipboard as text. It draws ComparisonData; it computes nothing. A source
// hidden by a click on its legend entry is hidden on every quantity tab (until it leaves
// the comparison); each chart's value axis fits the curves shown.
#include <QSet>
#include <QWidget>

#include "ui/acceleration_chart.h"
#include "ui/comparison_data.h"

class QLabel;
class QLineSeries;
class QTabWidget;
class QTableWidget;
class QToolButton;
class QPlainTextEdit;

namespace jw::ui {

class AccelerationChart;
class AnalysisPanel;

class ComparisonView : public QWidget {
  Q_OBJECT
 public:
  explicit ComparisonView(QWidget* parent = nullptr);

  void setData(const ComparisonData& data, const QString& title);
  const ComparisonData& data() const { return data_; }

  // Live curve of a running simulation on the acceleration, displacement and velocity
  // tabs; samples in crank order; a new revolution starts the curve afresh.
  void appendLive(qint64 simulationId, const QString& label, const QColor& colour,
                  const std::vector<double>& angle_deg, const std::vector<double>& accel_mps2,
                  const std::vector<double>& disp_m, const std::vector<double>& vel_mps);
  void removeLive(qint64 simulationId);
  int liveCurveCount() const { return static_cast<int>(live_.size()); }
  int livePointCount(qint64 simulationId) const;     // points drawn now
  size_t liveSamplesReceived(qint64 simulationId) const;  // samples streamed so far

  enum Tab { AccelerationTab, DisplacementTab, VelocityTab, ResidualTab, StatisticsTab, LoopClosureTab };
  QTabWidget* tabs() const { return tabs_; }
  AccelerationChart* accelerationChart() const { return accel_; }
  AccelerationChart* displacementChart() const { return disp_; }
  AccelerationChart* velocityChart() const { return vel_; }
  AccelerationChart* residualChart() const { return resid_; }
  AccelerationChart* currentChart() const;
  QTableWidget* statisticsTable() const { return table_; }
  AnalysisPanel* analysisPanel() const { return analysis_; }  // the "Loop closure" tab

  void zoomToDeadCentreRange();  // 120-240 degrees on every chart
  void resetZoom();
  void setAngleRange(double from_deg, double to_deg);
  QString statisticsText() const;  // what "Copy table" puts on the clipboard
  void copyStatistics() const;
  bool exportStatisticsCsv(const QString& path, QString* error = nullptr) const;
  bool exportCurrentChart(const QString& path, QString* error = nullptr);  // .png or .svg by suffix

 signals:
  void saveComparisonRequested();

 private:
  void fillTable();
  void applyPending(int tab);
  struct Live {
    qint64 id = 0;
    AccelerationCurve curve;  // name and pen of the live series
    QLineSeries* accel = nullptr;  // null until its chart shows the run
    QLineSeries* disp = nullptr;
    QLineSeries* vel = nullptr;
    double lastAngle = -1.0;
    QList<QPointF> a, x, v;  // the revolution being computed
    size_t received = 0;     // samples handed over so far
  };
  std::vector<Live> live_;
  ComparisonData data_;
  QTabWidget* tabs_ = nullptr;
  AccelerationChart* accel_ = nullptr;
  AccelerationChart* disp_ = nullptr;
  AccelerationChart* vel_ = nullptr;
  AccelerationChart* resid_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPlainTextEdit* notes_ = nullptr;
  AnalysisPanel* analysis_ = nullptr;
  bool syncing_ = false;
  QSet<QString> hidden_;  // keys of the sources hidden by a legend click (all quantity tabs)
  // Curves of hidden tabs wait until their tab is shown (drawing costs GUI time).
  std::vector<std::pair<QString, AccelerationCurve>> pending_[4];
  bool dirty_[4] = {false, false, false, false};
};

}  // namespace jw::ui
