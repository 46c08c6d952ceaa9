#pragma once
// The "Loop closure" tab of the comparison view: Explain residual runs
// core/analysis/explain on the comparison shown (the experiment's trials
// against the study and scheme of the chosen simulation) on a worker thread
// with its own project connection, with progress lines and a cancel that takes
// effect between engine runs (nothing stored on cancel). It shows the error
// before and after (RMS residual, relative to the noise floor, model-form
// floor), the chosen effects with parameters +- sigma, explained fraction and
// evidence, the runner-up candidates with their scores and what stays
// unexplained. A result on a stored comparison is stored in it
// (statistics_json.loop_closure); opening a stored comparison shows its
// stored analysis. The curves stored with the analysis are drawn as the
// report draws them (report::loopClosureCharts): measured against the model
// before and after over the crank cycle, the residual before and after, and
// its spectrum with the explained and unexplained lines marked; the numbers
// before and after sit in a table beside the details (effects, candidates,
// notes, progress log), and a paragraph says what the analysis found.
// "against" offers the comparison's simulations, the one of the experiment's
// own scheme first; a choice the user made is kept while the experiment stays.
#include <QByteArray>
#include <QFutureWatcher>
#include <QThreadPool>
#include <QWidget>

#include <atomic>
#include <memory>

#include "ui/comparison_data.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTabWidget;
class QTableWidget;

namespace jw::ui {

class ReportChartView;

class AnalysisPanel : public QWidget {
  Q_OBJECT
 public:
  explicit AnalysisPanel(QWidget* parent = nullptr);
  ~AnalysisPanel() override;

  // What the comparison view shows (its experiment and simulations).
  void setData(const ComparisonData& data);
  // The project and the stored comparison shown (0: not a stored one); shows its stored analysis.
  void setComparison(const QString& projectPath, qint64 comparisonId);

  void explainResidual();  // starts the analysis (no-op while one runs)
  void cancel();
  bool isRunning() const { return running_; }

  // The report shown (ExplainReport::toJson and "input"), empty if none.
  const QByteArray& reportJson() const { return report_; }

  QPushButton* explainButton() const { return explain_; }
  QPushButton* cancelButton() const { return cancel_; }
  QComboBox* simulationBox() const { return against_; }
  QTableWidget* errorTable() const { return errors_; }
  QTableWidget* effectsTable() const { return effects_; }
  QTableWidget* candidatesTable() const { return candidates_; }
  QPlainTextEdit* logView() const { return log_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* summaryLabel() const { return summary_; }
  QTabWidget* detailTabs() const { return details_; }
  // [0] measured and model over the crank cycle, [1] residual before and after, [2] residual spectrum.
  ReportChartView* chartView(int i) const { return i >= 0 && i < 3 ? charts_[i] : nullptr; }

 signals:
  void progressLine(const QString& line);
  void finished(bool ok, const QString& message);  // ok: a report is shown (and stored if the comparison is)
  void stored(qint64 comparisonId);

 private:
  struct Outcome {
    bool ok = false, cancelled = false, stored = false;
    QString message;
    QByteArray json;
  };
  void showReport(const QByteArray& json, const QString& origin);
  void showCharts(const QByteArray& json);
  void clearReport();
  void updateButtons();
  void fitErrorTable();
  ComparisonData data_;
  qint64 experimentId_ = 0;  // of data_
  bool userPicked_ = false;  // "against" chosen by the user for this experiment
  QString path_;
  qint64 comparisonId_ = 0;
  QByteArray report_;
  bool running_ = false;
  std::shared_ptr<std::atomic<bool>> cancelFlag_;
  QThreadPool pool_;
  QFutureWatcher<Outcome>* watcher_ = nullptr;
  QPushButton* explain_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QComboBox* against_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* summary_ = nullptr;
  ReportChartView* charts_[3] = {nullptr, nullptr, nullptr};
  QTabWidget* details_ = nullptr;
  QTableWidget* errors_ = nullptr;
  QTableWidget* effects_ = nullptr;
  QTableWidget* candidates_ = nullptr;
  QPlainTextEdit* unexplained_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
};

}  // namespace jw::ui
