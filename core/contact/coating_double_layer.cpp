#include "core/contact/coating_double_layer.h"

namespace jw::contact {

double layerModulus_Pa(double E_Pa, double nu) { return E_Pa * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)); }

double layeredFoundationStiffness_Npm3(double Ec_Pa, double nuc, double lc_m, double Es_Pa, double nus, double ls_m) {
  const double Ec = layerModulus_Pa(Ec_Pa, nuc), Es = layerModulus_Pa(Es_Pa, nus);
  return Ec * Es / (Es * lc_m + Ec * ls_m);
}

double publishedEquivalentModulus_Pa(double Ec_Pa, double nuc, double lc_m, double Es_Pa, double nus, double ls_m,
                                     double Eball_Pa, double nuball) {
  const double kf_mm = layeredFoundationStiffness_Npm3(Ec_Pa, nuc, lc_m * 1e3, Es_Pa, nus, ls_m * 1e3);
  return 1.0 / ((1.0 - nuc * nuc) / kf_mm + (1.0 - nuball * nuball) / Eball_Pa);
}

double jointFoundationStiffness_Npm3(double shellKf_Npm3, double Eball_Pa, double nuball, double R1_m) {
  const double kBall = layerModulus_Pa(Eball_Pa, nuball) / R1_m;
  return 1.0 / (1.0 / shellKf_Npm3 + 1.0 / kBall);
}

}  // namespace jw::contact
