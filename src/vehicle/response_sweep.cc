#include "response_sweep.h"

#include <algorithm>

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

// I - T at frequency i, row by row: [a b; c d], T(k, j) truck k's injection
// signal per unit injection at truck j.
struct LoopMatrix {
  Cx a, b, c, d;
};
LoopMatrix LoopMatrixAt(const ResponseSweep& sw, size_t i, const Injection& injection) {
  const double w = units::kTwoPi * sw.frequency_hz[i];
  const std::array<TruckRows, 2>& t = sw.transfer[i];
  return {1.0 - Signal(injection.truck[0], t[0], 0, w), -Signal(injection.truck[0], t[1], 0, w),
          -Signal(injection.truck[1], t[0], 1, w), 1.0 - Signal(injection.truck[1], t[1], 1, w)};
}
}  // namespace

bool Injection::IsZero() const {
  for (const pneumatic::PressureInjection& c : truck)
    if (c.alpha != 0.0 || c.lambda != 0.0 || c.nu != 0.0 || c.mu != 0.0) return false;
  return true;
}

void InjectedSeriesOf(const ResponseSweep& sw, const Injection& injection, InjectedSeries* out) {
  const bool injected = !injection.IsZero();
  RAILOPT_CHECK(!injected || sw.transfer.size() == sw.frequency_hz.size(),
                "an injection needs the sweep's recorded injections");
  const size_t nf = sw.frequency_hz.size(), kinds = static_cast<size_t>(sw.kinds);
  for (size_t kind = 0; kind < kinds; ++kind) {
    for (size_t k = 0; k < 2; ++k) {
      out->u_re[kind][k].assign(nf, 0.0);
      out->u_im[kind][k].assign(nf, 0.0);
    }
    out->commands[kind].resize(nf);
  }
  for (size_t i = 0; i < nf; ++i) {
    if (!injected) {  // the recorded loop itself
      for (size_t kind = 0; kind < kinds; ++kind)
        for (size_t k = 0; k < 2; ++k) out->commands[kind][i][k] = sw.rows[i][kind][k][kCommandRow];
      continue;
    }
    const double w = units::kTwoPi * sw.frequency_hz[i];
    const std::array<TruckRows, 2>& t = sw.transfer[i];
    // u = (I - T)^-1 s.
    const auto [a, b, c, d] = LoopMatrixAt(sw, i, injection);
    const Cx det = a * d - b * c;
    const Cx inverse = std::conj(det) / std::norm(det);  // one real division
    for (size_t kind = 0; kind < kinds; ++kind) {
      const TruckRows& r = sw.rows[i][kind];
      const Cx s0 = Signal(injection.truck[0], r, 0, w), s1 = Signal(injection.truck[1], r, 1, w);
      const Cx u[2] = {(d * s0 - b * s1) * inverse, (a * s1 - c * s0) * inverse};
      for (size_t k = 0; k < 2; ++k) {
        out->u_re[kind][k][i] = u[k].real();
        out->u_im[kind][k][i] = u[k].imag();
        out->commands[kind][i][k] =
            r[k][kCommandRow] + u[0] * t[0][k][kCommandRow] + u[1] * t[1][k][kCommandRow];
      }
    }
  }
}

std::array<std::vector<Cx>, 2> ValveLoopGains(const ResponseSweep& sw, const Injection& injection) {
  RAILOPT_CHECK(sw.transfer.size() == sw.frequency_hz.size(), "loop gains need the injections");
  std::array<std::vector<Cx>, 2> loop;
  for (auto& l : loop) l.resize(sw.frequency_hz.size());
  for (size_t i = 0; i < sw.frequency_hz.size(); ++i) {
    const std::array<TruckRows, 2>& t = sw.transfer[i];
    // (I - T_signal)^-1: an added injection e at truck k moves the injections
    // by its column k, and the valve term of truck k by (1 + alpha) times the
    // area's response to them.
    const auto [a, b, c, d] = LoopMatrixAt(sw, i, injection);
    const Cx inverse = 1.0 / (a * d - b * c);
    const Cx m[2][2] = {{d * inverse, -b * inverse}, {-c * inverse, a * inverse}};
    for (size_t k = 0; k < 2; ++k) {
      Cx response = 0.0;
      for (size_t j = 0; j < 2; ++j) response += m[j][k] * t[j][k][kAreaRow];
      const Cx valve = (1.0 + injection.truck[k].alpha) * response;
      loop[k][i] = -valve / (1.0 + valve);
    }
  }
  return loop;
}

LoopMargins MarginsOf(const std::vector<double>& f, const std::vector<Cx>& loop) {
  // The smallest margins over every crossing (a lightly damped loop can cross
  // |L| = 1 more than once).
  LoopMargins margins{kNoCrossingDb, 180.0};
  for (size_t i = 1; i < f.size(); ++i) {
    const Cx l0 = loop[i - 1], l1 = loop[i];
    const double m0 = std::log(std::abs(l0)), m1 = std::log(std::abs(l1));
    if (m0 * m1 <= 0.0 && m0 != m1) {  // |L| crosses 1
      const double s = m0 / (m0 - m1);
      // The phase unwrapped between neighbours (the grid is dense in log f).
      const double p = std::arg(l0) + s * std::arg(l1 / l0);
      const double phase_margin = 180.0 + std::remainder(p * 180.0 / units::kPi, 360.0);
      margins.phase_deg = std::min(margins.phase_deg, phase_margin);
    }
    // arg L = 180 deg: Im L changes sign where Re L < 0.
    if (l0.imag() * l1.imag() <= 0.0 && l0.imag() != l1.imag()) {
      const double s = l0.imag() / (l0.imag() - l1.imag());
      if ((l0 + s * (l1 - l0)).real() < 0.0) {
        const double gain_db = -20.0 * (m0 + s * (m1 - m0)) / std::log(10.0);
        margins.gain_db = std::min(margins.gain_db, gain_db);
      }
    }
  }
  // A loop still above unity gain at the grid's end crosses beyond it, where
  // its phase lags further: the margin at the end bounds it from above.
  if (!f.empty() && std::abs(loop.back()) > 1.0)
    margins.phase_deg =
        std::min(margins.phase_deg,
                 180.0 + std::remainder(std::arg(loop.back()) * 180.0 / units::kPi, 360.0));
  return margins;
}

namespace {

// A complex number as two doubles, with the operations RowMoments needs written
// out in the order std::complex evaluates them (the same results, bit for
// bit, without its checks for a NaN product: the linearization evaluates the
// moments once per iteration, at every frequency).
struct Z {
  double re, im;
};
Z Of(const Cx& c) { return {c.real(), c.imag()}; }
Z operator+(Z a, Z b) { return {a.re + b.re, a.im + b.im}; }
Z operator-(Z a, Z b) { return {a.re - b.re, a.im - b.im}; }
Z operator*(Z a, Z b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
Z operator*(double s, Z a) { return {a.re * s, a.im * s}; }
Z Neg(Z a) { return {-a.re, -a.im}; }
Z OneMinus(Z a) { return {-a.re + 1.0, -a.im}; }  // as 1.0 - std::complex
double Norm(Z a) { return a.re * a.re + a.im * a.im; }
double RealOfTimesConj(Z a, Z b) { return a.re * b.re + a.im * b.im; }  // Re a conj(b)

// Signal() on rows of complex numbers.
Z SignalZ(const pneumatic::PressureInjection& c, const std::array<Cx, kNumTruckRows>& row,
          double w) {
  return (c.alpha * Of(row[kAreaRow]) + c.lambda * Of(row[kPressureRow])) +
         Z{c.nu, w * c.mu} * Of(row[kStrokeRow]);
}

// Adds the moments of one kind's rows (r + u0 t0 + u1 t1 under an injection).
void AddMoments(const TruckRows& r, Z u0, const TruckRows* t0, Z u1, const TruckRows* t1,
                double weight, std::array<TruckMoments, 2>* m) {
  for (size_t k = 0; k < 2; ++k) {
    Z x[kNumTruckRows];
    for (size_t row = 0; row < kNumTruckRows; ++row) {
      x[row] = Of(r[k][row]);
      if (t0) x[row] = (x[row] + u0 * Of((*t0)[k][row])) + u1 * Of((*t1)[k][row]);
    }
    const Z a = x[kAreaRow], p = x[kPressureRow], y = x[kStrokeRow];
    TruckMoments& t = (*m)[k];
    t.command += Norm(x[kCommandRow]) * weight;
    t.area += Norm(a) * weight;
    t.pressure += Norm(p) * weight;
    t.stroke += Norm(y) * weight;
    t.area_pressure += RealOfTimesConj(a, p) * weight;
    t.area_stroke += RealOfTimesConj(a, y) * weight;
    t.pressure_stroke += RealOfTimesConj(p, y) * weight;
  }
}

}  // namespace

std::array<TruckMoments, 2> RowMoments(const ResponseSweep& sw, const Injection& injection) {
  // MeanSquareLogTrapezoid with its weights recorded (no logarithm here: the
  // linearization calls this once per iteration). The loop under the
  // injection as InjectedSeriesOf forms it.
  std::array<TruckMoments, 2> m{};
  const bool injected = !injection.IsZero();
  RAILOPT_CHECK(!injected || sw.transfer.size() == sw.frequency_hz.size(),
                "an injection needs the sweep's recorded injections");
  const size_t kinds = static_cast<size_t>(sw.kinds);
  const pneumatic::PressureInjection &c0 = injection.truck[0], &c1 = injection.truck[1];
  for (size_t i = 0; i < sw.frequency_hz.size(); ++i) {
    if (!injected) {
      for (size_t kind = 0; kind < kinds; ++kind)
        AddMoments(sw.rows[i][kind], Z{}, nullptr, Z{}, nullptr,
                   sw.mean_square_weight[i] * sw.input_psd[i][kind], &m);
      continue;
    }
    const double w = units::kTwoPi * sw.frequency_hz[i];
    const std::array<TruckRows, 2>& t = sw.transfer[i];
    const Z a = OneMinus(SignalZ(c0, t[0][0], w)), b = Neg(SignalZ(c0, t[1][0], w)),
            c = Neg(SignalZ(c1, t[0][1], w)), d = OneMinus(SignalZ(c1, t[1][1], w));
    const Z det = a * d - b * c;
    const double n = Norm(det);
    const Z inverse{det.re / n, -det.im / n};
    for (size_t kind = 0; kind < kinds; ++kind) {
      const TruckRows& r = sw.rows[i][kind];
      const Z s0 = SignalZ(c0, r[0], w), s1 = SignalZ(c1, r[1], w);
      const Z u0 = (d * s0 - b * s1) * inverse, u1 = (a * s1 - c * s0) * inverse;
      AddMoments(r, u0, &t[0], u1, &t[1], sw.mean_square_weight[i] * sw.input_psd[i][kind], &m);
    }
  }
  return m;
}

}  // namespace railopt::vehicle
