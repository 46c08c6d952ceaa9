#include "ui/report/wear_render.h"

#include <QFont>
#include <QFontMetrics>
#include <QObject>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ui/report/wear_colours.h"
#include "ui/report/wear_map_geometry.h"
#include "ui/report/wear_scale.h"

namespace jw::report {

namespace {

constexpr int kQuadrants = 4;
const QColor kInk(25, 25, 25);

// One text size for the whole image, from its size (legible in the panel and in a report).
int fontPx(int width, int height) {
  return std::clamp(static_cast<int>(std::lround(std::min(width / 50.0, height / 20.0))), 9, 24);
}

QFont fontOf(int px, bool bold = false) {
  QFont f;
  f.setPixelSize(std::max(6, px));
  f.setBold(bold);
  return f;
}

// The colour scale of one image: the bar's scale and the depth at its top (metres).
struct Scale {
  WearScale bar;
  double top_m = 1e-6;
  QRgb colour(double depth_m) const { return viridisRgb(depth_m / top_m); }
};

Scale scaleFor(const results::WearMap& map, const WearImageOptions& o) {
  const double top = std::isfinite(o.scaleMax_m) && o.scaleMax_m > 0 ? o.scaleMax_m : maxDepth_m(map);
  Scale s;
  s.bar = wearScale(0.0, top);
  s.top_m = s.bar.hi * s.bar.metresPerUnit;  // the bar's top: colours and labels agree
  return s;
}

QString depthText(double depth_m, const WearScale& s) {
  return QStringLiteral("%1 %2").arg(QString::number(depth_m / s.metresPerUnit, 'g', 3), s.unit);
}

QString quadrantName(int q) { return QStringLiteral("%1–%2°").arg(90 * q).arg(90 * (q + 1)); }

// The bar: viridis from 0 (bottom) to the top, the scale's ticks and labels, its title turned up the right side.
void drawColourBar(QPainter& p, const QRect& area, const Scale& s, int f) {
  const QRect bar(area.left(), area.top(), std::max(6, f), area.height());
  for (int y = 0; y < bar.height(); ++y) {
    const double frac = 1.0 - (y + 0.5) / bar.height();
    p.setPen(QColor::fromRgb(viridisRgb(frac)));
    p.drawLine(bar.left(), bar.top() + y, bar.right(), bar.top() + y);
  }
  p.setPen(QPen(kInk, 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(bar);
  p.setFont(fontOf(f));
  const QFontMetrics fm(p.font());
  int widest = 0;
  const double span = s.bar.hi - s.bar.lo;
  for (size_t i = 0; i < s.bar.ticks.size(); ++i) {
    const double y = bar.bottom() - (s.bar.ticks[i] - s.bar.lo) / span * bar.height();
    p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + f * 0.4, y));
    const QString label = i < static_cast<size_t>(s.bar.labels.size()) ? s.bar.labels[int(i)] : QString();
    p.drawText(QPointF(bar.right() + f * 0.6, y + fm.ascent() * 0.4), label);
    widest = std::max(widest, fm.horizontalAdvance(label));
  }
  p.save();
  p.translate(bar.right() + f * 0.9 + widest + fm.ascent(), area.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-area.height() / 2.0, -fm.ascent(), area.height(), fm.height() * 1.2), Qt::AlignHCenter | Qt::AlignTop,
             s.bar.title);
  p.restore();
}

// A width x height white image, or a note where the map has no grid.
QImage blankImage(int width, int height) {
  QImage img(std::max(1, width), std::max(1, height), QImage::Format_RGB32);
  img.fill(Qt::white);
  return img;
}

QImage noGridImage(const results::WearMap& map, const WearImageOptions& o, int width, int height) {
  QImage img = blankImage(width, height);
  QPainter p(&img);
  p.setPen(kInk);
  p.setFont(fontOf(fontPx(width, height)));
  p.drawText(img.rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
             QObject::tr("%1\nwear map %2 has no valid grid").arg(o.title, QString::fromStdString(map.name)));
  return img;
}

// Text on a pale box beside a marker at `marker` (right of it, or left where the right has no room),
// readable on any colour of the map.
void drawTag(QPainter& p, const QPointF& marker, double gap, const QString& text, const QRect& keepInside) {
  const QFontMetrics fm(p.font());
  const double w = fm.horizontalAdvance(text) + 6.0, h = fm.height();
  QRectF box(marker.x() + gap, marker.y() - h / 2.0, w, h);
  if (box.right() > keepInside.right()) box.moveRight(marker.x() - gap);
  if (box.left() < keepInside.left()) box.moveLeft(keepInside.left());
  if (box.top() < keepInside.top()) box.moveTop(keepInside.top());
  if (box.bottom() > keepInside.bottom()) box.moveBottom(keepInside.bottom());
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 255, 200));
  p.drawRoundedRect(box, 3, 3);
  p.setPen(kInk);
  p.drawText(box, Qt::AlignCenter, text);
}

void drawRing(QPainter& p, const QPointF& c, double r) {
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(QColor(0, 0, 0, 200), 3.5));
  p.drawEllipse(c, r, r);
  p.setPen(QPen(Qt::white, 1.6));
  p.drawEllipse(c, r, r);
}

void drawDisc(QPainter& p, const QPointF& c, double r, QRgb fill) {
  p.setPen(QPen(kInk, 1.5));
  p.setBrush(QColor::fromRgb(fill));
  p.drawEllipse(c, r, r);
}

struct UnwrappedLayout {
  int f;
  QRect plot, bar;
};

UnwrappedLayout unwrappedLayout(int width, int height) {
  UnwrappedLayout l;
  l.f = fontPx(width, height);
  const int f = l.f;
  const int top = static_cast<int>(3.8 * f), bottom = static_cast<int>(3.4 * f), left = static_cast<int>(4.6 * f);
  const int barArea = static_cast<int>(7.5 * f);
  l.plot = QRect(left, top, std::max(16, width - left - barArea - f), std::max(16, height - top - bottom));
  l.bar = QRect(l.plot.right() + 1 + f, top, barArea - f, l.plot.height());
  return l;
}

struct ShellLayout {
  int f;
  QRect disc, bar;
};

ShellLayout shellLayout(int width, int height) {
  ShellLayout l;
  l.f = fontPx(width, height);
  const int f = l.f;
  const int top = static_cast<int>(2.4 * f), bottom = static_cast<int>(3.6 * f), barArea = static_cast<int>(7.5 * f);
  const int side = std::max(16, std::min(width - barArea - 2 * f, height - top - bottom));
  const int areaLeft = f, areaRight = width - barArea;
  l.disc = QRect(areaLeft + std::max(0, (areaRight - areaLeft - side) / 2), top + std::max(0, (height - top - bottom - side) / 2),
                 side, side);
  l.bar = QRect(width - barArea + f, top, barArea - 2 * f, height - top - bottom);
  return l;
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

double maxDepth_m(const results::WearMap& map) {
  double top = 0.0;
  for (double d : map.depth_m)
    if (std::isfinite(d)) top = std::max(top, d);
  return top;
}

QRect unwrappedPlotRect(int width, int height) { return unwrappedLayout(width, height).plot; }
QRect shellDiscRect(int width, int height) { return shellLayout(width, height).disc; }

QImage renderUnwrappedMap(const results::WearMap& map, const WearImageOptions& o, int width, int height) {
  if (!validGrid(map)) return noGridImage(map, o, width, height);
  QImage img = blankImage(width, height);
  const UnwrappedLayout l = unwrappedLayout(img.width(), img.height());
  const Scale s = scaleFor(map, o);
  const QRect& plot = l.plot;
  const int f = l.f;
  // Every pixel of the plot is a direction of the socket frame, its depth resampled from the grid.
  for (int y = 0; y < plot.height() && plot.top() + y < img.height(); ++y) {
    const double polar = (y + 0.5) / plot.height() * 180.0;
    auto* line = reinterpret_cast<QRgb*>(img.scanLine(plot.top() + y));
    for (int x = 0; x < plot.width() && plot.left() + x < img.width(); ++x) {
      const double psi = (x + 0.5) / plot.width() * 360.0;
      line[plot.left() + x] = s.colour(sampleDepth_m(map, directionFromSocketAngles(psi, polar)));
    }
  }
  auto at = [&plot](double psi_deg, double polar_deg) {
    return QPointF(plot.left() + psi_deg / 360.0 * plot.width(), plot.top() + polar_deg / 180.0 * plot.height());
  };

  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  // Quadrant borders, light under dark dashes: visible on purple and on yellow.
  for (int q = 1; q < kQuadrants; ++q) {
    const QPointF a = at(90.0 * q, 0.0), b = at(90.0 * q, 180.0);
    p.setPen(QPen(QColor(255, 255, 255, 210), 2.0));
    p.drawLine(a, b);
    p.setPen(QPen(QColor(0, 0, 0, 170), 1.0, Qt::DashLine));
    p.drawLine(a, b);
  }
  p.setPen(QPen(kInk, 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(plot.adjusted(0, 0, -1, -1));

  // Axes: ticks every 45 deg of psi and 30 deg of polar angle, names with units.
  p.setFont(fontOf(f));
  const QFontMetrics fm(p.font());
  // Every 45 deg where the labels fit, else every 90 (the quadrant borders).
  const int psiStep = plot.width() / 8.0 > 1.6 * fm.horizontalAdvance(QStringLiteral("360")) ? 45 : 90;
  for (int k = 0; k * psiStep <= 360; ++k) {
    const QPointF t = at(double(psiStep * k), 180.0);
    p.drawLine(t, t + QPointF(0, f * 0.35));
    const QString label = QString::number(psiStep * k);
    p.drawText(QPointF(t.x() - fm.horizontalAdvance(label) / 2.0, t.y() + f * 0.45 + fm.ascent()), label);
  }
  for (int k = 0; k <= 6; ++k) {
    const QPointF t = at(0.0, 30.0 * k);
    p.drawLine(t, t - QPointF(f * 0.35, 0));
    const QString label = QString::number(30 * k);
    p.drawText(QPointF(t.x() - f * 0.5 - fm.horizontalAdvance(label), t.y() + fm.ascent() * 0.4), label);
  }
  // The axis names in full where they fit, else short (the tooltip and the report's caption say the rest).
  const QString xName = QObject::tr("ψ: azimuth about the socket x axis, from +y towards +z [deg]");
  const QString yName = QObject::tr("polar angle from +x [deg]");
  p.drawText(QRectF(plot.left(), plot.bottom() + f * 0.5 + fm.height(), plot.width(), fm.height() * 1.3),
             Qt::AlignHCenter | Qt::AlignTop, fm.horizontalAdvance(xName) < plot.width() ? xName : QObject::tr("ψ about x [deg]"));
  p.save();
  p.translate(f * 0.3, plot.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-plot.height() / 2.0, 0, plot.height(), fm.height() * 1.3), Qt::AlignHCenter | Qt::AlignTop,
             fm.horizontalAdvance(yName) < plot.height() ? yName : QObject::tr("from +x [deg]"));
  p.restore();
  // The quadrant names over the plot, where they fit.
  const bool namesFit = plot.width() / 4.0 > 1.15 * fm.horizontalAdvance(quadrantName(3));
  for (int q = 0; q < kQuadrants && namesFit; ++q)
    p.drawText(QRectF(at(90.0 * q, 0.0).x(), plot.top() - fm.height() * 1.25, plot.width() / 4.0, fm.height()),
               Qt::AlignCenter, quadrantName(q));

  // The title, and what the markers mean.
  p.setFont(fontOf(static_cast<int>(f * 1.15), true));
  const QFontMetrics tm(p.font());
  p.drawText(QPointF(plot.left(), f * 0.3 + tm.ascent()), o.title);
  p.setFont(fontOf(static_cast<int>(f * 0.9)));
  const QFontMetrics lm(p.font());
  const bool anyMeasured = std::any_of(o.measuredQuadrantMax_m.begin(), o.measuredQuadrantMax_m.end(),
                                       [](double v) { return std::isfinite(v); });
  {
    const double y = f * 0.3 + tm.ascent() - lm.ascent() * 0.35;
    const double r = f * 0.4;
    double x = img.width() - f * 0.5;
    auto legend = [&](const QString& text, bool ring) {
      x -= lm.horizontalAdvance(text);
      p.setPen(kInk);
      p.drawText(QPointF(x, y + lm.ascent() * 0.4), text);
      x -= r + f * 0.3;
      if (ring) drawRing(p, QPointF(x, y), r);
      else drawDisc(p, QPointF(x, y), r, viridisRgb(0.6));
      x -= r + f * 0.9;
    };
    // Only where it leaves the title room (on a small panel the tooltip says it).
    const double legendWidth = lm.horizontalAdvance(QObject::tr("predicted max per quadrant")) + 3.5 * f +
                               (anyMeasured ? lm.horizontalAdvance(QObject::tr("measured max (rig)")) + 2.5 * f : 0.0);
    if (plot.left() + tm.horizontalAdvance(o.title) + f + legendWidth < img.width()) {
      if (anyMeasured) legend(QObject::tr("measured max (rig)"), false);
      legend(QObject::tr("predicted max per quadrant"), true);
    }
  }

  // Markers: the predicted maximum of each quadrant (a ring around it, so the map stays
  // visible there) and the rig's measured one (a disc in its colour), each with its value.
  const auto peaks = quadrantPeaks(map);
  p.setFont(fontOf(static_cast<int>(f * 0.9)));
  for (int q = 0; q < kQuadrants; ++q) {
    const QuadrantPeak& pk = peaks[q];
    const QRect quadrantBox(static_cast<int>(at(90.0 * q, 0).x()), plot.top(), plot.width() / 4, plot.height());
    // A quadrant worn by less than 1 % of the scale (the tail of a neighbour's patch) gets no
    // marker: its value is in the quadrant table.
    const bool predicted = std::isfinite(pk.depth_m) && pk.depth_m > 0.01 * s.top_m;
    if (predicted) {
      const QPointF c = at(pk.psi_deg, pk.polarFromX_deg);
      drawRing(p, c, f * 0.6);
      drawTag(p, c, f * 0.9, depthText(pk.depth_m, s.bar), quadrantBox);
    }
    const double measured = o.measuredQuadrantMax_m[static_cast<size_t>(q)];
    if (std::isfinite(measured)) {
      // Where the map is least likely to be covered: the end of the quadrant away from its peak.
      const double polar = predicted && pk.polarFromX_deg < 90.0 ? 162.0 : 18.0;
      const QPointF c = at(45.0 + 90.0 * q, polar);
      drawDisc(p, c, f * 0.65, s.colour(measured));
      drawTag(p, c, f * 0.9, QObject::tr("rig %1").arg(depthText(measured, s.bar)), quadrantBox);
    }
  }
  drawColourBar(p, l.bar, s, f);
  return img;
}

QImage renderShellView(const results::WearMap& map, const WearImageOptions& o, int width, int height) {
  if (!validGrid(map)) return noGridImage(map, o, width, height);
  QImage img = blankImage(width, height);
  const ShellLayout l = shellLayout(img.width(), img.height());
  const Scale s = scaleFor(map, o);
  const Vec3 towards = wornDirection({&map}).value_or(defaultViewDirection());
  const ViewFrame v = viewFrameTowards(towards);
  const QRectF disc(l.disc);
  const double radius = disc.width() / 2.0;
  const QPointF centre = disc.center();
  const int f = l.f;
  // Orthographic: pixel (u, v) of the unit disc is the sphere point u right + v up + w towards the viewer.
  for (int y = l.disc.top(); y <= l.disc.bottom() && y < img.height(); ++y) {
    auto* line = reinterpret_cast<QRgb*>(img.scanLine(y));
    const double vv = -(y + 0.5 - centre.y()) / radius;
    for (int x = l.disc.left(); x <= l.disc.right() && x < img.width(); ++x) {
      const double u = (x + 0.5 - centre.x()) / radius;
      const double rr = u * u + vv * vv;
      if (rr > 1.0) continue;
      const double w = std::sqrt(1.0 - rr);
      Vec3 n;
      for (int k = 0; k < 3; ++k) n[k] = u * v.right[k] + vv * v.up[k] + w * v.towardsViewer[k];
      // Lambert with the light at the eye: n . light = w; the centre keeps the map's colour.
      const double shade = 0.3 + 0.7 * w;
      const QRgb c = s.colour(sampleDepth_m(map, n));
      line[x] = qRgb(static_cast<int>(qRed(c) * shade), static_cast<int>(qGreen(c) * shade),
                     static_cast<int>(qBlue(c) * shade));
    }
  }
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  auto screen = [&](const Vec3& d) {
    return QPointF(centre.x() + radius * dot(d, v.right), centre.y() - radius * dot(d, v.up));
  };
  // The quadrant borders (half great circles from +x to -x at psi = 0, 90, 180, 270), on the near side only.
  for (int q = 0; q < kQuadrants; ++q) {
    QPainterPath path;
    bool drawing = false;
    for (int a = 0; a <= 180; a += 2) {
      const Vec3 d = directionFromSocketAngles(90.0 * q, a);
      if (dot(d, v.towardsViewer) <= 0.0) {
        drawing = false;
        continue;
      }
      if (drawing) path.lineTo(screen(d));
      else path.moveTo(screen(d));
      drawing = true;
    }
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(QColor(255, 255, 255, 190), 1.6));
    p.drawPath(path);
  }
  p.setFont(fontOf(static_cast<int>(f * 0.9)));
  // Each quadrant's name on its middle meridian, where it is in sight but not in the middle
  // of the disc (that is the deepest wear's place).
  const QFontMetrics qm(p.font());
  for (int q = 0; q < kQuadrants; ++q)
    for (double a : {90.0, 60.0, 120.0, 30.0, 150.0}) {
      const Vec3 d = directionFromSocketAngles(45.0 + 90.0 * q, a);
      const double facing = dot(d, v.towardsViewer);
      if (facing < 0.25 || facing > 0.9) continue;
      const QPointF c = screen(d) - QPointF(qm.horizontalAdvance(quadrantName(q)) / 2.0 + 3.0, 0);
      drawTag(p, c, 0.0, quadrantName(q), img.rect());
      break;
    }
  for (int sign : {1, -1}) {
    const Vec3 d{double(sign), 0.0, 0.0};
    if (dot(d, v.towardsViewer) > 0.15) drawTag(p, screen(d), f * 0.3, sign > 0 ? QStringLiteral("+x") : QStringLiteral("−x"), img.rect());
  }
  p.setPen(QPen(kInk, 1));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(centre, radius, radius);

  p.setFont(fontOf(static_cast<int>(f * 1.15), true));
  const QFontMetrics tm(p.font());
  p.setPen(kInk);
  p.drawText(QPointF(f, f * 0.3 + tm.ascent()), o.title);
  // Where the eye is, in the measurements' angles, and the rig's quadrant depths on the same scale.
  p.setFont(fontOf(static_cast<int>(f * 0.9)));
  const QFontMetrics fm(p.font());
  const auto [psi, polar] = socketAnglesOf(v.towardsViewer);
  double y = l.disc.bottom() + f * 0.5 + fm.ascent();
  p.drawText(QPointF(f, y), QObject::tr("seen from outside at ψ = %1°, %2° from +x (deepest wear in the middle)")
                                .arg(psi, 0, 'f', 0)
                                .arg(polar, 0, 'f', 0));
  y += fm.height() * 1.2;
  double x = f;
  bool first = true;
  for (int q = 0; q < kQuadrants; ++q) {
    const double m = o.measuredQuadrantMax_m[static_cast<size_t>(q)];
    if (!std::isfinite(m)) continue;
    if (first) {
      const QString lead = QObject::tr("rig, max per quadrant:");
      p.setPen(kInk);
      p.drawText(QPointF(x, y), lead);
      x += fm.horizontalAdvance(lead) + f * 0.8;
      first = false;
    }
    drawDisc(p, QPointF(x, y - fm.ascent() * 0.35), f * 0.45, s.colour(m));
    x += f * 0.8;
    const QString text = QStringLiteral("%1 %2").arg(quadrantName(q), depthText(m, s.bar));
    p.setPen(kInk);
    p.drawText(QPointF(x, y), text);
    x += fm.horizontalAdvance(text) + f * 1.2;
  }
  drawColourBar(p, l.bar, s, f);
  return img;
}

}  // namespace jw::report
