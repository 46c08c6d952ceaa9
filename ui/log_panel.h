#pragma once
// Bottom panel: a timestamped log and a progress bar for long jobs.
#include <QWidget>

class QPlainTextEdit;
class QProgressBar;
class QLabel;

namespace jw::ui {

class LogPanel : public QWidget {
  Q_OBJECT
 public:
  enum class Level { Info, Warning, Error };
  explicit LogPanel(QWidget* parent = nullptr);

  void append(const QString& message, Level level = Level::Info);
  // Shows a job's progress; `maximum` 0 makes the bar "busy". finishProgress() hides it.
  void startProgress(const QString& task, int maximum);
  void setProgress(int value);
  void finishProgress();

  QPlainTextEdit* text() const { return text_; }
  QProgressBar* progressBar() const { return progress_; }

  QSize sizeHint() const override { return {900, 150}; }

 private:
  QPlainTextEdit* text_;
  QLabel* task_;
  QProgressBar* progress_;
};

}  // namespace jw::ui
