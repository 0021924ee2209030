// Ticks, axis ranges and the text of numbers (svg_plot.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "svg_parts.h"
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::svg {
namespace detail {

double TextWidth(const std::string& text, double font_px) {
  // UTF-8: count code points, not bytes.
  size_t points = 0;
  for (unsigned char c : text) points += (c & 0xC0) != 0x80 ? 1 : 0;
  return static_cast<double>(points) * kCharEm * font_px;
}

std::string Num(double v) {
  // Two decimals are ample at screen resolution and keep the SVG small.
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  std::string s = buffer;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string Superscript(int k) {
  static const std::array<const char*, 10> kDigits = {"⁰", "¹", "²", "³", "⁴",
                                                      "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = k < 0 ? "⁻" : "";
  const std::string digits = std::to_string(k < 0 ? -k : k);
  for (char d : digits) out += kDigits[static_cast<size_t>(d - '0')];
  return out;
}

}  // namespace detail
namespace {

using detail::Num;
using detail::Superscript;

// Decimals needed to print multiples of `step` exactly (step > 0).
int DecimalsFor(double step) {
  for (int d = 0; d < 12; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 12;
}

std::string Fixed(double value, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos) return "0";  // no "-0.00"
  return s;
}

// A power of ten times a mantissa m in {1..9}, as printed on a log axis: plain
// decimals unless the axis reaches beyond 10^-3..10^4 (`powers`), then every
// label is a power of ten so that one axis never mixes the two styles.
std::string LogLabel(double mantissa, int k, bool powers) {
  if (!powers) {
    return Fixed(mantissa * std::pow(10.0, k), k < 0 ? -k : 0);
  }
  const std::string power = "10" + Superscript(k);
  if (mantissa == 1.0) return power;
  return Fixed(mantissa, 0) + "×" + power;
}

}  // namespace

double NiceNumber(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice;
  if (round) {
    if (fraction < 1.5) {
      nice = 1.0;
    } else if (fraction < 2.25) {
      nice = 2.0;
    } else if (fraction < 3.5) {
      nice = 2.5;
    } else if (fraction < 7.5) {
      nice = 5.0;
    } else {
      nice = 10.0;
    }
  } else {
    if (fraction <= 1.0) {
      nice = 1.0;
    } else if (fraction <= 2.0) {
      nice = 2.0;
    } else if (fraction <= 2.5) {
      nice = 2.5;
    } else if (fraction <= 5.0) {
      nice = 5.0;
    } else {
      nice = 10.0;
    }
  }
  return nice * std::pow(10.0, exponent);
}

Ticks LinearTicks(double lo, double hi, int target) {
  Ticks ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  target = std::max(target, 2);
  const double step = NiceNumber((hi - lo) / static_cast<double>(target - 1), true);
  const double first = std::ceil(lo / step - 1e-9) * step;
  const double magnitude = std::max(std::fabs(lo), std::fabs(hi));
  // Large or tiny numbers: mantissas on the ticks, the power of ten on the axis.
  if (magnitude >= 1e5 || magnitude < 1e-3) {
    ticks.exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  }
  const double factor = std::pow(10.0, -ticks.exponent);
  const int decimals = DecimalsFor(step * factor);
  for (int i = 0;; ++i) {
    double v = first + step * static_cast<double>(i);
    if (v > hi + 1e-9 * step) break;
    if (std::fabs(v) < 1e-9 * step) v = 0.0;
    ticks.major.push_back(v);
    ticks.labels.push_back(Fixed(v * factor, decimals));
    if (i > 1000) break;  // cannot happen with a nice step; a guard
  }
  // Minor ticks: halfway, as a light grid aid.
  for (int i = -1; i < static_cast<int>(ticks.major.size()); ++i) {
    const double v = first + step * (static_cast<double>(i) + 0.5);
    if (v >= lo && v <= hi) ticks.minor.push_back(v);
  }
  return ticks;
}

Ticks LogTicks(double lo, double hi) {
  Ticks ticks;
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) return ticks;
  const int k_lo = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int k_hi = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const double decades = std::log10(hi) - std::log10(lo);
  const bool powers = k_lo < -3 || k_hi > 4;
  const int decade_step = decades > 8.0 ? static_cast<int>(std::ceil(decades / 8.0)) : 1;
  auto inside = [&](double v) { return v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9); };
  // The fewest labelled mantissas that still give at least three labels.
  const std::vector<std::vector<int>> choices = {{1}, {1, 2, 5}, {1, 2, 3, 4, 5, 6, 7, 8, 9}};
  std::vector<int> labelled = choices.back();
  for (const auto& choice : choices) {
    int count = 0;
    for (int k = k_lo; k <= k_hi; ++k) {
      if ((k - k_lo) % decade_step != 0 && choice.size() == 1) continue;
      for (int m : choice) count += inside(m * std::pow(10.0, k)) ? 1 : 0;
    }
    if (count >= 3 || (decade_step > 1 && count >= 2)) {
      labelled = choice;
      break;
    }
  }
  for (int k = k_lo; k <= k_hi; ++k) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, k);
      if (!inside(v)) continue;
      const bool is_label = std::find(labelled.begin(), labelled.end(), m) != labelled.end() &&
                            (m != 1 || labelled.size() > 1 || (k - k_lo) % decade_step == 0);
      if (is_label) {
        ticks.major.push_back(v);
        ticks.labels.push_back(LogLabel(static_cast<double>(m), k, powers));
      } else if (decades <= 8.0 || m == 1) {
        ticks.minor.push_back(v);
      }
    }
  }
  return ticks;
}

std::pair<double, double> AxisRange(double lo, double hi, Scale scale) {
  if (scale == Scale::kLog) {
    if (!(lo > 0.0) || !(hi > 0.0)) return {1.0, 10.0};
    if (hi <= lo) {
      lo /= 1.5;
      hi *= 1.5;
    }
    const double span = std::log10(hi) - std::log10(lo);
    const double d_lo = std::floor(std::log10(lo) + 1e-9);
    const double d_hi = std::ceil(std::log10(hi) - 1e-9);
    if (d_hi - d_lo <= 2.0 * span + 1e-9) return {std::pow(10.0, d_lo), std::pow(10.0, d_hi)};
    const double pad = 0.05;
    return {lo / std::pow(10.0, pad), hi * std::pow(10.0, pad)};
  }
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi <= lo) {
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::fabs(lo);
    lo -= half;
    hi += half;
  }
  const double step = NiceNumber((hi - lo) / 5.0, true);
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

std::string FormatTick(double value, double step) {
  if (!std::isfinite(value)) return "n/a";
  if (step > 0.0) return Fixed(value, DecimalsFor(step));
  return Num(value);
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const std::string& PaletteColor(size_t index) {
  static const std::array<std::string, 8> kPalette = {"#0072B2", "#D55E00", "#009E73", "#E69F00",
                                                      "#CC79A7", "#56B4E9", "#B8A000", "#000000"};
  return kPalette[index % kPalette.size()];
}

}  // namespace railopt::runner::svg
