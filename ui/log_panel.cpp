#include "ui/log_panel.h"

#include <QDateTime>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QVBoxLayout>

namespace jw::ui {

LogPanel::LogPanel(QWidget* parent) : QWidget(parent) {
  text_ = new QPlainTextEdit(this);
  text_->setReadOnly(true);
  text_->setMaximumBlockCount(5000);  // a long session must not grow without bound
  text_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  text_->setPlaceholderText(tr("Messages appear here."));

  task_ = new QLabel(tr("Idle"), this);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  progress_->setValue(0);
  progress_->setTextVisible(false);  // no "0%" while idle
  progress_->setEnabled(false);

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(0, 0, 0, 0);
  bar->addWidget(task_);
  bar->addWidget(progress_, 1);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 4);
  layout->setSpacing(3);
  layout->addWidget(text_, 1);
  layout->addLayout(bar);
}

void LogPanel::append(const QString& message, Level level) {
  const QString time = QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss"));
  const char* tag = level == Level::Error ? "error  " : level == Level::Warning ? "warning" : "info   ";
  const QString colour = level == Level::Error ? "#b00020" : level == Level::Warning ? "#8a5a00" : "#202020";
  text_->appendHtml(QStringLiteral("<span style=\"color:#707070\">%1</span> <span style=\"color:%2\">%3 %4</span>")
                        .arg(time, colour, QLatin1String(tag), message.toHtmlEscaped()));
}

void LogPanel::startProgress(const QString& task, int maximum) {
  task_->setText(task);
  progress_->setEnabled(true);
  progress_->setTextVisible(maximum > 0);
  progress_->setRange(0, maximum);
  progress_->setValue(0);
}

void LogPanel::setProgress(int value) { progress_->setValue(value); }

void LogPanel::finishProgress() {
  task_->setText(tr("Idle"));
  progress_->setRange(0, 100);
  progress_->setValue(0);
  progress_->setEnabled(false);
  progress_->setTextVisible(false);
}

}  // namespace jw::ui
