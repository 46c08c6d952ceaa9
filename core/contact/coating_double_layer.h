#pragma once
// The coated shell as a double elastic layer (the paper's equations 7-9:
// "Joint Wear Prediction and Experiments Considering the Influences of Coating
// and Spherical Joint Clearances"), as pinned down in
// docs/model.md, "The coating, double elastic layer".
namespace jw::contact {

// Winkler layer modulus E* = E (1 - nu) / ((1 + nu)(1 - 2 nu)) (Pa).
double layerModulus_Pa(double E_Pa, double nu);

// Foundation stiffness per unit area of coating (thickness lc) on a substrate
// (thickness ls), layers in series: k_f = E*_c E*_s / (E*_s lc + E*_c ls).
// Lengths in metres give N/m^3: the dimensionally consistent form.
double layeredFoundationStiffness_Npm3(double Ec_Pa, double nuc, double lc_m, double Es_Pa, double nus, double ls_m);

// The paper's equivalent modulus, as published: k_f evaluated with the layer
// thicknesses in millimetres (so a "modulus" in Pa), then combined with the ball
// as 1/E*_w = (1 - nu_c^2)/k_f + (1 - nu_ball^2)/E_ball, and used in place of E*
// in Hertz's law. Dimensionally inconsistent (a stiffness per unit area mixed
// with a modulus); kept because users compare with the paper. About 19 GPa for
// 0.1 mm PTFE on 5 mm steel.
double publishedEquivalentModulus_Pa(double Ec_Pa, double nuc, double lc_m, double Es_Pa, double nus, double ls_m,
                                     double Eball_Pa, double nuball);

// Foundation stiffness of the whole joint: the shell layer(s) in series with the
// ball's own compliance, modelled as a Winkler layer of the ball material with
// depth R1 (our convention, docs/model.md, "Elastic foundation (Winkler)": the
// source asks for the ball compliance in series but fixes no depth; R1 is the
// depth over which a sphere's indentation field decays).
double jointFoundationStiffness_Npm3(double shellKf_Npm3, double Eball_Pa, double nuball, double R1_m);

}  // namespace jw::contact
