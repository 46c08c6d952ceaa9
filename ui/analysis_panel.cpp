#include "ui/analysis_panel.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent>

#include <algorithm>
#include <cmath>

#include "core/analysis/explain.h"
#include "core/study/study.h"
#include "db/comparison_store.h"
#include "ui/report/loop_closure_charts.h"
#include "ui/report_chart_view.h"

namespace jw::ui {

namespace {

QString num(double v) { return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("—"); }

QTableWidget* makeTable(const QStringList& headers, const QString& name) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()));
  t->setObjectName(name);
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->horizontalHeader()->setStretchLastSection(true);
  return t;
}

void setRow(QTableWidget* t, int row, const QStringList& cells) {
  for (int c = 0; c < cells.size(); ++c) {
    auto* it = new QTableWidgetItem(cells[c]);
    it->setToolTip(cells[c]);
    if (c > 0 && !cells[c].isEmpty() && (cells[c][0].isDigit() || cells[c][0] == '-' || cells[c][0] == QChar(0x2014)))
      it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    t->setItem(row, c, it);
  }
}

// What the analysis found, as one paragraph (the numbers as the table shows them).
QString summaryParagraph(const QJsonObject& r) {
  auto d = [](const QJsonObject& o, const char* k) {
    const QJsonValue v = o.value(QLatin1String(k));
    return v.isDouble() ? v.toDouble() : NAN;
  };
  const QJsonObject in = r.value("input").toObject();
  const QJsonObject cyc = r.value("cycle_averaged").toObject();
  const double nf = d(r, "noise_floor_mps2");
  QStringList claimed;
  for (const QJsonValue& ev : r.value("effects").toArray()) {
    const QJsonObject e = ev.toObject();
    QString name = e.value("id").toString().replace('_', ' ');
    if (!e.value("variant").toString().isEmpty()) name += QStringLiteral(" (%1)").arg(e.value("variant").toString());
    claimed << QObject::tr("%1, which explains %2 % of the excess residual").arg(name, num(100.0 * d(e, "explained_fraction")));
  }
  QString text;
  if (in.contains("simulation_id"))
    text = QObject::tr("Against simulation %1 (scheme %2): ")
               .arg(in.value("simulation_id").toInteger())
               .arg(in.value("scheme").toString().isEmpty() ? QStringLiteral("?") : in.value("scheme").toString());
  text += claimed.isEmpty() ? QObject::tr("no missing effect is significant; the residual is within what noise and model "
                                          "sensitivity explain. ")
                            : QObject::tr("the model lacked %1. ").arg(claimed.join(QObject::tr("; and ")));
  text += QObject::tr("The residual of all samples goes from %1 to %2 m/s² RMS (%3 → %4 × the noise floor of %5 m/s² from the "
                      "trial spread); its cycle average from %6 to %7 m/s² (noise %8 m/s², model-form floor %9 m/s²). ")
              .arg(num(d(r, "rms_before_mps2")), num(d(r, "rms_after_mps2")), num(d(r, "rms_before_mps2") / nf),
                   num(d(r, "rms_after_mps2") / nf), num(nf), num(d(cyc, "rms_before_mps2")), num(d(cyc, "rms_after_mps2")),
                   num(d(cyc, "noise_floor_mps2")), num(d(r, "model_form_floor_mps2")));
  QStringList left;
  for (const QJsonValue& u : r.value("unexplained").toArray()) left << u.toObject().value("description").toString();
  text += left.isEmpty() ? QObject::tr("Nothing is left unexplained above the noise floor.")
                         : QObject::tr("Left unexplained: %1.").arg(left.join(QStringLiteral("; ")));
  return text;
}

}  // namespace

AnalysisPanel::AnalysisPanel(QWidget* parent) : QWidget(parent) {
  pool_.setMaxThreadCount(1);
  explain_ = new QPushButton(tr("Explain residual"));
  explain_->setObjectName(QStringLiteral("explainResidualButton"));
  explain_->setToolTip(tr("Find, fit and rank the effects the model lacks (re-simulates the engine; minutes for a "
                          "clearance scheme)"));
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setObjectName(QStringLiteral("explainCancelButton"));
  against_ = new QComboBox;
  against_->setObjectName(QStringLiteral("explainSimulationBox"));
  against_->setMinimumContentsLength(24);
  status_ = new QLabel(tr("No analysis yet."));
  status_->setObjectName(QStringLiteral("explainStatus"));
  status_->setWordWrap(true);
  auto* bar = new QHBoxLayout;
  bar->addWidget(explain_);
  bar->addWidget(cancel_);
  bar->addWidget(new QLabel(tr("against")));
  bar->addWidget(against_);
  bar->addStretch(1);
  // What the analysis found, in words: a paragraph across the panel.
  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("explainSummary"));
  summary_->setWordWrap(true);
  summary_->setTextFormat(Qt::PlainText);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Minimum);

  auto* charts = new QSplitter(Qt::Horizontal);
  charts->setObjectName(QStringLiteral("explainCharts"));
  const char* names[3] = {"explainCycleChart", "explainResidualChart", "explainSpectrumChart"};
  for (int i = 0; i < 3; ++i) {
    charts_[i] = new ReportChartView;
    charts_[i]->setObjectName(QLatin1String(names[i]));
    charts->addWidget(charts_[i]);
    charts->setCollapsible(i, false);
  }

  errors_ = makeTable({tr("Residual (measured − simulated)"), tr("Before"), tr("After")}, QStringLiteral("explainErrors"));
  errors_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  errors_->horizontalHeader()->setStretchLastSection(false);  // a stretched last section is at least 100 px wide
  errors_->setSelectionMode(QAbstractItemView::NoSelection);
  effects_ = makeTable({tr("Chosen effect"), tr("Parameter"), tr("Value"), tr("± σ"), tr("Explained"), tr("Evidence")},
                       QStringLiteral("explainEffects"));
  candidates_ = makeTable({tr("Candidate"), tr("Variant"), tr("Score (ΔBIC)"), tr("Δχ²"), tr("p"), tr("Significant")},
                          QStringLiteral("explainCandidates"));
  unexplained_ = new QPlainTextEdit;
  unexplained_->setObjectName(QStringLiteral("explainUnexplained"));
  unexplained_->setReadOnly(true);
  unexplained_->setPlaceholderText(tr("What no candidate explains, and the analysis notes"));
  log_ = new QPlainTextEdit;
  log_->setObjectName(QStringLiteral("explainLog"));
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(2000);
  log_->setPlaceholderText(tr("Progress of the analysis"));
  details_ = new QTabWidget;
  details_->setObjectName(QStringLiteral("explainDetails"));
  details_->addTab(effects_, tr("Effects"));
  details_->addTab(candidates_, tr("Candidates"));
  details_->addTab(unexplained_, tr("Unexplained and notes"));
  details_->addTab(log_, tr("Log"));

  // Below the charts: the numbers before and after (as wide as their text) beside the details.
  // A layout, not a splitter: it holds the table at the width its text needs (fitErrorTable).
  auto* bottom = new QWidget;
  auto* bottomLayout = new QHBoxLayout(bottom);
  bottomLayout->setContentsMargins(0, 0, 0, 0);
  errors_->setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Expanding);
  details_->setMinimumWidth(240);  // the tables inside it scroll; the error table does not
  bottomLayout->addWidget(errors_, 0);
  bottomLayout->addWidget(details_, 1);
  auto* split = new QSplitter(Qt::Vertical);
  split->setObjectName(QStringLiteral("explainSplit"));
  split->addWidget(charts);
  split->addWidget(bottom);
  split->setCollapsible(0, false);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  split->setSizes({380, 240});   // scaled to the panel on its first layout
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(bar);
  layout->addWidget(status_);
  layout->addWidget(summary_);
  layout->addWidget(split, 1);
  clearReport();

  connect(explain_, &QPushButton::clicked, this, &AnalysisPanel::explainResidual);
  connect(cancel_, &QPushButton::clicked, this, &AnalysisPanel::cancel);
  connect(this, &AnalysisPanel::progressLine, log_, &QPlainTextEdit::appendPlainText);
  connect(against_, &QComboBox::activated, this, [this] { userPicked_ = true; });
  updateButtons();
}

AnalysisPanel::~AnalysisPanel() {
  if (cancelFlag_) cancelFlag_->store(true);
  pool_.waitForDone();
}

void AnalysisPanel::setData(const ComparisonData& data) {
  data_ = data;
  qint64 exp = 0;
  QString expScheme;  // the experiment's own scheme (ExperimentInfo::scheme, from its files' metadata)
  for (const auto& s : data.sources)
    if (s.kind == QLatin1String("experiment")) exp = s.id, expScheme = s.schemeKey;
  // A choice the user made stays while the experiment does (a refresh); another
  // experiment starts from the simulation of its own scheme.
  if (exp != experimentId_) userPicked_ = false;
  experimentId_ = exp;
  const qint64 keep = userPicked_ ? against_->currentData().toLongLong() : 0;
  against_->clear();
  int kept = -1, own = -1, lastSim = -1;
  for (const auto& s : data.sources) {
    if (s.id <= 0 || s.kind == QLatin1String("experiment")) continue;  // the closed-form reference has no id
    against_->addItem(s.kind == QLatin1String("ideal") ? tr("%1 (sim %2)").arg(s.label).arg(s.id) : s.label, s.id);
    const int row = against_->count() - 1;
    if (s.id == keep) kept = row;
    if (own < 0 && !expScheme.isEmpty() && s.schemeKey == expScheme) own = row;
    if (s.kind == QLatin1String("simulation")) lastSim = row;
  }
  if (kept < 0) userPicked_ = false;
  // Without a simulation of its scheme: the last one with a model to explain against (not the ideal reference).
  const int pick = kept >= 0 ? kept : own >= 0 ? own : lastSim >= 0 ? lastSim : against_->count() - 1;
  against_->setCurrentIndex(pick);
  updateButtons();
}

void AnalysisPanel::setComparison(const QString& projectPath, qint64 comparisonId) {
  const bool same = projectPath == path_ && comparisonId == comparisonId_;
  path_ = projectPath;
  comparisonId_ = comparisonId;
  updateButtons();
  if (same || running_) return;
  clearReport();
  if (comparisonId <= 0 || path_.isEmpty()) {
    status_->setText(tr("Not a stored comparison: a result is shown, not stored (save the comparison to keep it)."));
    return;
  }
  try {
    auto p = db::Project::open(path_);
    const auto c = db::loadComparison(*p, comparisonId);
    const QJsonObject lc = QJsonDocument::fromJson(c.statistics_json).object().value("loop_closure").toObject();
    if (lc.isEmpty()) {
      status_->setText(tr("Comparison %1 \"%2\" has no stored analysis yet.").arg(comparisonId).arg(c.name));
      return;
    }
    showReport(QJsonDocument(lc).toJson(QJsonDocument::Compact), tr("stored in comparison %1").arg(comparisonId));
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot read comparison %1: %2").arg(comparisonId).arg(QString::fromStdString(e.what())));
  }
}

void AnalysisPanel::updateButtons() {
  qint64 exp = 0;
  for (const auto& s : data_.sources)
    if (s.kind == QLatin1String("experiment")) exp = s.id;
  explain_->setEnabled(!running_ && exp > 0 && against_->count() > 0 && !path_.isEmpty());
  cancel_->setEnabled(running_);
  against_->setEnabled(!running_);
}

void AnalysisPanel::explainResidual() {
  if (running_) return;
  qint64 exp = 0;
  for (const auto& s : data_.sources)
    if (s.kind == QLatin1String("experiment")) exp = s.id;
  const qint64 sim = against_->currentData().toLongLong();
  if (path_.isEmpty() || exp <= 0 || sim <= 0) {
    status_->setText(tr("Explain residual needs an experiment and a finished simulation in the comparison."));
    return;
  }
  running_ = true;
  cancelFlag_ = std::make_shared<std::atomic<bool>>(false);
  log_->clear();
  details_->setCurrentWidget(log_);
  status_->setText(tr("Explaining the residual of experiment %1 against simulation %2…").arg(exp).arg(sim));
  updateButtons();
  const QString path = path_;
  const qint64 comparison = comparisonId_;
  auto flag = cancelFlag_;
  watcher_ = new QFutureWatcher<Outcome>(this);
  connect(watcher_, &QFutureWatcherBase::finished, this, [this, w = watcher_] {
    w->deleteLater();
    if (w != watcher_) return;
    watcher_ = nullptr;
    running_ = false;
    const Outcome o = w->result();
    updateButtons();
    if (o.ok) {
      details_->setCurrentWidget(effects_);
      showReport(o.json, o.stored ? tr("stored in comparison %1").arg(comparisonId_) : tr("not stored (unsaved comparison)"));
      if (o.stored) emit stored(comparisonId_);
    } else {
      status_->setText(o.cancelled ? tr("Cancelled: nothing stored.") : tr("Analysis failed: %1").arg(o.message));
    }
    emit finished(o.ok, o.ok ? status_->text() : o.message);
  });
  watcher_->setFuture(QtConcurrent::run(&pool_, [this, path, comparison, exp, sim, flag]() -> Outcome {
    Outcome o;
    auto line = [this](const QString& s) {
      QMetaObject::invokeMethod(this, [this, s] { emit progressLine(s); }, Qt::QueuedConnection);
    };
    try {
      auto p = db::Project::open(path);
      const auto in = db::loopClosureInputFor(*p, exp, sim);
      line(tr("%1 trials of \"%2\" against simulation %3 \"%4\" (scheme %5)")
               .arg(in.trials.size())
               .arg(in.experiment_name)
               .arg(in.simulation_id)
               .arg(in.simulation_name)
               .arg(in.scheme));
      analysis::ExplainOptions opt;
      opt.threads = 2;
      opt.log = [line](const std::string& s) { line(QString::fromStdString(s)); };
      opt.cancelled = [flag] { return flag->load(); };
      const auto doc = study::parseStudyJson(in.study_json, "simulation " + std::to_string(in.simulation_id));
      const auto rep = analysis::explain(doc, in.scheme, in.trials, opt);
      if (flag->load()) {
        o.cancelled = true;
        return o;
      }
      nlohmann::json j = rep.toJson();
      j["input"] = {{"comparison_id", comparison},
                    {"experiment_id", exp},
                    {"simulation_id", sim},
                    {"scheme", in.scheme_key.toStdString()}};
      o.json = QByteArray::fromStdString(j.dump());
      if (comparison > 0) {
        // Stored only if the comparison is the one analysed (its experiment, this simulation among its own).
        const auto c = db::loadComparison(*p, comparison);
        if (c.experiment_id == exp && std::find(c.simulation_ids.begin(), c.simulation_ids.end(), sim) != c.simulation_ids.end()) {
          db::storeLoopClosure(*p, comparison, o.json);
          o.stored = true;
        }
      }
      o.ok = true;
    } catch (const analysis::ExplainCancelled&) {
      o.cancelled = true;
    } catch (const std::exception& e) {
      o.cancelled = flag->load();
      o.message = QString::fromStdString(e.what());
    }
    return o;
  }));
}

void AnalysisPanel::cancel() {
  if (!running_ || !cancelFlag_) return;
  cancelFlag_->store(true);
  status_->setText(tr("Cancelling…"));
  cancel_->setEnabled(false);
}

void AnalysisPanel::clearReport() {
  report_.clear();
  errors_->setRowCount(0);
  effects_->setRowCount(0);
  candidates_->setRowCount(0);
  unexplained_->clear();
  summary_->clear();
  summary_->setVisible(false);
  for (auto* c : charts_) c->clear(tr("Explain residual draws here the measured mean against the model before and after the "
                                      "fit, the residual, and its spectrum."));
  fitErrorTable();
}

// As wide and tall as its text, so that it reads without scrolling.
void AnalysisPanel::fitErrorTable() {
  errors_->resizeColumnsToContents();
  errors_->resizeRowsToContents();
  // from the text, not the current widths (the last column stretches to what it is given)
  const QAbstractItemView* view = errors_;
  int w = 2 * errors_->frameWidth() + errors_->verticalScrollBar()->sizeHint().width();
  for (int c = 0; c < errors_->columnCount(); ++c)
    w += std::max(view->sizeHintForColumn(c), errors_->horizontalHeader()->sectionSizeHint(c));
  int h = 2 * errors_->frameWidth() + errors_->horizontalHeader()->sizeHint().height();
  for (int r = 0; r < errors_->rowCount(); ++r) h += errors_->rowHeight(r);
  errors_->setMinimumSize(w, h);
  errors_->setMaximumWidth(w);
}

void AnalysisPanel::showCharts(const QByteArray& json) {
  const nlohmann::json j = nlohmann::json::parse(json.constData(), json.constData() + json.size(), nullptr, false);
  const auto curves = analysis::LoopClosureCurves::fromJson(j.is_object() && j.contains("curves") ? j["curves"] : nlohmann::json());
  const auto specs = report::loopClosureCharts(curves);
  for (int i = 0; i < 3; ++i) {
    if (i < static_cast<int>(specs.size())) charts_[i]->setSpec(specs[i]);
    else charts_[i]->clear(tr("This analysis has no curves stored with it (made before they were kept): run Explain residual "
                              "again to draw them."));
  }
}

void AnalysisPanel::showReport(const QByteArray& json, const QString& origin) {
  clearReport();
  report_ = json;
  const QJsonObject r = QJsonDocument::fromJson(json).object();
  auto d = [](const QJsonObject& o, const char* k) {
    const QJsonValue v = o.value(QLatin1String(k));
    return v.isDouble() ? v.toDouble() : NAN;
  };
  const double nf = d(r, "noise_floor_mps2");
  const QJsonObject cyc = r.value("cycle_averaged").toObject();
  const double cnf = d(cyc, "noise_floor_mps2");
  const double mff = d(r, "model_form_floor_mps2");
  errors_->setRowCount(6);
  setRow(errors_, 0, {tr("RMS, all samples [m/s²]"), num(d(r, "rms_before_mps2")), num(d(r, "rms_after_mps2"))});
  setRow(errors_, 1, {tr("× noise floor (%1 m/s², trial spread)").arg(num(nf)), num(d(r, "rms_before_mps2") / nf),
                      num(d(r, "rms_after_mps2") / nf)});
  setRow(errors_, 2, {tr("RMS, cycle-averaged [m/s²]"), num(d(cyc, "rms_before_mps2")), num(d(cyc, "rms_after_mps2"))});
  setRow(errors_, 3, {tr("× cycle-averaged noise floor (%1 m/s²)").arg(num(cnf)), num(d(cyc, "rms_before_mps2") / cnf),
                      num(d(cyc, "rms_after_mps2") / cnf)});
  setRow(errors_, 4, {tr("Model-form floor [m/s²]"), num(mff), num(mff)});
  setRow(errors_, 5, {tr("χ² (%1 elements)").arg(cyc.value("elements").toInt()), num(d(cyc, "chi2_before")),
                      num(d(cyc, "chi2_after"))});
  fitErrorTable();
  showCharts(json);

  const QJsonArray effects = r.value("effects").toArray();
  int row = 0;
  for (const QJsonValue& ev : effects) {
    const QJsonObject e = ev.toObject();
    const QJsonObject p = e.value("parameters").toObject();
    QString name = e.value("id").toString();
    if (!e.value("variant").toString().isEmpty()) name += QStringLiteral(" (%1)").arg(e.value("variant").toString());
    const QString explained = QStringLiteral("%1 %").arg(num(100.0 * d(e, "explained_fraction")));
    bool first = true;
    for (auto it = p.begin(); it != p.end(); ++it) {
      if (it.key().endsWith(QLatin1String("_sigma"))) continue;
      const QJsonValue sig = p.value(it.key() + QStringLiteral("_sigma"));
      const QString value = it->isDouble() ? num(it->toDouble()) : it->toVariant().toString();
      effects_->insertRow(row);
      setRow(effects_, row++, {first ? name : QString(), it.key(), value, sig.isDouble() ? num(sig.toDouble()) : QString(),
                               first ? explained : QString(), first ? e.value("evidence").toString() : QString()});
      first = false;
    }
    if (first) {
      effects_->insertRow(row);
      setRow(effects_, row++, {name, QString(), QString(), QString(), explained, e.value("evidence").toString()});
    }
  }
  if (effects.isEmpty()) {
    effects_->insertRow(0);
    setRow(effects_, 0, {tr("none significant"), QString(), QString(), QString(), QString(),
                         tr("the residual is within what noise and model sensitivity explain")});
  }
  // The evidence is a sentence: it wraps in its column (stretched to the panel) instead of running off.
  effects_->resizeColumnsToContents();
  effects_->setColumnWidth(5, 280);
  effects_->setWordWrap(true);
  effects_->resizeRowsToContents();

  const QJsonArray cands = r.value("candidates").toArray();
  candidates_->setRowCount(static_cast<int>(cands.size()));
  for (int i = 0; i < cands.size(); ++i) {
    const QJsonObject c = cands[i].toObject();
    setRow(candidates_, i, {c.value("id").toString(), c.value("variant").toString(), num(d(c, "score")),
                            num(d(c, "delta_chi2")), num(d(c, "p_value")), c.value("significant").toBool() ? tr("yes") : tr("no")});
  }
  candidates_->resizeColumnsToContents();

  QStringList text;
  for (const QJsonValue& u : r.value("unexplained").toArray())
    text << tr("Unexplained: %1").arg(u.toObject().value("description").toString());
  if (text.isEmpty()) text << tr("Nothing left unexplained above the noise floor.");
  for (const QJsonValue& n : r.value("notes").toArray()) text << tr("Note: %1").arg(n.toString());
  unexplained_->setPlainText(text.join('\n'));
  summary_->setText(summaryParagraph(r));
  summary_->setVisible(true);
  status_->setText(tr("%1 effect(s); RMS residual %2 → %3 m/s² (%4 → %5 × noise floor); %6 engine runs, %7 s; %8")
                       .arg(effects.size())
                       .arg(num(d(r, "rms_before_mps2")), num(d(r, "rms_after_mps2")), num(d(r, "rms_before_mps2") / nf),
                            num(d(r, "rms_after_mps2") / nf))
                       .arg(r.value("simulations").toInt())
                       .arg(num(d(r, "wall_time_s")))
                       .arg(origin));
}

}  // namespace jw::ui
