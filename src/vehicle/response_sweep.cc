#include <railopt/vehicle/response_sweep.h>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::vehicle {
namespace {
using Cx = std::complex<double>;

// Truck k's injection signal alpha a + lambda p + (nu + j w mu) y of rows r.
Cx Signal(const pneumatic::PressureInjection& c, const TruckRows& r, int k, double w) {
  const auto& row = r[static_cast<size_t>(k)];
  return c.alpha * row[kAreaRow] + c.lambda * row[kPressureRow] +
         Cx(c.nu, w * c.mu) * row[kStrokeRow];
}

// rows + u0 t0 + u1 t1, truck by truck.
TruckRows Combine(const TruckRows& rows, Cx u0, const TruckRows& t0, Cx u1, const TruckRows& t1) {
  TruckRows out;
  for (size_t k = 0; k < 2; ++k)
    for (size_t r = 0; r < kNumTruckRows; ++r)
      out[k][r] = rows[k][r] + u0 * t0[k][r] + u1 * t1[k][r];
  return out;
}
}  // namespace

bool Injection::IsZero() const {
  for (const pneumatic::PressureInjection& c : truck)
    if (c.alpha != 0.0 || c.lambda != 0.0 || c.nu != 0.0 || c.mu != 0.0) return false;
  return true;
}

InjectedResponse InjectedAt(const ResponseSweep& sw, size_t i, const Injection& injection) {
  InjectedResponse out;
  out.rows = sw.rows[i];
  if (injection.IsZero()) return out;  // the recorded loop itself (no injections needed)
  RAILOPT_CHECK(sw.transfer.size() == sw.frequency_hz.size(),
                "an injection needs the sweep's recorded injections");
  const double w = units::kTwoPi * sw.frequency_hz[i];
  const std::array<TruckRows, 2>& t = sw.transfer[i];
  // u = (I - T)^-1 s, T(k, j) truck k's signal per unit injection at truck j.
  const Cx a = 1.0 - Signal(injection.truck[0], t[0], 0, w),
           b = -Signal(injection.truck[0], t[1], 0, w), c = -Signal(injection.truck[1], t[0], 1, w),
           d = 1.0 - Signal(injection.truck[1], t[1], 1, w);
  const Cx det = a * d - b * c;
  const Cx inverse = std::conj(det) / std::norm(det);  // one real division
  for (size_t kind = 0; kind < 2; ++kind) {
    const TruckRows& r = sw.rows[i][kind];
    const Cx s0 = Signal(injection.truck[0], r, 0, w), s1 = Signal(injection.truck[1], r, 1, w);
    const Cx u0 = (d * s0 - b * s1) * inverse, u1 = (a * s1 - c * s0) * inverse;
    out.injected[kind] = {u0, u1};
    out.rows[kind] = Combine(r, u0, t[0], u1, t[1]);
  }
  return out;
}

std::array<TruckMoments, 2> RowMoments(const ResponseSweep& sw, const Injection& injection) {
  // MeanSquareLogTrapezoid with its weights recorded (no logarithm here: the
  // linearization calls this once per iteration).
  std::array<TruckMoments, 2> m{};
  for (size_t i = 0; i < sw.frequency_hz.size(); ++i) {
    const InjectedResponse response = InjectedAt(sw, i, injection);
    for (size_t kind = 0; kind < 2; ++kind) {
      const double weight = sw.mean_square_weight[i] * sw.input_psd[i][kind];
      for (size_t k = 0; k < 2; ++k) {
        const auto& r = response.rows[kind][k];
        const Cx a = r[kAreaRow], p = r[kPressureRow], y = r[kStrokeRow];
        TruckMoments& t = m[k];
        t.command += std::norm(r[kCommandRow]) * weight;
        t.area += std::norm(a) * weight;
        t.pressure += std::norm(p) * weight;
        t.stroke += std::norm(y) * weight;
        t.area_pressure += (a * std::conj(p)).real() * weight;
        t.area_stroke += (a * std::conj(y)).real() * weight;
        t.pressure_stroke += (p * std::conj(y)).real() * weight;
      }
    }
  }
  return m;
}

}  // namespace railopt::vehicle
