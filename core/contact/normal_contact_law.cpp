#include "core/contact/normal_contact_law.h"

#include <algorithm>
#include <stdexcept>

#include "core/contact/coating_double_layer.h"
#include "core/contact/elastic_foundation.h"
#include "core/contact/flores_damping.h"
#include "core/contact/hertz_sphere_in_socket.h"
#include "core/contact/hu_guo_damping.h"
#include "core/contact/lankarani_nikravesh_damping.h"

namespace jw::contact {

const char* toString(ElasticModel m) {
  switch (m) {
    case ElasticModel::Hertz: return "hertz";
    case ElasticModel::ElasticFoundation: return "elastic_foundation";
    case ElasticModel::CoatingPublished: return "coating_published";
    case ElasticModel::CoatingFoundation: return "coating_foundation";
  }
  return "?";
}

const char* toString(DampingModel m) {
  switch (m) {
    case DampingModel::None: return "none";
    case DampingModel::LankaraniNikravesh: return "lankarani_nikravesh";
    case DampingModel::Flores: return "flores";
    case DampingModel::HuGuo: return "hu_guo";
  }
  return "?";
}

NormalContactLaw::NormalContactLaw(const ClearanceContactParams& p)
    : elastic_(p.elastic),
      R1_(p.ball_radius_m),
      R2_(p.socketRadius_m()),
      c_(p.radial_clearance_m),
      v0Floor_(p.impact_velocity_floor_mps) {
  const Material& b = p.ball_material;
  const Material& s = p.shell_material;
  const bool coated = p.coating.has_value();
  if ((elastic_ == ElasticModel::CoatingPublished || elastic_ == ElasticModel::CoatingFoundation) && !coated)
    throw std::invalid_argument("contact model '" + std::string(toString(elastic_)) + "' needs a coating");
  switch (elastic_) {
    case ElasticModel::Hertz: {
      // A coated shell under plain Hertz: the coating material is the contact surface.
      const Material& surf = coated ? p.coating->material : s;
      Estar_ = contact::effectiveModulus_Pa(b.youngs_modulus_Pa, b.poisson_ratio, surf.youngs_modulus_Pa, surf.poisson_ratio);
      K_ = hertzSphereInSocketStiffness(Estar_, R1_, R2_);
      break;
    }
    case ElasticModel::CoatingPublished:
      Estar_ = publishedEquivalentModulus_Pa(p.coating->material.youngs_modulus_Pa, p.coating->material.poisson_ratio,
                                             p.coating->thickness_m, s.youngs_modulus_Pa, s.poisson_ratio,
                                             p.substrate_thickness_m, b.youngs_modulus_Pa, b.poisson_ratio);
      K_ = hertzSphereInSocketStiffness(Estar_, R1_, R2_);
      break;
    case ElasticModel::ElasticFoundation:
    case ElasticModel::CoatingFoundation: {
      const double shellKf =
          coated ? layeredFoundationStiffness_Npm3(p.coating->material.youngs_modulus_Pa,
                                                   p.coating->material.poisson_ratio, p.coating->thickness_m,
                                                   s.youngs_modulus_Pa, s.poisson_ratio, p.substrate_thickness_m)
                 : layerModulus_Pa(s.youngs_modulus_Pa, s.poisson_ratio) / p.substrate_thickness_m;
      kf_ = jointFoundationStiffness_Npm3(shellKf, b.youngs_modulus_Pa, b.poisson_ratio, R1_);
      break;
    }
  }
  const double cr = p.restitution;
  switch (p.damping) {
    case DampingModel::None: chi_ = 0.0; break;
    case DampingModel::LankaraniNikravesh: chi_ = lankaraniNikraveshFactor(cr); break;
    case DampingModel::Flores: chi_ = floresFactor(cr); break;
    case DampingModel::HuGuo: chi_ = huGuoFactor(cr); break;
  }
}

double NormalContactLaw::elasticForce_N(double delta_m) const {
  if (delta_m <= 0.0) return 0.0;
  return isFoundation() ? elasticFoundationForce_N(kf_, R2_, c_, delta_m) : hertzForce_N(K_, delta_m);
}

double NormalContactLaw::elasticEnergy_J(double delta_m) const {
  if (delta_m <= 0.0) return 0.0;
  return isFoundation() ? elasticFoundationEnergy_J(kf_, R2_, c_, delta_m) : hertzEnergy_J(K_, delta_m);
}

double NormalContactLaw::impactVelocity_mps(double onsetSpeed_mps) const { return std::max(onsetSpeed_mps, v0Floor_); }

double NormalContactLaw::force_N(double delta_m, double ddelta_mps, double v0_mps) const {
  const double fel = elasticForce_N(delta_m);
  if (fel <= 0.0) return 0.0;
  return std::max(0.0, fel * (1.0 + chi_ * ddelta_mps / std::max(v0_mps, v0Floor_)));
}

}  // namespace jw::contact
