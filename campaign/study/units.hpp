#pragma once
// Quantities in study and scene files: an SI number (0.0065) or a string with a
// unit ("6.5 mm", "0.3 rad/s", "5 kPa"). Each key expects one dimension, so a unit
// of the wrong kind ("6.5 s" for a length) is an error, and so is an unknown unit.
#include <string>
#include <string_view>

#include "study/yaml_doc.hpp"

namespace campaign {

enum class Dimension {
  kNone,         // slip, ratios, counts: a bare number, or "%"
  kLength,       // m, cm, mm
  kTime,         // s, ms
  kSpeed,        // m/s, mm/s, cm/s
  kAngularSpeed, // rad/s, rpm
  kWavenumber,   // rad/m (the paper's "cycles/m" label is rad/m, PAPER.md §6)
  kMass,         // kg, g
  kPressure,     // Pa, kPa
  kForce,        // N, kN
  kTorque,       // N m
};

// "a length in m (or with a unit: mm, cm, m)"
std::string describe(Dimension d);

// The value in SI; throws YamlError at the node for a malformed number, an
// unknown unit, or a unit of another dimension.
double quantity(const YamlNode& node, Dimension d);

// The value at `key`, or the fallback when the key is absent.
double quantity_or(const YamlNode& parent, std::string_view key, Dimension d, double fallback);

}  // namespace campaign
