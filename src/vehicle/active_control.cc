#include <railopt/vehicle/active_control.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::vehicle {
namespace {
using units::kTwoPi;

std::string Trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
}  // namespace

bool ControlGains::ChannelUsed(int c) const {
  return !km.row(c).isZero(0.0) || !kc.row(c).isZero(0.0) || !kk.row(c).isZero(0.0);
}

ControlGains LocalController(const LateralMatrices& m, double cv, double ca) {
  ControlGains g;
  for (int k = 0; k < 2; ++k) {
    g.km.row(k) = ca * m.accelerometer[static_cast<size_t>(k)].transpose();
    g.kc.row(k) = cv * m.accelerometer[static_cast<size_t>(k)].transpose();
  }
  return g;
}

bool Actuator::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if ((kind == Kind::kLag1 || kind == Kind::kLag2) &&
      !(bandwidth_hz > 0.0 && std::isfinite(bandwidth_hz)))
    return fail("actuator.bandwidth_hz must be > 0");
  if (kind == Kind::kLag2 && !(damping_ratio > 0.0 && std::isfinite(damping_ratio)))
    return fail("actuator.damping_ratio must be > 0");
  if (kind == Kind::kPneumatic) {
    const auto n = pneumatic.a.rows();
    if (n != pneumatic.a.cols() || pneumatic.b.size() != n || pneumatic.b_y.size() != n ||
        pneumatic.b_v.size() != n || pneumatic.c.size() != n || pneumatic.c_cmd.size() != n ||
        pneumatic.c_area.size() != n || !pneumatic.a.allFinite())
      return fail("pneumatic actuator realization has inconsistent sizes");
  }
  if (conjugated && kind == Kind::kPneumatic)
    return fail("model.conjugated_lag needs a lag (or measured) actuator, not a pneumatic one");
  if (kind == Kind::kMeasured) {
    if (table_hz.size() < 2 || table_magnitude.size() != table_hz.size() ||
        table_phase_rad.size() != table_hz.size())
      return fail("measured actuator response needs >= 2 rows");
    for (size_t i = 0; i < table_hz.size(); ++i) {
      if (!(table_hz[i] > 0.0) || (i > 0 && !(table_hz[i] > table_hz[i - 1])))
        return fail("measured actuator frequencies must be > 0 and increasing");
      if (!(table_magnitude[i] >= 0.0) || !std::isfinite(table_phase_rad[i]))
        return fail("measured actuator magnitude must be >= 0, phase finite");
    }
  }
  return true;
}

std::complex<double> Actuator::Response(double w) const {
  const std::complex<double> causal = CausalResponse(w);
  return conjugated ? std::conj(causal) : causal;
}

std::complex<double> Actuator::CausalResponse(double w) const {
  // The sensor chain's rational form, as in StateSpace (the direct and the
  // modal solves see the same loop).
  return command_filter.Laplace(std::complex<double>(0.0, w)) * OwnResponse(w);
}

std::complex<double> Actuator::OwnResponse(double w) const {
  using C = std::complex<double>;
  switch (kind) {
    case Kind::kIdeal:
      return C(1.0, 0.0);
    case Kind::kPneumatic:  // never conjugated (IsValid refuses it)
      return Laplace(C(0.0, w));
    case Kind::kLag1: {
      const double wb = kTwoPi * bandwidth_hz;  // 1/tau (section 3.3)
      return 1.0 / C(1.0, w / wb);
    }
    case Kind::kLag2: {
      const double wn = kTwoPi * bandwidth_hz;
      return wn * wn / C(wn * wn - w * w, 2.0 * damping_ratio * wn * w);
    }
    case Kind::kMeasured: {
      const double f = w / kTwoPi;
      double mag, ph;
      if (f <= table_hz.front()) {
        mag = table_magnitude.front();
        ph = table_phase_rad.front();
      } else if (f >= table_hz.back()) {
        mag = table_magnitude.back();
        ph = table_phase_rad.back();
      } else {
        size_t i = 1;
        while (table_hz[i] < f) ++i;
        const double t = std::log(f / table_hz[i - 1]) / std::log(table_hz[i] / table_hz[i - 1]);
        mag = table_magnitude[i - 1] + t * (table_magnitude[i] - table_magnitude[i - 1]);
        ph = table_phase_rad[i - 1] + t * (table_phase_rad[i] - table_phase_rad[i - 1]);
      }
      return std::polar(mag, ph);
    }
  }
  return C(1.0, 0.0);
}

std::complex<double> Actuator::Laplace(std::complex<double> s) const {
  RAILOPT_CHECK(rational(), "a measured actuator has no Laplace form");
  const std::complex<double> filter = command_filter.Laplace(s);
  if (kind == Kind::kLag1) return filter / (1.0 + s / (kTwoPi * bandwidth_hz));
  if (kind == Kind::kLag2) {
    const double wn = kTwoPi * bandwidth_hz;
    return filter * wn * wn / (s * s + 2.0 * damping_ratio * wn * s + wn * wn);
  }
  if (kind == Kind::kPneumatic) {
    const auto n = pneumatic.a.rows();
    using Cx = std::complex<double>;
    const Eigen::MatrixXcd z = s * Eigen::MatrixXcd::Identity(n, n) - pneumatic.a.cast<Cx>();
    const Eigen::VectorXcd x = z.partialPivLu().solve(pneumatic.b.cast<Cx>());
    return (pneumatic.c.cast<Cx>() * x)(0) + pneumatic.d;
  }
  return filter;
}

Actuator Actuator::FromCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(SourceLocation{path, 0}, "actuator.file", "cannot open file");
  Actuator act;
  act.kind = Kind::kMeasured;
  std::string line;
  int line_no = 0;
  bool header = false;
  int cf = -1, cm = -1, cp = -1;
  size_t ncol = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(t);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(Trim(c));
    if (!header) {
      header = true;
      ncol = cells.size();
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "frequency_hz") cf = static_cast<int>(i);
        if (cells[i] == "magnitude") cm = static_cast<int>(i);
        if (cells[i] == "phase_deg") cp = static_cast<int>(i);
      }
      if (cf < 0 || cm < 0 || cp < 0)
        throw UserError(SourceLocation{path, line_no}, "actuator.file",
                        "header must name frequency_hz, magnitude, phase_deg");
      continue;
    }
    if (cells.size() != ncol)
      throw UserError(
          SourceLocation{path, line_no}, "actuator.file",
          "expected " + std::to_string(ncol) + " columns, found " + std::to_string(cells.size()));
    auto num = [&](int col) {
      const std::string& s = cells[static_cast<size_t>(col)];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(v))
        throw UserError(SourceLocation{path, line_no}, "actuator.file",
                        "column " + std::to_string(col + 1) + ": not a finite number: '" + s + "'");
      return v;
    };
    act.table_hz.push_back(num(cf));
    act.table_magnitude.push_back(num(cm));
    act.table_phase_rad.push_back(num(cp) * kTwoPi / 360.0);
  }
  std::string why;
  if (!act.IsValid(&why)) throw UserError(SourceLocation{path, line_no}, "actuator.file", why);
  return act;
}

int Actuator::num_states() const {
  if (kind != Kind::kPneumatic) return own_states() + command_filter.states();
  return static_cast<int>(pneumatic.a.rows());
}

int Actuator::own_states() const {
  switch (kind) {
    case Kind::kLag1:
      return 1;
    case Kind::kLag2:
      return 2;
    case Kind::kPneumatic:
      return static_cast<int>(pneumatic.a.rows());
    default:
      return 0;
  }
}

void Actuator::StateSpace(Eigen::MatrixXd* a, Eigen::VectorXd* b, Eigen::RowVectorXd* c,
                          double* d) const {
  if (command_filter.states() == 0 && command_filter.d == 1.0) return OwnStateSpace(a, b, c, d);
  SisoStateSpace own;
  OwnStateSpace(&own.a, &own.b, &own.c, &own.d);
  const SisoStateSpace both = Series(command_filter, own);
  *a = both.a;
  *b = both.b;
  *c = both.c;
  *d = both.d;
}

void Actuator::OwnStateSpace(Eigen::MatrixXd* a, Eigen::VectorXd* b, Eigen::RowVectorXd* c,
                             double* d) const {
  RAILOPT_CHECK(rational(), "a measured actuator has no state-space form");
  const int n = own_states();
  a->setZero(n, n);
  b->setZero(n);
  c->setZero(n);
  *d = 0.0;
  if (kind == Kind::kIdeal) {
    *d = 1.0;
  } else if (kind == Kind::kPneumatic) {
    *a = pneumatic.a;
    *b = pneumatic.b;
    *c = pneumatic.c;
    *d = pneumatic.d;
  } else if (kind == Kind::kLag1) {
    const double wb = kTwoPi * bandwidth_hz;
    (*a)(0, 0) = -wb;
    (*b)(0) = wb;
    (*c)(0) = 1.0;
  } else {
    const double wn = kTwoPi * bandwidth_hz;
    (*a)(0, 1) = 1.0;
    (*a)(1, 0) = -wn * wn;
    (*a)(1, 1) = -2.0 * damping_ratio * wn;
    (*b)(1) = wn * wn;
    (*c)(0) = 1.0;
  }
}

}  // namespace railopt::vehicle

namespace railopt::vehicle {

StrokeCoupledRealization WithCommandFilter(const StrokeCoupledRealization& r,
                                           const SisoStateSpace& f) {
  const int nf = f.states(), na = static_cast<int>(r.a.rows());
  if (nf == 0 && f.d == 1.0) return r;
  // u = c_f x_f + d_f f_i drives the actuator: x_a' = a x_a + b u + ..; every
  // output's direct share of u becomes its share of c_f x_f and of d_f f_i.
  auto pad = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(nf + na);
    out.tail(na) = v;
    return out;
  };
  auto row = [&](const Eigen::RowVectorXd& c, double direct) {
    Eigen::RowVectorXd out(nf + na);
    if (nf > 0) out.head(nf) = direct * f.c;
    out.tail(na) = c;
    return out;
  };
  StrokeCoupledRealization o = r;
  o.a = Eigen::MatrixXd::Zero(nf + na, nf + na);
  if (nf > 0) {
    o.a.topLeftCorner(nf, nf) = f.a;
    o.a.bottomLeftCorner(na, nf) = r.b * f.c;
  }
  o.a.bottomRightCorner(na, na) = r.a;
  o.b = Eigen::VectorXd::Zero(nf + na);
  if (nf > 0) o.b.head(nf) = f.b;
  o.b.tail(na) = r.b * f.d;
  o.b_y = pad(r.b_y);
  o.b_v = pad(r.b_v);
  o.b_flow = pad(r.b_flow);
  o.c = row(r.c, r.d);
  o.c_cmd = row(r.c_cmd, r.d_cmd);
  o.c_area = row(r.c_area, r.d_area);
  o.d = r.d * f.d;
  o.d_cmd = r.d_cmd * f.d;
  o.d_area = r.d_area * f.d;
  o.pressure_state = r.pressure_state + nf;
  o.spool_state = r.spool_state < 0 ? -1 : r.spool_state + nf;
  return o;
}

}  // namespace railopt::vehicle
