#pragma once
#include <string>

namespace jw::contact {

struct Material {
  std::string name;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
  double hardness_Pa = 0.0;
};

}  // namespace jw::contact
