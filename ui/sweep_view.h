#pragma once
// The sweep view: a sweep's results table (one row per run: its varied
// parameters and outputs, units in the headers, failed runs marked with their
// error) and a scatter of any output (Y) against any varied parameter (X),
// optionally coloured by a third parameter. Table to CSV, chart to PNG.
// Double-clicking a run that has a stored simulation asks to open it.
// It draws a SweepTable (db::loadSweepTable); it reads nothing itself.
#include <QAbstractTableModel>
#include <QWidget>

#include <vector>

#include "core/sweep/sweep_table.h"

class QChartView;
class QComboBox;
class QLabel;
class QScatterSeries;
class QTableView;

namespace jw::ui {

// "accel_rms_mps2" -> "accel_rms [m/s²]": the unit is read from the name's suffix
// (the engine's naming rule); names without a known suffix are returned unchanged.
QString sweepColumnLabel(const std::string& name, const std::string& pointer = {});

class SweepTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  using QAbstractTableModel::QAbstractTableModel;
  void setTable(const jw::sweep::SweepTable& t);
  const jw::sweep::SweepTable& table() const { return t_; }
  // Columns: run, status, parameters..., outputs..., error.
  int parameterColumn(int p) const { return 2 + p; }
  int outputColumn(int o) const { return 2 + static_cast<int>(t_.parameter_names.size()) + o; }
  int errorColumn() const { return outputColumn(static_cast<int>(t_.output_names.size())); }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation o, int role = Qt::DisplayRole) const override;

 private:
  jw::sweep::SweepTable t_;
};

class SweepView : public QWidget {
  Q_OBJECT
 public:
  explicit SweepView(QWidget* parent = nullptr);

  void setTable(const jw::sweep::SweepTable& table);
  const jw::sweep::SweepTable& table() const { return model_->table(); }
  SweepTableModel* model() const { return model_; }
  QTableView* tableView() const { return view_; }
  QComboBox* xCombo() const { return x_; }       // data: parameter index
  QComboBox* yCombo() const { return y_; }       // data: output index
  QComboBox* groupCombo() const { return group_; }  // data: parameter index, -1 none
  QChartView* chartView() const { return chart_; }
  // The scatter series drawn now (one per group value, or one).
  std::vector<QScatterSeries*> series() const;
  // X of a category (non-numeric) parameter: the category index of each value; its labels.
  QStringList categories() const { return categories_; }

  bool exportCsv(const QString& path, QString* error = nullptr) const;  // atomic
  bool exportPng(const QString& path, QString* error = nullptr);

 signals:
  void openSimulationRequested(qint64 simulationId);

 private:
  void replot();
  void fillCombos();
  void exportCsvDialog();
  void exportPngDialog();

  SweepTableModel* model_ = nullptr;
  QTableView* view_ = nullptr;
  QComboBox *x_ = nullptr, *y_ = nullptr, *group_ = nullptr;
  QChartView* chart_ = nullptr;
  QLabel* title_ = nullptr;
  QStringList categories_;
};

}  // namespace jw::ui

