#pragma once
// The checks a resolved scene must pass before any bed is built or any database row
// written: every value in its range and the values against each other, each error
// naming the file, line and key (the key's own line when the file sets it, else its
// section's). The time step is checked against the engine's own limit, computed the
// same way (dem::rayleigh_time of the material at the smallest grain radius, times
// WheelTestParams::max_rayleigh_fraction), so a scene the engine would refuse at
// compile is refused here, before its bed is built.
#include "scene/scene_file.hpp"
#include "study/yaml_doc.hpp"

namespace campaign {

// Throws YamlError (bad input) at the offending key of `root`.
void check_scene(const SceneFile& s, const YamlNode& root);

// The largest time step the engine accepts for the scene's soil: the fraction of the
// Rayleigh time of its smallest grain (dem/scene.cpp's check at compile).
double largest_time_step(const SceneFile& s);

}  // namespace campaign
