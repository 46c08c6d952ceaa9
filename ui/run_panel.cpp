#include "ui/run_panel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ui/comparison_data.h"
#include "ui/run_queue.h"

namespace jw::ui {

namespace {
// A task job (a sweep run) has no simulation of its own until it stored one.
QString jobTitle(const RunJob& j) {
  return j.simulationId ? QStringLiteral("#%1  %2").arg(j.simulationId).arg(j.name) : j.name;
}
}  // namespace

RunPanel::RunPanel(RunQueue* queue, QWidget* parent) : QWidget(parent), queue_(queue) {
  table_ = new QTableWidget(0, 6);
  table_->setObjectName(QStringLiteral("runTable"));
  table_->setHorizontalHeaderLabels({tr("Simulation"), tr("State"), tr("Progress"), tr("Time left"), QString(), tr("Message")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->horizontalHeader()->setSectionResizeMode(NameColumn, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setColumnWidth(StateColumn, 80);
  table_->setColumnWidth(RemainingColumn, 80);
  table_->setColumnWidth(CancelColumn, 80);
  table_->setColumnWidth(ProgressColumn, 180);

  summary_ = new QLabel(tr("No runs yet. Right-click a scheme in the project tree and choose Run scheme."));
  auto* cancelAll = new QPushButton(tr("Cancel all"));
  cancelAll->setObjectName(QStringLiteral("cancelAllRuns"));
  connect(cancelAll, &QPushButton::clicked, queue_, &RunQueue::cancelAll);
  auto* top = new QHBoxLayout;
  top->setContentsMargins(0, 0, 0, 0);
  top->addWidget(summary_, 1);
  top->addWidget(cancelAll);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 4);
  layout->addLayout(top);
  layout->addWidget(table_, 1);

  connect(queue_, &RunQueue::jobAdded, this, [this](int row) {
    if (row != table_->rowCount()) return rebuild();
    addRow(row);
    updateRow(row);
  });
  connect(queue_, &RunQueue::jobChanged, this, [this](int row) {
    if (queue_->count() != table_->rowCount()) return rebuild();
    updateRow(row);
  });
}

QPushButton* RunPanel::cancelButton(int row) const {
  return qobject_cast<QPushButton*>(table_->cellWidget(row, CancelColumn));
}

QString RunPanel::stateText(int row) const {
  const QTableWidgetItem* it = table_->item(row, StateColumn);
  return it ? it->text() : QString();
}

void RunPanel::rebuild() {
  table_->setRowCount(0);
  for (int r = 0; r < queue_->count(); ++r) {
    addRow(r);
    updateRow(r);
  }
}

void RunPanel::addRow(int row) {
  table_->insertRow(row);
  const RunJob& j = queue_->job(row);
  auto* name = new QTableWidgetItem(jobTitle(j));
  name->setForeground(schemeColour(j.schemeKey));
  table_->setItem(row, NameColumn, name);
  table_->setItem(row, StateColumn, new QTableWidgetItem);
  auto* bar = new QProgressBar;
  bar->setRange(0, 1000);
  bar->setFormat(QStringLiteral("%p %"));
  table_->setCellWidget(row, ProgressColumn, bar);
  table_->setItem(row, RemainingColumn, new QTableWidgetItem);
  auto* cancel = new QPushButton(tr("Cancel"));
  cancel->setObjectName(QStringLiteral("cancelRun%1").arg(row));
  connect(cancel, &QPushButton::clicked, this, [this, row] { queue_->cancel(row); });
  table_->setCellWidget(row, CancelColumn, cancel);
  table_->setItem(row, MessageColumn, new QTableWidgetItem);
}

void RunPanel::updateRow(int row) {
  if (row < 0 || row >= table_->rowCount()) return;
  const RunJob& j = queue_->job(row);
  table_->item(row, NameColumn)->setText(jobTitle(j));
  table_->item(row, StateColumn)->setText(toString(j.state));
  if (auto* bar = qobject_cast<QProgressBar*>(table_->cellWidget(row, ProgressColumn))) {
    // QProgressBar::setValue repaints at once (repaint(), not update()): one synchronous
    // repaint and flush per bar and poll. With updates off the value is set silently and
    // re-enabling schedules one ordinary update, coalesced with the rest of the window.
    // (While the window held a QOpenGLWidget each such repaint cost 40-60 ms.)
    bar->setUpdatesEnabled(false);
    bar->setValue(static_cast<int>(j.fraction * 1000.0));
    bar->setUpdatesEnabled(true);
  }
  QString left;
  if (j.state == RunState::Running) left = j.remaining_s >= 0 ? tr("%1 s").arg(j.remaining_s, 0, 'f', 1) : tr("…");
  else if (j.state == RunState::Done) left = tr("%1 s total").arg(j.elapsed_s, 0, 'f', 1);
  table_->item(row, RemainingColumn)->setText(left);
  if (QPushButton* b = cancelButton(row)) b->setEnabled(j.state == RunState::Queued || j.state == RunState::Running);
  QString msg = j.message;
  msg.replace('\n', ' ');
  table_->item(row, MessageColumn)->setText(msg.left(200));
  table_->item(row, MessageColumn)->setToolTip(j.message);
  int running = 0, queued = 0;
  for (int r = 0; r < queue_->count(); ++r) {
    running += queue_->job(r).state == RunState::Running;
    queued += queue_->job(r).state == RunState::Queued;
  }
  summary_->setText(tr("%1 running, %2 queued, up to %3 at once").arg(running).arg(queued).arg(queue_->maxThreads()));
}

}  // namespace jw::ui
