#pragma once
// The runs dock: one row per queued/running/finished simulation with its state,
// a progress bar with the estimated time left, and a Cancel button.
#include <QWidget>

class QTableWidget;
class QPushButton;
class QLabel;

namespace jw::ui {

class RunQueue;

class RunPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RunPanel(RunQueue* queue, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }
  QPushButton* cancelButton(int row) const;
  QString stateText(int row) const;

  enum Column { NameColumn, StateColumn, ProgressColumn, RemainingColumn, CancelColumn, MessageColumn };

 private:
  void addRow(int row);
  void updateRow(int row);
  void rebuild();

  RunQueue* queue_;
  QTableWidget* table_;
  QLabel* summary_;
};

}  // namespace jw::ui
