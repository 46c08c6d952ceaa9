#include "ui/report/report.h"

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextDocument>
#include <QTextBlock>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "db/comparison_store.h"
#include "ui/report/report_charts.h"
#include "ui/report/loop_closure_charts.h"
#include "ui/report/report_data.h"
#include "ui/report/report_summary.h"
#include "ui/report/wear_render.h"

namespace jw::report {

namespace {

// ---------------------------------------------------------------- content

// The report as a flow of blocks, laid out on pages for the PDF and joined for the HTML.
struct Block {
  enum class Kind { Html, Chart, Image, PageBreak } kind = Kind::Html;
  QString html;      // Html: a fragment (the subset QTextDocument understands)
  ChartSpec chart;   // Chart
  QImage image;      // Image
  QString caption;   // Chart / Image: printed under it
  bool keepWithNext = false;  // headings
};

QString esc(const QString& s) { return s.toHtmlEscaped(); }
QString num(double v, int digits = 5) { return std::isfinite(v) ? QString::number(v, 'g', digits) : QStringLiteral("—"); }
QString um(double m) { return std::isfinite(m) ? QString::number(m * 1e6, 'g', 4) : QStringLiteral("—"); }

const char* kTableAttrs = "border=\"1\" cellspacing=\"0\" cellpadding=\"3\" width=\"100%\"";

QString tableHtml(const QStringList& header, const std::vector<QStringList>& rows, const std::vector<bool>& bold = {},
                  const std::vector<int>& widthsPercent = {}) {
  QString h = QStringLiteral("<table %1><thead><tr>").arg(QLatin1String(kTableAttrs));
  for (qsizetype i = 0; i < header.size(); ++i)
    h += static_cast<size_t>(i) < widthsPercent.size()
             ? QStringLiteral("<th width=\"%1%\">%2</th>").arg(widthsPercent[i]).arg(esc(header[i]))
             : QStringLiteral("<th>%1</th>").arg(esc(header[i]));
  h += QStringLiteral("</tr></thead><tbody>");
  for (size_t i = 0; i < rows.size(); ++i) {
    const bool b = i < bold.size() && bold[i];
    h += QStringLiteral("<tr>");
    for (const QString& c : rows[i]) h += b ? QStringLiteral("<td><b>%1</b></td>").arg(esc(c)) : QStringLiteral("<td>%1</td>").arg(esc(c));
    h += QStringLiteral("</tr>");
  }
  return h + QStringLiteral("</tbody></table>");
}

// anchor: the HTML id of a section (the same sections, in the same order, in the PDF and the HTML).
Block heading(const QString& text, int level = 2, const QString& anchor = {}) {
  Block b;
  b.html = anchor.isEmpty() ? QStringLiteral("<h%1>%2</h%1>").arg(level).arg(esc(text))
                            : QStringLiteral("<h%1 id=\"%3\">%2</h%1>").arg(level).arg(esc(text), anchor);
  b.keepWithNext = true;
  return b;
}
Block html(const QString& h) {
  Block b;
  b.html = h;
  return b;
}
QString para(const QString& text) { return QStringLiteral("<p>%1</p>").arg(esc(text)); }
QString list(const QStringList& items) {
  QString h = QStringLiteral("<ul>");
  for (const QString& i : items) h += QStringLiteral("<li>%1</li>").arg(esc(i));
  return h + QStringLiteral("</ul>");
}

QString simLabel(const SimulationPart& s) { return QStringLiteral("sim %1 (scheme %2)").arg(s.info.id).arg(s.info.scheme_key); }

QString solverSummary(const SimulationPart& s) {
  QStringList parts;
  for (const Parameter& p : s.parameters)
    if (p.path.startsWith(QLatin1String("solver.")))
      parts << QStringLiteral("%1 = %2%3").arg(p.path.mid(7), p.value, p.unit.isEmpty() || p.unit == "1" ? QString() : QLatin1Char(' ') + p.unit);
  const QString overrides = QString::fromUtf8(s.info.solver_settings_json).trimmed();
  if (!overrides.isEmpty() && overrides != QLatin1String("{}")) parts << QObject::tr("overrides %1").arg(overrides);
  return parts.join(QStringLiteral("; "));
}

// The wear maps as one image: a row per simulation, its shell view and its unwrapped map side by side.
struct WearFigure {
  QImage image;
  double scaleMax_m = NAN;  // the one colour scale of every row
};

// The statistics table: rows then % change rows.
std::vector<QStringList> statisticsRows(const ReportData& d, std::vector<bool>* bold) {
  std::vector<QStringList> rows;
  for (const auto& r : d.rows) {
    rows.push_back({r.scheme, r.source, num(r.stats.max_mps2), num(r.stats.min_mps2), num(r.stats.mean_abs_mps2),
                    num(r.stats.rms_mps2), num(r.stats.msd_from_ideal_m2ps4)});
    bold->push_back(false);
  }
  auto pc = [](double v) { return std::isfinite(v) ? QString::number(v, 'f', 2) + QStringLiteral(" %") : QStringLiteral("—"); };
  for (const auto& ch : d.changes) {
    const auto& c = ch.percent;
    QString msd = pc(c.msd_from_ideal_m2ps4);
    if (std::isfinite(ch.paper_msd_percent)) msd += QObject::tr(" (paper: %1)").arg(pc(ch.paper_msd_percent));
    rows.push_back({QString::fromStdString(ch.label).replace(QStringLiteral("->"), QStringLiteral("→")),
                    QObject::tr("change, %1 → %2").arg(d.rows[ch.from].source, d.rows[ch.to].source), pc(c.max_mps2),
                    pc(c.min_mps2), pc(c.mean_abs_mps2), pc(c.rms_mps2), msd});
    bold->push_back(true);
  }
  return rows;
}

// A parameter table, one value column per simulation; rows that differ in bold.
QString parameterTableHtml(const std::vector<const SimulationPart*>& sims, bool onlyDiffering) {
  std::vector<std::vector<Parameter>> lists;
  QStringList header{QObject::tr("parameter"), QObject::tr("unit")};
  for (const auto* s : sims) {
    lists.push_back(s->parameters);
    header << simLabel(*s);
  }
  std::vector<QStringList> rows;
  std::vector<bool> bold;
  for (const ParameterRow& r : parameterTable(lists, onlyDiffering)) {
    QStringList row{r.path, r.unit};
    for (const QString& v : r.values) row << v;
    rows.push_back(row);
    bold.push_back(r.differs && !onlyDiffering);
  }
  std::vector<int> widths{30, 7};
  for (size_t i = 0; i < sims.size(); ++i) widths.push_back(63 / static_cast<int>(sims.size()));
  return tableHtml(header, rows, bold, widths);
}

QString percentText(double fraction) { return std::isfinite(fraction) ? QString::number(100.0 * fraction, 'f', 0) + " %" : "—"; }

// Page 1: the verdict, what was compared and the key figures; every number from ReportData via the
// summary. One block: it is laid out as one piece (no gaps between blocks), so it fits the page.
void summaryPage(const ReportData& d, const ReportSummary& s, const QString& title, std::vector<Block>& out) {
  auto h2 = [](const QString& text, const char* anchor) {
    return QStringLiteral("<h2 id=\"%1\">%2</h2>").arg(QLatin1String(anchor), esc(text));
  };
  auto h3 = [](const QString& text) { return QStringLiteral("<h3>%1</h3>").arg(esc(text)); };
  QString h = QStringLiteral("<h1>%1</h1><table width=\"100%\" cellpadding=\"6\" cellspacing=\"0\" border=\"0\" "
                             "bgcolor=\"#eef3f8\"><tr><td><b>%2</b></td></tr></table>")
                  .arg(esc(title), esc(verdictSentence(s)));

  h += h2(QObject::tr("What was compared"), "compared");
  std::vector<QStringList> rows = {
      {QObject::tr("Rig (study)"), s.rig.isEmpty() ? QStringLiteral("—") : s.rig},
      {QObject::tr("Simulations"), s.simulations.isEmpty() ? QObject::tr("none") : s.simulations.join(QStringLiteral("; "))},
      {QObject::tr("Experiment"), s.measured ? s.experiment : QObject::tr("none: simulations only")}};
  if (s.measured) rows.push_back({QObject::tr("Trials (%1)").arg(s.trials.size()), s.trials.join(QStringLiteral("; "))});
  rows.push_back({QObject::tr("Comparison"), QObject::tr("%1, saved %2").arg(s.comparison, s.comparisonSaved)});
  rows.push_back({QObject::tr("Report"), QObject::tr("generated %1 by JointWear %2").arg(s.reportGenerated, d.engineVersion)});
  rows.push_back({QObject::tr("Project"), QDir::toNativeSeparators(QFileInfo(d.projectPath).absoluteFilePath())});
  if (!d.comparisonNotes.isEmpty()) rows.push_back({QObject::tr("Notes"), d.comparisonNotes});
  h += tableHtml({QObject::tr("Item"), QObject::tr("Value")}, rows, {}, {22, 78});

  h += h2(QObject::tr("Key figures"), "key-figures");
  if (!s.residuals.empty()) {
    std::vector<QStringList> r;
    for (const auto& x : s.residuals) r.push_back({x.simulation, num(x.rms_mps2, 4)});
    h += h3(s.measured ? QObject::tr("Residual RMS (measured − simulation)") : QObject::tr("Residual RMS (simulation − reference)"));
    h += tableHtml({QObject::tr("simulation"), QObject::tr("residual RMS [m/s²]")}, r, {}, {50, 50});
  }
  h += h3(QObject::tr("Table 7 highlights"));
  QStringList changes;
  for (const auto& c : s.changes) changes << QString(c.text).replace(QStringLiteral("->"), QStringLiteral("→"));
  h += changes.isEmpty() ? para(QObject::tr("No change row: it needs Schemes 2 and 3, or a measured and a simulated row of "
                                            "one scheme."))
                         : list(changes);
  if (s.loopClosure) {
    const auto& l = *s.loopClosure;
    h += h3(QObject::tr("Loop closure (scheme %1)").arg(l.schemeKey.isEmpty() ? QStringLiteral("?") : l.schemeKey));
    h += tableHtml({QObject::tr("residual, all samples"), QObject::tr("before"), QObject::tr("after")},
                   {{QObject::tr("RMS [m/s²]"), num(l.rmsBefore_mps2), num(l.rmsAfter_mps2)},
                    {QObject::tr("× noise floor (%1 m/s²)").arg(num(l.noiseFloor_mps2)), num(l.beforeOverNoise(), 3),
                     num(l.afterOverNoise(), 3)}},
                   {}, {50, 25, 25});
    QStringList effects;
    for (const auto& e : l.effects)
      effects << QObject::tr("%1%2, explains %3 of the excess residual")
                     .arg(e.id, e.variant.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(e.variant), percentText(e.explained_fraction));
    h += para(QObject::tr("Effects found: %1. Unexplained: %2.")
                  .arg(effects.isEmpty() ? QObject::tr("none") : effects.join(QStringLiteral("; ")),
                       l.unexplained.isEmpty() ? QObject::tr("nothing the analysis flagged") : l.unexplained.join(QStringLiteral("; "))));
  }
  if (!s.wear.empty()) {
    h += h3(QObject::tr("Wear depth, predicted against measured [µm]"));
    QStringList header{QString()};
    if (s.measured) header << QObject::tr("measured");
    for (const auto& w : s.wear) header << w.simulation;
    std::vector<QStringList> r;
    QStringList maxRow{QObject::tr("maximum")};
    if (s.measured) maxRow << um(s.measuredMax_m);
    for (const auto& w : s.wear) maxRow << um(w.max_m);
    r.push_back(maxRow);
    for (int q = 0; q < 4 && s.measured; ++q) {
      if (!std::isfinite(s.measuredQuadrantMax_m[q])) continue;  // the quadrants the rig measured
      QStringList row{QObject::tr("quadrant %1–%2°").arg(90 * q).arg(90 * (q + 1)), um(s.measuredQuadrantMax_m[q])};
      for (const auto& w : s.wear) row << um(w.quadrantMax_m[q]);
      r.push_back(row);
    }
    h += tableHtml(header, r);
  }
  out.push_back(html(h));
}

std::vector<Block> buildBlocks(const ReportData& d, const QString& title, const WearFigure& wear, const QStringList& wearNotes) {
  std::vector<Block> out;
  const ReportSummary summary = summarise(d);
  summaryPage(d, summary, title, out);
  Block pageBreak;
  pageBreak.kind = Block::Kind::PageBreak;
  out.push_back(pageBreak);

  int section = 0, figure = 0;
  auto sectionHeading = [&](const QString& text, const QString& anchor) {
    return heading(QStringLiteral("%1. %2").arg(++section).arg(text), 2, anchor);
  };
  auto chartBlock = [&](ChartSpec spec, const QString& caption) {
    Block c;
    c.kind = Block::Kind::Chart;
    c.chart = std::move(spec);
    c.caption = QObject::tr("Figure %1. %2").arg(++figure).arg(caption);
    return c;
  };

  // Acceleration overlays and residuals.
  out.push_back(sectionHeading(QObject::tr("Slider acceleration over one crank cycle"), QStringLiteral("acceleration")));
  {
    ChartSpec c;
    c.title = QObject::tr("Slider acceleration");
    c.yTitle = QObject::tr("acceleration [m/s²]");
    c.series = d.accel;
    c.band = true;
    out.push_back(chartBlock(c, QObject::tr("Slider acceleration along the guide against crank angle: the reference "
                                            "(dashed), the measured mean with the spread between trials, and the "
                                            "simulations (last recorded cycle).")));
  }
  if (!d.residuals.empty()) {
    ChartSpec c;
    c.title = QObject::tr("Residuals");
    c.yTitle = QObject::tr("residual [m/s²]");
    c.series = d.residuals;
    out.push_back(chartBlock(c, d.measured ? QObject::tr("Measured minus simulated acceleration, on the measured crank-angle grid.")
                                           : QObject::tr("Simulated minus reference acceleration.")));
    std::vector<QStringList> rows;
    for (const Series& r : d.residuals) rows.push_back({r.label, num(r.rms_mps2, 4)});
    out.push_back(html(tableHtml({QObject::tr("residual"), QObject::tr("RMS over the cycle [m/s²]")}, rows, {}, {50, 50})));
  }

  // Loop closure.
  if (!d.loopClosure.isEmpty()) {
    const QJsonObject& lc = d.loopClosure;
    out.push_back(sectionHeading(QObject::tr("Loop closure: residual before and after the fitted effects"),
                                 QStringLiteral("loop-closure")));
    if (!d.loopClosureCurves.empty())
      for (const ChartSpec& c : loopClosureCharts(d.loopClosureCurves))
        out.push_back(chartBlock(c, QObject::tr("Loop closure: %1.").arg(c.title)));
    const QJsonObject cyc = lc.value("cycle_averaged").toObject();
    std::vector<QStringList> rows = {
        {QObject::tr("RMS residual, all samples [m/s²]"), num(lc.value("rms_before_mps2").toDouble(NAN)),
         num(lc.value("rms_after_mps2").toDouble(NAN))}};
    if (!cyc.isEmpty()) {
      rows.push_back({QObject::tr("RMS residual, cycle-averaged [m/s²]"), num(cyc.value("rms_before_mps2").toDouble(NAN)),
                      num(cyc.value("rms_after_mps2").toDouble(NAN))});
      rows.push_back({QObject::tr("χ² (per crank-harmonic band)"), num(cyc.value("chi2_before").toDouble(NAN)),
                      num(cyc.value("chi2_after").toDouble(NAN))});
    }
    QString h = tableHtml({QObject::tr("quantity"), QObject::tr("before"), QObject::tr("after")}, rows);
    QStringList floors;
    if (lc.contains("noise_floor_mps2")) floors << QObject::tr("noise floor %1 m/s²").arg(num(lc.value("noise_floor_mps2").toDouble()));
    if (lc.contains("model_form_floor_mps2"))
      floors << QObject::tr("model-form floor %1 m/s²").arg(num(lc.value("model_form_floor_mps2").toDouble()));
    if (!floors.isEmpty()) h += para(floors.join(QStringLiteral("; ")));
    out.push_back(html(h));
    const QJsonArray effects = lc.value("effects").toArray();
    if (!effects.isEmpty()) {
      std::vector<QStringList> er;
      for (const QJsonValue& v : effects) {
        const QJsonObject e = v.toObject();
        er.push_back({e.value("id").toString(), e.value("variant").toString(),
                      num(100.0 * e.value("explained_fraction").toDouble(NAN), 3), num(e.value("delta_chi2").toDouble(NAN)),
                      num(e.value("delta_bic").toDouble(NAN)), num(e.value("p_value").toDouble(NAN), 3)});
      }
      out.push_back(heading(QObject::tr("Chosen effects"), 3));
      out.push_back(html(tableHtml({QObject::tr("effect"), QObject::tr("variant"), QObject::tr("explained [%]"),
                                    QObject::tr("Δχ²"), QObject::tr("ΔBIC"), QObject::tr("p")},
                                   er)));
    }
    const QJsonArray unexplained = lc.value("unexplained").toArray();
    if (!unexplained.isEmpty()) {
      QStringList u;
      for (const QJsonValue& v : unexplained) u << v.toObject().value("description").toString();
      out.push_back(heading(QObject::tr("Unexplained"), 3));
      out.push_back(html(list(u)));
    }
    const QJsonArray cands = lc.value("candidates").toArray();
    if (!cands.isEmpty()) {
      std::vector<QStringList> cr;
      for (const QJsonValue& v : cands) {
        const QJsonObject c = v.toObject();
        cr.push_back({c.value("id").toString(), c.value("variant").toString(), num(c.value("score").toDouble(NAN)),
                      num(c.value("delta_chi2").toDouble(NAN)), num(c.value("p_value").toDouble(NAN), 3),
                      c.value("significant").toBool() ? QObject::tr("yes") : QObject::tr("no")});
      }
      out.push_back(heading(QObject::tr("Candidates"), 3));
      out.push_back(html(tableHtml({QObject::tr("candidate"), QObject::tr("variant"), QObject::tr("score (ΔBIC)"),
                                    QObject::tr("Δχ²"), QObject::tr("p"), QObject::tr("significant")},
                                   cr)));
    }
  }

  // Wear: every simulation's shell on one scale, then the quadrant table.
  out.push_back(sectionHeading(QObject::tr("Wear: measured against predicted"), QStringLiteral("wear")));
  {
    std::vector<const SimulationPart*> withMaps;
    QStringList without;
    for (const auto& s : d.simulations) {
      if (s.socketMap >= 0)
        withMaps.push_back(&s);
      else
        without << QObject::tr("%1 \"%2\": no wear map.").arg(simLabel(s), s.info.name);
    }
    if (!without.isEmpty()) out.push_back(html(para(without.join(QLatin1Char(' ')))));
    if (!wear.image.isNull()) {
      Block b;
      b.kind = Block::Kind::Image;
      b.image = wear.image;
      b.caption = QObject::tr("Figure %1. Wear depth of the socket shell, one row per simulation, all on one colour scale "
                              "(0–%2 µm): the shell seen towards its deepest wear, and the unwrapped map (azimuth about "
                              "the socket x axis against the polar angle from +x) with each quadrant's predicted "
                              "maximum%3.")
                      .arg(++figure)
                      .arg(um(wear.scaleMax_m), d.measured ? QObject::tr(" and the rig's measured one") : QString());
      out.push_back(b);
    }
    if (!wearNotes.isEmpty()) out.push_back(html(list(wearNotes)));
    QStringList header{QObject::tr("quadrant [deg]")};
    if (d.measured) header << QObject::tr("measured [µm]");
    for (const auto* s : withMaps) header << QObject::tr("%1 [µm]").arg(simLabel(*s));
    if (d.measured)
      for (const auto* s : withMaps) header << QObject::tr("%1 / measured").arg(simLabel(*s));
    std::vector<QStringList> qrows;
    for (int q = 0; q < 4; ++q) {
      QStringList r{QStringLiteral("%1–%2").arg(90 * q).arg(90 * (q + 1))};
      if (d.measured) r << um(d.measured->quadrantMax_m[q]);
      for (const auto* s : withMaps) r << um(s->quadrantMax_m[q]);
      if (d.measured)
        for (const auto* s : withMaps) r << num(s->quadrantMax_m[q] / d.measured->quadrantMax_m[q], 3);
      qrows.push_back(r);
    }
    if (!withMaps.empty() || (d.measured && !d.measured->wear.empty())) {
      out.push_back(heading(QObject::tr("Maximum wear depth per quadrant"), 3));
      out.push_back(html(para(QObject::tr("Quadrants around the shell's x axis, azimuth from +y towards +z.")) +
                         tableHtml(header, qrows)));
    }
  }

  // Statistics.
  out.push_back(sectionHeading(QObject::tr("Acceleration statistics (Table 7)"), QStringLiteral("table-7")));
  {
    std::vector<bool> bold;
    const auto rows = statisticsRows(d, &bold);
    out.push_back(html(
        para((d.rowsFromDatabase ? QObject::tr("As stored with the comparison.")
                                 : QObject::tr("Computed from the stored curves (the comparison stored none).")) +
             QObject::tr(" Change rows: 100 (to − from) / |from|; the coating's effect from Scheme 2 (uncoated) to "
                         "Scheme 3 (coated), as in the paper; measured against simulated of the same scheme.") +
             (d.referenceRig ? QObject::tr(" The paper's figure: the coating cut the measured MSD by 57.89 %.")
                             : QString())) +
        tableHtml({QObject::tr("scheme"), QObject::tr("source"), QObject::tr("max [m/s²]"), QObject::tr("min [m/s²]"),
                   QObject::tr("mean |a| [m/s²]"), QObject::tr("RMS [m/s²]"), QObject::tr("MSD from ideal [m²/s⁴]")},
                  rows, bold)));
  }

  // Parameters: only what differs between the simulations (the full lists are in the appendix).
  std::vector<const SimulationPart*> sims;
  for (const auto& s : d.simulations) sims.push_back(&s);
  out.push_back(sectionHeading(QObject::tr("Parameters that differ between the simulations"), QStringLiteral("parameters")));
  if (sims.size() < 2)
    out.push_back(html(para(QObject::tr("Fewer than two simulations: nothing to set apart. The appendix lists every parameter."))));
  else if (parameterTable([&] {
             std::vector<std::vector<Parameter>> l;
             for (const auto* s : sims) l.push_back(s->parameters);
             return l;
           }(), true).empty())
    out.push_back(html(para(QObject::tr("The simulations ran the same parameters. The appendix lists them."))));
  else
    out.push_back(html(para(QObject::tr("The scheme-resolved study parameters whose values differ between the "
                                        "simulations, as stored with each run; every parameter is in the appendix. "
                                        "Units follow the parameter names; \"1\" is dimensionless.")) +
                       parameterTableHtml(sims, true)));

  // Provenance: what ran and what was measured.
  out.push_back(sectionHeading(QObject::tr("Simulations: engine and solver settings"), QStringLiteral("simulations")));
  if (d.simulations.empty()) {
    out.push_back(html(para(QObject::tr("The comparison holds no simulation."))));
  } else {
    std::vector<QStringList> rows;
    for (const auto& s : d.simulations)
      rows.push_back({QString::number(s.info.id), s.info.name, s.info.scheme_key, s.info.status, s.info.engine_version,
                      num(s.info.wall_time_s, 4), solverSummary(s)});
    out.push_back(html(tableHtml({QObject::tr("id"), QObject::tr("name"), QObject::tr("scheme"), QObject::tr("status"),
                                  QObject::tr("engine version"), QObject::tr("wall time [s]"), QObject::tr("solver settings")},
                                 rows)));
  }
  out.push_back(sectionHeading(QObject::tr("Measured data"), QStringLiteral("measured")));
  if (!d.measured) {
    out.push_back(html(para(QObject::tr("The comparison has no experiment."))));
  } else {
    const auto& m = *d.measured;
    out.push_back(html(tableHtml({QObject::tr("Item"), QObject::tr("Value")},
                                 {{QObject::tr("Experiment"), QStringLiteral("%1 \"%2\"").arg(m.info.id).arg(m.info.name)},
                                  {QObject::tr("Rig"), m.info.rig},
                                  {QObject::tr("Scheme"), m.info.scheme},
                                  {QObject::tr("Date"), m.info.date},
                                  {QObject::tr("Operator"), m.info.operator_name},
                                  {QObject::tr("Notes"), m.info.notes}})));
    std::vector<QStringList> trows;
    for (const auto& t : m.trials) trows.push_back({QString::number(t.number), t.source_file, t.angle_source});
    out.push_back(heading(QObject::tr("Trials"), 3));
    out.push_back(html(tableHtml({QObject::tr("trial"), QObject::tr("file"), QObject::tr("crank angle from")}, trows)));
    out.push_back(heading(QObject::tr("Trimming and averaging"), 3));
    out.push_back(html(list(m.processing)));
    if (!m.wear.empty()) {
      std::vector<QStringList> wrows;
      for (const auto& w : m.wear) wrows.push_back({w.kind, w.source_file, um(w.max_depth_m)});
      out.push_back(heading(QObject::tr("Wear measurements"), 3));
      out.push_back(html(tableHtml({QObject::tr("kind"), QObject::tr("file"), QObject::tr("max depth [µm]")}, wrows)));
    }
  }
  if (!d.notes.isEmpty()) {
    out.push_back(heading(QObject::tr("Remarks"), 3));
    out.push_back(html(list(d.notes)));
  }

  // Appendix: each study's full parameter list (one column per simulation of it).
  out.push_back(pageBreak);
  out.push_back(heading(QObject::tr("Appendix A. Study parameters"), 2, QStringLiteral("appendix-parameters")));
  if (d.simulations.empty()) {
    out.push_back(html(para(QObject::tr("The comparison holds no simulation."))));
  } else {
    out.push_back(html(para(QObject::tr("The scheme-resolved study each simulation ran, as stored with it. Units follow "
                                        "the parameter names; \"1\" is dimensionless. Rows in bold differ between "
                                        "the simulations of a study."))));
    std::vector<std::pair<qint64, std::vector<const SimulationPart*>>> byStudy;  // in order of first appearance
    for (const auto& s : d.simulations) {
      auto it = std::find_if(byStudy.begin(), byStudy.end(), [&](const auto& e) { return s.info.study_id > 0 && e.first == s.info.study_id; });
      if (it == byStudy.end()) {
        byStudy.push_back({s.info.study_id, {}});
        it = byStudy.end() - 1;
      }
      it->second.push_back(&s);
    }
    for (const auto& [studyId, members] : byStudy) {
      const QString name = members.front()->studyName;
      out.push_back(heading(studyId > 0 ? QObject::tr("Study %1 \"%2\"").arg(studyId).arg(name)
                                        : QObject::tr("The study of %1 \"%2\"").arg(simLabel(*members.front()), name),
                            3));
      out.push_back(html(parameterTableHtml(members, false)));
    }
  }

  // A heading and the text after it become one block: a long table never leaves its heading behind.
  std::vector<Block> merged;
  for (Block& b : out) {
    if (b.kind == Block::Kind::Html && !merged.empty() && merged.back().keepWithNext &&
        merged.back().kind == Block::Kind::Html) {
      merged.back().html += b.html;
      merged.back().keepWithNext = b.keepWithNext;
      continue;
    }
    merged.push_back(std::move(b));
  }
  return merged;
}

// Every simulation's socket map, shell view and unwrapped map side by side, on the largest depth among them.
WearFigure renderWearFigure(const ReportData& d, QStringList* notes) {
  std::vector<const SimulationPart*> sims;
  double top = 0.0;
  for (const auto& s : d.simulations)
    if (s.socketMap >= 0) {
      sims.push_back(&s);
      if (std::isfinite(s.maxDepth_m)) top = std::max(top, s.maxDepth_m);
    }
  WearFigure f;
  if (sims.empty()) return f;
  f.scaleMax_m = top > 0 ? top : NAN;  // no wear anywhere: each image picks its own bar
  WearImageOptions o;
  o.scaleMax_m = f.scaleMax_m;
  if (d.measured) o.measuredQuadrantMax_m = d.measured->quadrantMax_m;
  constexpr int kShellW = 700, kMapW = 1100, kRowH = 560;
  QImage img(kShellW + kMapW, kRowH * static_cast<int>(sims.size()), QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  bool any = false;
  for (size_t i = 0; i < sims.size(); ++i) {
    const SimulationPart& s = *sims[i];
    const results::WearMap& map = s.wearMaps[static_cast<size_t>(s.socketMap)];
    o.title = QObject::tr("Scheme %1 (sim %2)").arg(s.info.scheme_key).arg(s.info.id);
    const QImage shell = renderShellView(map, o, kShellW, kRowH), flat = renderUnwrappedMap(map, o, kMapW, kRowH);
    if (shell.isNull() || flat.isNull()) {
      *notes << QObject::tr("%1: the wear map could not be drawn (grid %2 x %3).").arg(simLabel(s)).arg(map.rows).arg(map.columns);
      continue;
    }
    p.drawImage(QPoint(0, kRowH * static_cast<int>(i)), shell);
    p.drawImage(QPoint(kShellW, kRowH * static_cast<int>(i)), flat);
    any = true;
  }
  p.end();
  if (any) f.image = img;
  return f;
}

// ---------------------------------------------------------------- PDF

const char* kDocumentCss =
    "h1 { font-size: 16pt; color: #1a3a5c; } h2 { font-size: 12pt; color: #1a3a5c; margin-top: 10px; }"
    " h3 { font-size: 10pt; } th { background-color: #e4e9f0; text-align: left; } td, th { font-size: 8pt; }"
    " p, li { font-size: 9pt; } .caption { font-size: 8pt; font-style: italic; }";

QByteArray renderPdf(const std::vector<Block>& blocks, const QString& title, PageSize size, int* pages) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QPdfWriter writer(&buffer);
  writer.setResolution(300);
  writer.setPageSize(QPageSize(size == PageSize::Letter ? QPageSize::Letter : QPageSize::A4));
  writer.setPageMargins(QMarginsF(18, 16, 18, 16), QPageLayout::Millimeter);
  writer.setTitle(title);
  writer.setCreator(QStringLiteral("JointWear"));
  const double W = writer.width(), H = writer.height();
  const double footerH = 0.04 * H, bodyH = H - footerH, gap = 0.012 * H;
  QFont base(QStringLiteral("DejaVu Sans"), 9);

  auto makeDoc = [&](const QString& h) {
    auto doc = std::make_unique<QTextDocument>();
    doc->documentLayout()->setPaintDevice(&writer);
    doc->setDefaultFont(base);
    doc->setDefaultStyleSheet(QString::fromLatin1(kDocumentCss));
    doc->setDocumentMargin(0);
    doc->setHtml(h);
    doc->setTextWidth(W);
    return doc;
  };

  // Pass 1: place every block (or slice of a long text block) on a page.
  struct Placed {
    size_t block;
    int page;
    double y, h;
    int slice = -1;  // >= 0: a page-sized slice of a long text block
  };
  std::vector<std::unique_ptr<QTextDocument>> docs(blocks.size()), captions(blocks.size());
  std::vector<double> heights(blocks.size(), 0.0);
  for (size_t i = 0; i < blocks.size(); ++i) {
    const Block& b = blocks[i];
    if (b.kind == Block::Kind::Html) {
      docs[i] = makeDoc(b.html);
      heights[i] = docs[i]->size().height();
    } else if (b.kind == Block::Kind::Chart || b.kind == Block::Kind::Image) {
      captions[i] = makeDoc(QStringLiteral("<p class=\"caption\"><i>%1</i></p>").arg(esc(b.caption)));
      const double aspect = b.kind == Block::Kind::Chart ? kChartHeight / kChartWidth
                                                         : double(b.image.height()) / std::max(1, b.image.width());
      heights[i] = W * aspect + captions[i]->size().height();
    }
  }
  std::vector<Placed> placed;
  int page = 0;
  double y = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const Block& b = blocks[i];
    if (b.kind == Block::Kind::PageBreak) {
      if (y > 0) ++page, y = 0;
      continue;
    }
    double need = heights[i];
    if (b.keepWithNext && i + 1 < blocks.size() && blocks[i + 1].kind != Block::Kind::PageBreak)
      need += gap + std::min(heights[i + 1], bodyH / 3);
    if (y > 0 && y + need > bodyH) ++page, y = 0;
    if (heights[i] <= bodyH - y) {
      placed.push_back({i, page, y, heights[i]});
      y += heights[i] + gap;
      continue;
    }
    // A text block longer than what is left of the page: from a new page, in page-sized
    // slices of its own layout (QTextDocument keeps lines and table rows whole).
    if (y > 0) ++page, y = 0;
    docs[i]->setPageSize(QSizeF(W, bodyH));
    const int n = docs[i]->pageCount();
    for (int k = 0; k < n; ++k) {
      placed.push_back({i, page, 0, bodyH, k});
      if (k + 1 < n) ++page;
    }
    const QRectF last = docs[i]->documentLayout()->blockBoundingRect(docs[i]->lastBlock());
    y = last.bottom() - (n - 1) * bodyH + gap;
    if (!(y > 0 && y < bodyH)) y = bodyH;
  }
  const int pageCount = page + 1;

  // Pass 2: paint.
  QPainter p(&writer);
  QFont footerFont(QStringLiteral("DejaVu Sans"), 7);
  int current = 0;
  auto footer = [&](int pg) {
    p.save();
    p.setFont(footerFont);
    p.setPen(QColor(0x60, 0x60, 0x60));
    p.drawLine(QPointF(0, bodyH + footerH * 0.3), QPointF(W, bodyH + footerH * 0.3));
    p.drawText(QRectF(0, bodyH + footerH * 0.35, W, footerH * 0.65), Qt::AlignLeft | Qt::AlignVCenter, title);
    p.drawText(QRectF(0, bodyH + footerH * 0.35, W, footerH * 0.65), Qt::AlignRight | Qt::AlignVCenter,
               QObject::tr("page %1 of %2").arg(pg + 1).arg(pageCount));
    p.restore();
  };
  for (const Placed& pl : placed) {
    while (current < pl.page) {
      footer(current);
      writer.newPage();
      ++current;
    }
    const Block& b = blocks[pl.block];
    if (b.kind == Block::Kind::Html) {
      p.save();
      if (pl.slice >= 0) {
        p.translate(0, pl.y - pl.slice * bodyH);
        docs[pl.block]->drawContents(&p, QRectF(0, pl.slice * bodyH, W, bodyH));
      } else {
        p.translate(0, pl.y);
        docs[pl.block]->drawContents(&p);
      }
      p.restore();
    } else {
      const double capH = captions[pl.block]->size().height();
      const QRectF target(0, pl.y, W, pl.h - capH);
      if (b.kind == Block::Kind::Chart)
        drawChart(b.chart, p, target);
      else
        p.drawImage(target, b.image);
      p.save();
      p.translate(0, pl.y + pl.h - capH);
      captions[pl.block]->drawContents(&p);
      p.restore();
    }
  }
  while (current < pageCount) {
    footer(current);
    if (current + 1 < pageCount) writer.newPage();
    ++current;
  }
  p.end();
  if (pages) *pages = pageCount;
  return bytes;
}

// ---------------------------------------------------------------- HTML

QByteArray renderHtml(const std::vector<Block>& blocks, const QString& title) {
  QString h = QStringLiteral(
                  "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>%1</title>\n<style>\n"
                  "body { font-family: 'DejaVu Sans', sans-serif; max-width: 60em; margin: 2em auto; color: #222; }\n"
                  "h1, h2 { color: #1a3a5c; } table { border-collapse: collapse; margin: 0.5em 0; }\n"
                  "th { background: #e4e9f0; text-align: left; } td, th { border: 1px solid #999; padding: 2px 6px; "
                  "font-size: 0.85em; }\n figure { margin: 1em 0; } figure img { width: 100%; } figcaption { "
                  "font-style: italic; font-size: 0.85em; }\n</style></head><body>\n")
                  .arg(esc(title));
  for (const Block& b : blocks) {
    switch (b.kind) {
      case Block::Kind::Html:
        h += b.html + QLatin1Char('\n');
        break;
      case Block::Kind::Chart:
        h += QStringLiteral("<figure><img alt=\"%1\" src=\"data:image/svg+xml;base64,%2\"><figcaption>%3</figcaption></figure>\n")
                 .arg(esc(b.chart.title), QString::fromLatin1(chartSvg(b.chart).toBase64()), esc(b.caption));
        break;
      case Block::Kind::Image: {
        QByteArray png;
        QBuffer buf(&png);
        buf.open(QIODevice::WriteOnly);
        b.image.save(&buf, "PNG");
        h += QStringLiteral("<figure><img alt=\"wear map\" src=\"data:image/png;base64,%1\"><figcaption>%2</figcaption></figure>\n")
                 .arg(QString::fromLatin1(png.toBase64()), esc(b.caption));
        break;
      }
      case Block::Kind::PageBreak:  // where the PDF starts a new page: printing the HTML does too
        h += QStringLiteral("<div style=\"break-after: page\"></div>\n");
        break;
    }
  }
  h += QStringLiteral("</body></html>\n");
  return h.toUtf8();
}

// ---------------------------------------------------------------- CSV

QString csvField(const QString& s) {
  if (s.contains(QLatin1Char(',')) || s.contains(QLatin1Char('"')) || s.contains(QLatin1Char('\n')))
    return QLatin1Char('"') + QString(s).replace(QLatin1Char('"'), QStringLiteral("\"\"")) + QLatin1Char('"');
  return s;
}
// Shortest text that reads back as the same double.
QString csvNum(double v) { return std::isfinite(v) ? QString::number(v, 'g', QLocale::FloatingPointShortest) : QString(); }
QString csvLine(const QStringList& fields) {
  QStringList f;
  for (const QString& s : fields) f << csvField(s);
  return f.join(QLatin1Char(',')) + QLatin1Char('\n');
}

std::map<QString, QByteArray> buildCsv(const ReportData& d) {
  std::map<QString, QByteArray> files;
  auto statsFields = [](const signal::CurveStatistics& s) {
    return QStringList{csvNum(s.max_mps2), csvNum(s.min_mps2), csvNum(s.mean_abs_mps2), csvNum(s.rms_mps2),
                       csvNum(s.msd_from_ideal_m2ps4)};
  };
  {
    QString c = csvLine({"scheme", "source", "max[m/s^2]", "min[m/s^2]", "mean_abs[m/s^2]", "rms[m/s^2]",
                         "msd_from_ideal[m^2/s^4]"});
    for (const auto& r : d.rows) c += csvLine(QStringList{r.scheme, r.source} + statsFields(r.stats));
    files["statistics.csv"] = c.toUtf8();
    QString ch = csvLine({"change", "from_scheme", "from_source", "to_scheme", "to_source", "max_change[%]",
                          "min_change[%]", "mean_abs_change[%]", "rms_change[%]", "msd_from_ideal_change[%]",
                          "paper_msd_from_ideal_change[%]"});
    for (const auto& c : d.changes)
      ch += csvLine(QStringList{QString::fromStdString(c.label), d.rows[c.from].scheme, d.rows[c.from].source,
                                d.rows[c.to].scheme, d.rows[c.to].source} +
                    statsFields(c.percent) + QStringList{csvNum(c.paper_msd_percent)});
    files["statistics_changes.csv"] = ch.toUtf8();
  }
  {
    QString c = csvLine({"simulation_id", "name", "scheme", "status", "engine_version", "wall_time[s]", "solver_settings_json"});
    for (const auto& s : d.simulations)
      c += csvLine({QString::number(s.info.id), s.info.name, s.info.scheme_key, s.info.status, s.info.engine_version,
                    csvNum(s.info.wall_time_s), QString::fromUtf8(s.info.solver_settings_json)});
    files["simulations.csv"] = c.toUtf8();
    QString p = csvLine({"simulation_id", "parameter", "unit", "value"});
    for (const auto& s : d.simulations)
      for (const auto& par : s.parameters) p += csvLine({QString::number(s.info.id), par.path, par.unit, par.value});
    files["parameters.csv"] = p.toUtf8();
  }
  if (d.measured) {
    QString t = csvLine({"experiment_id", "trial", "source_file", "angle_source"});
    for (const auto& tr : d.measured->trials)
      t += csvLine({QString::number(d.measured->info.id), QString::number(tr.number), tr.source_file, tr.angle_source});
    files["trials.csv"] = t.toUtf8();
  }
  for (const Series& s : d.accel) {
    const bool spread = s.spread_mps2.size() == s.accel_mps2.size() && !s.spread_mps2.empty();
    QString c = csvLine(spread ? QStringList{"crank_angle[deg]", "accel_x[m/s^2]", "spread[m/s^2]"}
                               : QStringList{"crank_angle[deg]", "accel_x[m/s^2]"});
    for (size_t k = 0; k < s.angle_deg.size(); ++k)
      c += spread ? csvLine({csvNum(s.angle_deg[k]), csvNum(s.accel_mps2[k]), csvNum(s.spread_mps2[k])})
                  : csvLine({csvNum(s.angle_deg[k]), csvNum(s.accel_mps2[k])});
    const QString name = s.kind == QLatin1String("ideal") && s.id == 0
                             ? QStringLiteral("accel_ideal_closed_form.csv")
                             : QStringLiteral("accel_%1_%2.csv").arg(s.kind).arg(s.id);
    files[name] = c.toUtf8();
  }
  for (const Series& s : d.residuals) {
    QString c = csvLine({"crank_angle[deg]", "residual[m/s^2]"});
    for (size_t k = 0; k < s.angle_deg.size(); ++k) c += csvLine({csvNum(s.angle_deg[k]), csvNum(s.accel_mps2[k])});
    files[QStringLiteral("residual_simulation_%1.csv").arg(s.id)] = c.toUtf8();
  }
  {
    QStringList header{"quadrant", "from[deg]", "to[deg]"};
    if (d.measured) header << "measured_max_depth[m]";
    for (const auto& s : d.simulations)
      if (!s.wearMaps.empty()) header << QStringLiteral("simulation_%1_max_depth[m]").arg(s.info.id);
    QString c = csvLine(header);
    for (int q = 0; q < 4; ++q) {
      QStringList r{QString::number(q), QString::number(90 * q), QString::number(90 * (q + 1))};
      if (d.measured) r << csvNum(d.measured->quadrantMax_m[q]);
      for (const auto& s : d.simulations)
        if (!s.wearMaps.empty()) r << csvNum(s.quadrantMax_m[q]);
      c += csvLine(r);
    }
    files["wear_quadrants.csv"] = c.toUtf8();
  }
  for (const auto& s : d.simulations)
    for (size_t i = 0; i < s.wearMaps.size(); ++i) {
      const auto& m = s.wearMaps[i];
      QString c = csvLine({"polar[deg]", "azimuth[deg]", "depth[m]"});
      for (int r = 0; r < m.rows; ++r)
        for (int col = 0; col < m.columns; ++col)
          c += csvLine({csvNum(180.0 * r / std::max(1, m.rows - 1)), csvNum(360.0 * col / m.columns),
                        csvNum(m.depth_m[static_cast<size_t>(r) * m.columns + col])});
      files[QStringLiteral("wear_map_simulation_%1_%2.csv").arg(s.info.id).arg(i)] = c.toUtf8();
    }
  if (!d.loopClosure.isEmpty()) {
    const QJsonObject& lc = d.loopClosure;
    const QJsonObject cyc = lc.value("cycle_averaged").toObject();
    QString c = csvLine({"quantity", "before", "after", "unit"});
    c += csvLine({"rms_residual_all_samples", csvNum(lc.value("rms_before_mps2").toDouble(NAN)),
                  csvNum(lc.value("rms_after_mps2").toDouble(NAN)), "m/s^2"});
    if (!cyc.isEmpty()) {
      c += csvLine({"rms_residual_cycle_averaged", csvNum(cyc.value("rms_before_mps2").toDouble(NAN)),
                    csvNum(cyc.value("rms_after_mps2").toDouble(NAN)), "m/s^2"});
      c += csvLine({"chi2", csvNum(cyc.value("chi2_before").toDouble(NAN)), csvNum(cyc.value("chi2_after").toDouble(NAN)), "1"});
    }
    files["loop_closure.csv"] = c.toUtf8();
    QString e = csvLine({"effect", "variant", "explained_fraction[1]", "delta_chi2[1]", "delta_bic[1]", "p_value[1]"});
    for (const QJsonValue& v : lc.value("effects").toArray()) {
      const QJsonObject o = v.toObject();
      e += csvLine({o.value("id").toString(), o.value("variant").toString(), csvNum(o.value("explained_fraction").toDouble(NAN)),
                    csvNum(o.value("delta_chi2").toDouble(NAN)), csvNum(o.value("delta_bic").toDouble(NAN)),
                    csvNum(o.value("p_value").toDouble(NAN))});
    }
    files["loop_closure_effects.csv"] = e.toUtf8();
    QString k = csvLine({"candidate", "variant", "score[1]", "delta_chi2[1]", "p_value[1]", "significant"});
    for (const QJsonValue& v : lc.value("candidates").toArray()) {
      const QJsonObject o = v.toObject();
      k += csvLine({o.value("id").toString(), o.value("variant").toString(), csvNum(o.value("score").toDouble(NAN)),
                    csvNum(o.value("delta_chi2").toDouble(NAN)), csvNum(o.value("p_value").toDouble(NAN)),
                    o.value("significant").toBool() ? "true" : "false"});
    }
    files["loop_closure_candidates.csv"] = k.toUtf8();
  }
  return files;
}

// ---------------------------------------------------------------- writing

// All outputs opened first, committed last: any failure before the commit leaves nothing.
class AtomicOutputs {
 public:
  bool add(const QString& path, const QByteArray& bytes, QString* error) {
    auto f = std::make_unique<QSaveFile>(path);
    if (!f->open(QIODevice::WriteOnly)) {
      *error = QObject::tr("Cannot write %1: %2").arg(QDir::toNativeSeparators(path), f->errorString());
      return false;
    }
    if (f->write(bytes) != bytes.size()) {
      *error = QObject::tr("Cannot write %1: %2").arg(QDir::toNativeSeparators(path), f->errorString());
      f->cancelWriting();
      return false;
    }
    files_.push_back(std::move(f));
    return true;
  }
  bool commit(QStringList* written, QString* error) {
    for (auto& f : files_) {
      const QString name = f->fileName();
      if (!f->commit()) {
        *error = QObject::tr("Cannot write %1: %2").arg(QDir::toNativeSeparators(name), f->errorString());
        for (const QString& w : *written) QFile::remove(w);  // all or nothing
        written->clear();
        cancel();
        return false;
      }
      *written << name;
    }
    files_.clear();
    return true;
  }
  void cancel() {
    for (auto& f : files_) f->cancelWriting();
    files_.clear();  // QSaveFile's destructor discards uncommitted writes
  }

 private:
  std::vector<std::unique_ptr<QSaveFile>> files_;
};

}  // namespace

ReportOutcome exportReport(db::Project& project, qint64 comparisonId, const ReportOptions& opt) {
  ReportOutcome out;
  auto step = [&](double f, const QString& status) {
    if (opt.progress && !opt.progress(f, status)) {
      out.cancelled = true;
      out.error = QObject::tr("Report export cancelled: nothing written.");
      return false;
    }
    return true;
  };
  if (opt.pdfPath.isEmpty() && opt.htmlPath.isEmpty() && opt.csvDir.isEmpty()) {
    out.error = QObject::tr("Nothing to export: give a PDF, HTML or CSV destination.");
    return out;
  }
  try {
    if (!step(0.0, QObject::tr("reading the comparison"))) return out;
    const ReportData data = gatherReport(project, comparisonId);
    const QString title = opt.title.isEmpty() ? QObject::tr("JointWear report: %1").arg(data.comparisonName) : opt.title;

    if (!step(0.2, QObject::tr("drawing the wear maps"))) return out;
    QStringList wearNotes;
    WearFigure wear;
    const bool anyMap = std::any_of(data.simulations.begin(), data.simulations.end(),
                                    [](const SimulationPart& s) { return s.socketMap >= 0; });
    if (anyMap && !opt.renderWearMaps)
      wearNotes << QObject::tr("Wear map images not requested: the quadrant table and the CSV hold the depths.");
    else if (anyMap)
      wear = renderWearFigure(data, &wearNotes);
    out.notes = data.notes + wearNotes;

    const std::vector<Block> blocks = buildBlocks(data, title, wear, wearNotes);
    AtomicOutputs outputs;
    QByteArray pdf, html;
    if (!opt.pdfPath.isEmpty()) {
      if (!step(0.4, QObject::tr("writing the PDF"))) return out;
      pdf = renderPdf(blocks, title, opt.pageSize, &out.pdfPages);
      if (!outputs.add(opt.pdfPath, pdf, &out.error)) return out;
    }
    if (!opt.htmlPath.isEmpty()) {
      if (!step(0.7, QObject::tr("writing the HTML"))) return out;
      html = renderHtml(blocks, title);
      if (!outputs.add(opt.htmlPath, html, &out.error)) return out;
    }
    bool createdDir = false;
    if (!opt.csvDir.isEmpty()) {
      if (!step(0.85, QObject::tr("writing the CSV files"))) return out;
      QDir dir(opt.csvDir);
      if (!dir.exists()) {
        if (!QDir().mkpath(opt.csvDir)) {
          out.error = QObject::tr("Cannot create the CSV folder %1").arg(QDir::toNativeSeparators(opt.csvDir));
          return out;
        }
        createdDir = true;
      }
      for (const auto& [name, bytes] : buildCsv(data))
        if (!outputs.add(dir.filePath(name), bytes, &out.error)) {
          outputs.cancel();
          if (createdDir) QDir().rmdir(opt.csvDir);
          return out;
        }
    }
    if (!step(0.95, QObject::tr("committing"))) {
      outputs.cancel();
      if (createdDir) QDir().rmdir(opt.csvDir);
      return out;
    }
    if (!outputs.commit(&out.written, &out.error)) {
      if (createdDir) QDir().rmdir(opt.csvDir);
      return out;
    }
    if (opt.storeInProject) {
      const bool asPdf = !pdf.isEmpty();
      if (asPdf || !html.isEmpty())
        out.reportId = db::addReport(project, title, comparisonId, asPdf ? QStringLiteral("pdf") : QStringLiteral("html"),
                                     asPdf ? pdf : html);
    }
    step(1.0, QObject::tr("done"));
    out.cancelled = false;
    out.error.clear();
    out.ok = true;
    return out;
  } catch (const std::exception& e) {
    out.error = QObject::tr("Cannot export the report: %1").arg(QString::fromStdString(e.what()));
    return out;
  }
}

}  // namespace jw::report
