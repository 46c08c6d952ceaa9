#pragma once
// Local Archard wear on the shell mesh: dh = k p |v_t| dt at every node under
// the contact patch (J. F. Archard, "Contact and rubbing of flat surfaces",
// J. Appl. Phys. 24 (1953); its local form as used for joints with clearance
// by P. Flores, Mech. Mach. Theory 44 (2009), and by the paper's Figure 5),
// k = K_W / H the dimensional wear coefficient (m^2/N). Summed over the patch
// and over time it is the global form V = K_W F_N S / H.
//
// Pressure over the patch (docs/model.md, "Archard wear"):
//  - Hertz-type models (hertz, coating_published): the elliptical (hemispherical)
//    distribution p(r) = p0 sqrt(1 - r^2/a^2), p0 = 3 F / (2 pi a^2), over the
//    contact radius a = hertzContactRadius_m(F) (Johnson, Contact Mechanics, eq. 4.22),
//    r the arc distance from the contact point on the shell;
//  - foundation models: the Winkler pressure p = k_f u on the worn surface,
//    u = e . m - c - h(m) (the linearised interference u(phi) of docs/model.md),
//    scaled by F_n / F_el so that the damping part of the normal force wears too.
// Sliding speed at each patch point: the contact point's slip velocity plus
// omega_rel x (x - x_c), its tangential part at the node (angular velocities included).
#include <vector>

#include "core/contact/clearance_contact_params.h"
#include "core/contact/normal_contact_law.h"
#include "core/multibody/system.h"
#include "core/wear/shell_mesh.h"

namespace jw::wear {

// One contact instant as the wear needs it, in the socket frame S.
struct ContactInstant {
  Vec3 e_S_m = Vec3::Zero();         // ball centre minus socket centre
  Vec3 n_S = Vec3::UnitX();          // e / |e|
  double normal_force_N = 0.0;       // with damping
  double elastic_force_N = 0.0;
  Vec3 slip_S_mps = Vec3::Zero();    // ball relative to socket at the contact point, tangential
  Vec3 w_rel_S_radps = Vec3::Zero();  // angular velocity of the ball relative to the socket
};

// From the engine's sample and the two bodies' angular velocities (world frame).
ContactInstant contactInstant(const mb::ContactSample& s, const Vec3& w_ball_W, const Vec3& w_socket_W);

// Hertz pressure at arc distance r from the centre of a patch of radius a under force F (Pa).
double hertzPatchPressure_Pa(double force_N, double a_m, double r_m);

class ArchardWear {
 public:
  ArchardWear(const ShellMesh& mesh, const contact::ClearanceContactParams& params, const contact::NormalContactLaw& law);

  double coefficient_m2_per_N() const { return k_; }
  void setCoefficient(double k_m2_per_N) { k_ = k_m2_per_N; }

  // Adds k p |v_t| dt (m) at every node under the patch to dh (size nodeCount).
  // Returns the worn volume of the instant, sum(dh * area) (m^3); sliding work
  // sum(p |v_t| A) dt goes to *slidingWork_J if given.
  double accumulate(const ContactInstant& c, double dt_s, std::vector<double>& dh, double* slidingWork_J = nullptr);

  // The pressure at node i (Pa) for the instant, 0 outside the patch.
  double pressure_Pa(const ContactInstant& c, int node) const;
  // Angular radius of the region that can carry pressure (rad).
  double patchAngle_rad(const ContactInstant& c) const;

 private:
  const ShellMesh& mesh_;
  contact::ClearanceContactParams p_;
  bool foundation_;
  double Estar_, kf_, R1_, R2_, c_;
  double k_;
  std::vector<int> nodes_;
};

// Elastic force of a foundation shell on its worn mesh: sum over nodes of
// k_f u+ (m . n) A with u = e . m - c - h (N); for h = 0 it tends to the closed
// form elasticFoundationForce_N as the mesh is refined.
double wornFoundationForce_N(const ShellMesh& mesh, double kf_Npm3, double c_m, const Vec3& e_S_m);

}  // namespace jw::wear
