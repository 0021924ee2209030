#include <railopt/vehicle/sensor_chain.h>

#include <cmath>
#include <vector>

#include <railopt/core/units.h>

namespace railopt::vehicle {
namespace {

using Cx = std::complex<double>;

// The controllable canonical form of num(x) / den(x), both in ascending
// powers, deg num <= deg den = n, den monic after normalization. In the time
// scale x = s T (so that the coefficients stay of order 1): x' = A x + B u
// in that scale becomes A / T, B / T in seconds.
SisoStateSpace Canonical(std::vector<double> num, std::vector<double> den, double time_scale_s) {
  const int n = static_cast<int>(den.size()) - 1;
  const double lead = den.back();
  for (double& v : den) v /= lead;
  for (double& v : num) v /= lead;
  num.resize(static_cast<size_t>(n) + 1, 0.0);
  SisoStateSpace ss;
  ss.a = Eigen::MatrixXd::Zero(n, n);
  ss.b = Eigen::VectorXd::Zero(n);
  ss.c = Eigen::RowVectorXd::Zero(n);
  ss.d = num[static_cast<size_t>(n)];
  for (int i = 0; i + 1 < n; ++i) ss.a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    ss.a(n - 1, i) = -den[static_cast<size_t>(i)];
    ss.c(i) = num[static_cast<size_t>(i)] - ss.d * den[static_cast<size_t>(i)];
  }
  if (n > 0) ss.b(n - 1) = 1.0;
  ss.a /= time_scale_s;
  ss.b /= time_scale_s;
  return ss;
}

// Denominator of the [n/n] Pade approximant of exp(-x), ascending powers:
// d_k = (2n - k)! n! / ((2n)! k! (n - k)!); the numerator is d(-x).
std::vector<double> PadeDenominator(int n) {
  std::vector<double> d{1.0};
  for (int k = 1; k <= n; ++k)
    d.push_back(d.back() * (n - k + 1) / (static_cast<double>(k) * (2 * n - k + 1)));
  return d;
}

SisoStateSpace Identity() {
  SisoStateSpace ss;
  ss.a.resize(0, 0);
  ss.b.resize(0);
  ss.c.resize(0);
  ss.d = 1.0;
  return ss;
}

}  // namespace

bool SensorChain::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(filter_hz >= 0.0)) return fail("sensor filter frequency must be >= 0 Hz");
  if (filter_order < 1 || filter_order > 8) return fail("sensor filter order must be 1..8");
  if (!(sample_hz >= 0.0)) return fail("controller sampling rate must be >= 0 Hz");
  if (!(delay_s >= 0.0)) return fail("controller delay must be >= 0 s");
  return true;
}

Cx SensorChain::Response(double w) const {
  Cx s(0.0, w), r = 1.0;
  if (filter_hz > 0.0) {
    const double wf = units::kTwoPi * filter_hz;
    // B_n(x) = prod -p_k / (x - p_k) over the poles p_k on the unit circle
    // (unit gain at DC).
    for (int k = 1; k <= filter_order; ++k) {
      const Cx pole =
          std::polar(1.0, units::kPi * (2.0 * k + filter_order - 1) / (2.0 * filter_order));
      r *= -pole / (s / wf - pole);
    }
  }
  if (sample_hz > 0.0 && w > 0.0) {
    const double t = 1.0 / sample_hz;
    r *= (1.0 - std::exp(-s * t)) / (s * t);
  }
  if (delay_s > 0.0) r *= std::exp(-s * delay_s);
  return r;
}

Cx SisoStateSpace::Laplace(Cx s) const {
  if (states() == 0) return d;
  const Eigen::MatrixXcd z = s * Eigen::MatrixXcd::Identity(states(), states()) - a.cast<Cx>();
  return (c.cast<Cx>() * z.partialPivLu().solve(b.cast<Cx>()))(0) + d;
}

SisoStateSpace Series(const SisoStateSpace& p, const SisoStateSpace& q) {
  // [x_p; x_q]' = [a_p 0; b_q c_p a_q] [x_p; x_q] + [b_p; b_q d_p] u,
  // y = [d_q c_p  c_q] x + d_q d_p u.
  const int np = p.states(), nq = q.states();
  SisoStateSpace r;
  r.a = Eigen::MatrixXd::Zero(np + nq, np + nq);
  r.b = Eigen::VectorXd::Zero(np + nq);
  r.c = Eigen::RowVectorXd::Zero(np + nq);
  if (np > 0) {
    r.a.topLeftCorner(np, np) = p.a;
    r.b.head(np) = p.b;
    r.c.head(np) = q.d * p.c;
  }
  if (nq > 0) {
    r.a.bottomRightCorner(nq, nq) = q.a;
    r.b.tail(nq) = q.b * p.d;
    r.c.tail(nq) = q.c;
    if (np > 0) r.a.bottomLeftCorner(nq, np) = q.b * p.c;
  }
  r.d = q.d * p.d;
  return r;
}

SisoStateSpace ButterworthFilter(int order, double wf) {
  // Sections in the time scale x = s / w_f: (x^2 + 2 sin(theta_k) x + 1) per
  // conjugate pair, x + 1 for the real pole of an odd order.
  SisoStateSpace ss = Identity();
  for (int k = 1; 2 * k <= order; ++k) {
    const double theta = units::kPi * (2.0 * k - 1) / (2.0 * order);
    ss = Series(ss, Canonical({1.0}, {1.0, 2.0 * std::sin(theta), 1.0}, 1.0 / wf));
  }
  if (order % 2 == 1) ss = Series(ss, Canonical({1.0}, {1.0, 1.0}, 1.0 / wf));
  return ss;
}

SisoStateSpace PadeDelay(int order, double delay_s) {
  const std::vector<double> den = PadeDenominator(order);
  std::vector<double> num = den;
  for (size_t k = 1; k < num.size(); k += 2) num[k] = -num[k];
  return Canonical(num, den, delay_s);
}

SisoStateSpace PadeHold(int order, double period_s) {
  // (1 - d(-x) / d(x)) / x = (d(x) - d(-x)) / (x d(x)) = 2 sum_odd d_k x^(k-1) / d(x).
  const std::vector<double> den = PadeDenominator(order);
  std::vector<double> num(den.size() - 1, 0.0);
  for (size_t k = 1; k < den.size(); k += 2) num[k - 1] = 2.0 * den[k];
  return Canonical(num, den, period_s);
}

SisoStateSpace RealizeSensorChain(const SensorChain& chain) {
  SisoStateSpace ss = Identity();
  if (chain.filter_hz > 0.0)
    ss = Series(ss, ButterworthFilter(chain.filter_order, units::kTwoPi * chain.filter_hz));
  if (chain.sample_hz > 0.0) ss = Series(ss, PadeHold(kPadeOrder, 1.0 / chain.sample_hz));
  if (chain.delay_s > 0.0) ss = Series(ss, PadeDelay(kPadeOrder, chain.delay_s));
  return ss;
}

}  // namespace railopt::vehicle
