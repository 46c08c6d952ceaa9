#include "ui/reference_curves.h"

#include <numbers>

namespace jw::ui {

AccelerationCurve idealAccelerationCurve(const jw::rssp::RsspGeometry& geometry, double crankSpeed_radps,
                                         int samples) {
  AccelerationCurve c;
  c.name = QStringLiteral("Ideal joints (closed form)");
  c.crankAngle_deg.reserve(static_cast<size_t>(samples));
  c.accel_mps2.reserve(static_cast<size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    const double theta_deg = 360.0 * i / (samples - 1);
    const double theta_rad = theta_deg * std::numbers::pi / 180.0;
    c.crankAngle_deg.push_back(theta_deg);
    c.accel_mps2.push_back(jw::rssp::sliderKinematics(geometry, theta_rad, crankSpeed_radps).a_mps2);
  }
  return c;
}

}  // namespace jw::ui
