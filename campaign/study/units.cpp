#include "study/units.hpp"

#include <array>
#include <charconv>
#include <cctype>
#include <cmath>
#include <string>
#include <system_error>

namespace campaign {

namespace {

// A unit is a power of ten (exact: "1.1 cm" is parsed as the text 1.1e-2, so it equals
// the literal 0.011 bit for bit, and ids agree), or, for rpm, a factor.
struct Unit {
  std::string_view symbol;
  Dimension dimension;
  int exponent;
  double factor = 1.0;
};

constexpr std::array kUnits{
    Unit{"%", Dimension::kNone, -2},
    Unit{"m", Dimension::kLength, 0},      Unit{"cm", Dimension::kLength, -2},
    Unit{"mm", Dimension::kLength, -3},    Unit{"s", Dimension::kTime, 0},
    Unit{"ms", Dimension::kTime, -3},      Unit{"m/s", Dimension::kSpeed, 0},
    Unit{"cm/s", Dimension::kSpeed, -2},   Unit{"mm/s", Dimension::kSpeed, -3},
    Unit{"rad/s", Dimension::kAngularSpeed, 0},
    Unit{"rpm", Dimension::kAngularSpeed, 0, 2.0 * M_PI / 60.0},
    Unit{"rad/m", Dimension::kWavenumber, 0},
    Unit{"kg", Dimension::kMass, 0},       Unit{"g", Dimension::kMass, -3},
    Unit{"Pa", Dimension::kPressure, 0},   Unit{"kPa", Dimension::kPressure, 3},
    Unit{"N", Dimension::kForce, 0},       Unit{"kN", Dimension::kForce, 3},
    Unit{"N m", Dimension::kTorque, 0},
};

// The number in `text` times 10^shift, rounded once.
bool parse_scaled(std::string_view text, int shift, double& value) {
  std::string mantissa(text);
  int exponent = 0;
  if (const auto e = mantissa.find_first_of("eE"); e != std::string::npos) {
    const std::string_view exp_text = std::string_view(mantissa).substr(e + 1);
    const auto [p, ec] = std::from_chars(exp_text.data() + (exp_text.starts_with('+') ? 1 : 0),
                                         exp_text.data() + exp_text.size(), exponent);
    if (ec != std::errc() || p != exp_text.data() + exp_text.size()) return false;
    mantissa.resize(e);
  }
  const std::string scaled = mantissa + "e" + std::to_string(exponent + shift);
  const auto [p, ec] = std::from_chars(scaled.data(), scaled.data() + scaled.size(), value);
  return ec == std::errc() && p == scaled.data() + scaled.size();
}

std::string units_of(Dimension d) {
  std::string list;
  for (const Unit& u : kUnits)
    if (u.dimension == d) list += (list.empty() ? "" : ", ") + std::string(u.symbol);
  return list;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string describe(Dimension d) {
  switch (d) {
    case Dimension::kNone: return "a number (or a percentage, '5 %')";
    case Dimension::kLength: return "a length in m (or with a unit: " + units_of(d) + ")";
    case Dimension::kTime: return "a time in s (or with a unit: " + units_of(d) + ")";
    case Dimension::kSpeed: return "a speed in m/s (or with a unit: " + units_of(d) + ")";
    case Dimension::kAngularSpeed: return "an angular speed in rad/s (or with a unit: " + units_of(d) + ")";
    case Dimension::kWavenumber: return "a wavenumber in rad/m (or with a unit: " + units_of(d) + ")";
    case Dimension::kMass: return "a mass in kg (or with a unit: " + units_of(d) + ")";
    case Dimension::kPressure: return "a pressure in Pa (or with a unit: " + units_of(d) + ")";
    case Dimension::kForce: return "a force in N (or with a unit: " + units_of(d) + ")";
    case Dimension::kTorque: return "a torque in N m (or with a unit: " + units_of(d) + ")";
  }
  return "a number";
}

double quantity(const YamlNode& node, Dimension d) {
  const std::string where = node.path().empty() ? "" : "key '" + node.path() + "': ";
  if (!node.is_scalar()) node.fail(where + "expected " + describe(d) + ", got a " + (node.is_map() ? "map" : "sequence"));
  const std::string text = node.as<std::string>();
  std::string_view s = trim(text);
  if (s.starts_with('+')) s.remove_prefix(1);
  // the number: everything up to the first character that cannot be part of one
  size_t end = 0;
  while (end < s.size() && (std::isdigit(static_cast<unsigned char>(s[end])) || s[end] == '.' || s[end] == '-' ||
                            ((s[end] == 'e' || s[end] == 'E') && end > 0 && end + 1 < s.size() &&
                             (std::isdigit(static_cast<unsigned char>(s[end + 1])) || s[end + 1] == '-' ||
                              s[end + 1] == '+')) ||
                            (s[end] == '+' && end > 0 && (s[end - 1] == 'e' || s[end - 1] == 'E'))))
    ++end;
  const std::string_view number = s.substr(0, end), symbol = trim(s.substr(end));
  if (number.empty()) node.fail(where + "expected " + describe(d) + ", got '" + text + "'");
  const Unit* unit = nullptr;
  if (!symbol.empty()) {
    for (const Unit& u : kUnits)
      if (u.symbol == symbol) unit = &u;
    if (!unit) node.fail(where + "unknown unit '" + std::string(symbol) + "': expected " + describe(d));
    if (unit->dimension != d)
      node.fail(where + "unit '" + std::string(symbol) + "' is not right here: expected " + describe(d));
  }
  double value = 0.0;
  if (number.empty() || !parse_scaled(number, unit ? unit->exponent : 0, value))
    node.fail(where + "expected " + describe(d) + ", got '" + text + "'");
  if (!std::isfinite(value)) node.fail(where + "expected a finite value, got '" + text + "'");
  if (unit) value *= unit->factor;
  return value == 0.0 ? 0.0 : value;  // -0 is 0: one value, one id
}

double quantity_or(const YamlNode& parent, std::string_view key, Dimension d, double fallback) {
  const std::optional<YamlNode> child = parent.find(key);
  return child ? quantity(*child, d) : fallback;
}

}  // namespace campaign
