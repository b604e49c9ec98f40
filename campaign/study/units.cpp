#include "study/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace campaign {

namespace {

// value x multiply / divide: dividing by 1000 rather than multiplying by 1e-3 keeps
// "6.5 mm" equal to the literal 0.0065 (both correctly rounded), so ids agree.
struct Unit {
  std::string_view symbol;
  Dimension dimension;
  double multiply, divide;
};

constexpr std::array kUnits{
    Unit{"%", Dimension::kNone, 1, 100},
    Unit{"m", Dimension::kLength, 1, 1},      Unit{"cm", Dimension::kLength, 1, 100},
    Unit{"mm", Dimension::kLength, 1, 1000},  Unit{"s", Dimension::kTime, 1, 1},
    Unit{"ms", Dimension::kTime, 1, 1000},    Unit{"m/s", Dimension::kSpeed, 1, 1},
    Unit{"cm/s", Dimension::kSpeed, 1, 100},  Unit{"mm/s", Dimension::kSpeed, 1, 1000},
    Unit{"rad/s", Dimension::kAngularSpeed, 1, 1},
    Unit{"rpm", Dimension::kAngularSpeed, 2.0 * M_PI, 60},
    Unit{"rad/m", Dimension::kWavenumber, 1, 1},
    Unit{"kg", Dimension::kMass, 1, 1},       Unit{"g", Dimension::kMass, 1, 1000},
    Unit{"Pa", Dimension::kPressure, 1, 1},   Unit{"kPa", Dimension::kPressure, 1000, 1},
};

std::string units_of(Dimension d) {
  std::string list;
  for (const Unit& u : kUnits)
    if (u.dimension == d) list += (list.empty() ? "" : ", ") + std::string(u.symbol);
  return list;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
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
  }
  return "a number";
}

double quantity(const YamlNode& node, Dimension d) {
  const std::string where = node.path().empty() ? "" : "key '" + node.path() + "': ";
  if (!node.is_scalar()) node.fail(where + "expected " + describe(d) + ", got a " + (node.is_map() ? "map" : "sequence"));
  const std::string text = node.as<std::string>();
  const std::string_view s = trim(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data())
    node.fail(where + "expected " + describe(d) + ", got '" + text + "'");
  if (!std::isfinite(value)) node.fail(where + "expected a finite value, got '" + text + "'");
  const std::string_view symbol = trim(std::string_view(end, s.data() + s.size() - end));
  if (symbol.empty()) return value;
  for (const Unit& u : kUnits) {
    if (u.symbol != symbol) continue;
    if (u.dimension != d)
      node.fail(where + "unit '" + std::string(symbol) + "' is not right here: expected " + describe(d));
    return value * u.multiply / u.divide;
  }
  node.fail(where + "unknown unit '" + std::string(symbol) + "': expected " + describe(d));
}

double quantity_or(const YamlNode& parent, std::string_view key, Dimension d, double fallback) {
  const std::optional<YamlNode> child = parent.find(key);
  return child ? quantity(*child, d) : fallback;
}

}  // namespace campaign
