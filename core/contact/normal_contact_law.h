#pragma once
// The normal force of a clearance joint: one elastic model combined with one
// hysteresis damping model, F = F_el (1 + chi ddelta / v0), never pulling.
// v0 is the impact velocity recorded at contact onset, floored at
// impact_velocity_floor_mps (docs/model.md, "Normal contact laws").
#include "core/contact/clearance_contact_params.h"

namespace jw::contact {

class NormalContactLaw {
 public:
  explicit NormalContactLaw(const ClearanceContactParams& p);

  double elasticForce_N(double delta_m) const;
  double elasticEnergy_J(double delta_m) const;
  // Total normal force with damping; v0_mps is the recorded impact velocity.
  double force_N(double delta_m, double ddelta_mps, double v0_mps) const;
  double impactVelocity_mps(double onsetSpeed_mps) const;

  ElasticModel elasticModel() const { return elastic_; }
  double hertzStiffness() const { return K_; }           // N/m^1.5 (Hertz-type models)
  double foundationStiffness_Npm3() const { return kf_; }  // N/m^3 (foundation models)
  double effectiveModulus_Pa() const { return Estar_; }   // E* (or E*_w) of Hertz-type models
  double dampingFactor() const { return chi_; }
  double ballRadius_m() const { return R1_; }
  bool isFoundation() const {
    return elastic_ == ElasticModel::ElasticFoundation || elastic_ == ElasticModel::CoatingFoundation;
  }

 private:
  ElasticModel elastic_;
  double R1_, R2_, c_;
  double Estar_ = 0.0, K_ = 0.0, kf_ = 0.0;
  double chi_ = 0.0;
  double v0Floor_;
};

}  // namespace jw::contact
