#pragma once
// Pixel statistics the GUI tests use to tell "drew something" from "blank".
#include <QImage>
#include <QSet>

namespace jw::test {

struct ImageStats {
  int distinctColours = 0;    // distinct RGB values (capped at `cap`)
  double opaqueFraction = 0;  // share of pixels with alpha 255
  double nonBackgroundFraction = 0;  // share differing from the top-left pixel by > 24 in any channel
};

inline ImageStats imageStats(const QImage& input, int cap = 4096) {
  const QImage img = input.convertToFormat(QImage::Format_ARGB32);
  ImageStats s;
  if (img.isNull() || img.width() == 0 || img.height() == 0) return s;
  QSet<QRgb> colours;
  const QRgb bg = img.pixel(0, 0);
  qint64 opaque = 0, differs = 0;
  for (int y = 0; y < img.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = line[x];
      if (qAlpha(p) == 255) ++opaque;
      if (colours.size() < cap) colours.insert(p & 0x00ffffff);
      if (qAbs(qRed(p) - qRed(bg)) > 24 || qAbs(qGreen(p) - qGreen(bg)) > 24 || qAbs(qBlue(p) - qBlue(bg)) > 24)
        ++differs;
    }
  }
  const double n = double(img.width()) * img.height();
  s.distinctColours = int(colours.size());
  s.opaqueFraction = opaque / n;
  s.nonBackgroundFraction = differs / n;
  return s;
}

// Share of pixels whose colour differs between two same-sized images.
inline double changedFraction(const QImage& a, const QImage& b) {
  const QImage x = a.convertToFormat(QImage::Format_RGB32), y = b.convertToFormat(QImage::Format_RGB32);
  if (x.size() != y.size() || x.isNull()) return 1.0;
  qint64 changed = 0;
  for (int r = 0; r < x.height(); ++r) {
    const auto* lx = reinterpret_cast<const QRgb*>(x.constScanLine(r));
    const auto* ly = reinterpret_cast<const QRgb*>(y.constScanLine(r));
    for (int c = 0; c < x.width(); ++c)
      if ((lx[c] & 0x00ffffff) != (ly[c] & 0x00ffffff)) ++changed;
  }
  return changed / (double(x.width()) * x.height());
}

}  // namespace jw::test
