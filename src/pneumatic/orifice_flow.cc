#include <railopt/pneumatic/orifice_flow.h>

#include <cmath>

#include <railopt/core/error.h>

namespace railopt::pneumatic {

bool GasProperties::IsValid(std::string* error) const {
  if (!(k > 1.0 && k <= 2.0)) {
    if (error) *error = "gas k must be in (1, 2]";
    return false;
  }
  if (!(R > 0.0) || !std::isfinite(R)) {
    if (error) *error = "gas R must be > 0";
    return false;
  }
  if (!(g > 0.0) || !std::isfinite(g)) {
    if (error) *error = "g must be > 0";
    return false;
  }
  return true;
}

OrificeFlow::OrificeFlow(const GasProperties& gas) : gas_(gas) {
  std::string error;
  RAILOPT_CHECK(gas.IsValid(&error), error);
  const double k = gas.k;
  // eq 4.4.12
  c1_ = gas.g * std::sqrt(2.0 * k / (gas.R * (k - 1.0)));
  c2_ = gas.g * std::sqrt(k / gas.R * std::pow(2.0 / (k + 1.0), (k + 1.0) / (k - 1.0)));
  critical_ratio_ = std::pow(2.0 / (k + 1.0), k / (k - 1.0));
  air_ = (k == 1.4);
  // Taylor coefficients of r^(1/7) about the centre of each piece of [r_crit, 1].
  const double width = (1.0 - critical_ratio_) / kSeventhRootPieces;
  seventh_root_inv_width_ = 1.0 / width;
  for (int piece = 0; piece < kSeventhRootPieces; ++piece) {
    const double c = critical_ratio_ + (piece + 0.5) * width;
    seventh_root_center_[piece] = c;
    double coefficient = std::pow(c, 1.0 / 7.0);
    for (int j = 0; j < 8; ++j) {
      seventh_root_poly_[piece][j] = coefficient;
      coefficient *= (1.0 / 7.0 - j) / ((j + 1) * c);
    }
  }
}

double OrificeFlow::F1(double ratio) const {
  if (ratio <= critical_ratio_) return 1.0;  // choked (eq 4.4.11, second line)
  if (ratio >= 1.0) return 0.0;
  return c1_ / c2_ * SubsonicShape(ratio);
}

double IsoWeightFlow(const IsoValve& valve, double g, double p_from, double p_to,
                     double t_upstream) {
  if (valve.sonic_conductance <= 0.0) return 0.0;
  double sign = 1.0;
  double pu = p_from;
  double pd = p_to;
  if (pd > pu) {
    sign = -1.0;
    pu = p_to;
    pd = p_from;
  }
  const double r = pd / pu;
  const double b = valve.critical_ratio;
  const double choked = g * valve.reference_density * valve.sonic_conductance * pu *
                        std::sqrt(valve.reference_temperature / t_upstream);
  if (r <= b) return sign * choked;
  const double x = (r - b) / (1.0 - b);
  const double rest = 1.0 - x * x;
  return sign * choked * std::sqrt(rest > 0.0 ? rest : 0.0);
}

double SonicConductanceForArea(const OrificeFlow& flow, double area, double reference_density,
                               double reference_temperature) {
  return area * flow.c2() / (flow.gas().g * reference_density * std::sqrt(reference_temperature));
}

}  // namespace railopt::pneumatic
