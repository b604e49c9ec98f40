#pragma once
// A study file: a base scene, named presets that override it, and a matrix that
// expands into runs (the schema is documented in studies/README.md).
//
//   study: rough_terrain
//   description: ...
//   scene: {experiment: rough_drive, wheel: {type: mer}, bed: {...}, drive: {...}}
//   default_preset: default
//   presets: {paper: {}, default: {bed: {...}}, smoke: {...}}
//   matrix:                      # one block, or a list of blocks whose runs are joined
//     - product: {bed.amplitude: [6.5 mm, 13 mm], drive.slip: [0.05, 0.3]}
//       zip: {bed.wavenumber: [...], bed.phase: [...]}   # equal lengths, taken together
//       rows: [{drive.slip: 0.05}, ...]                 # explicit rows, crossed with the rest
//       set: {bed.amplitude: 0}                          # constants of this block
//       exclude: [{bed.amplitude: 6.5 mm, drive.slip: 0.3}]
//   exclude: [...]               # applies to every block
//   replicates: 4                # each point on 4 beds of different seeds (a preset may set its own)
//
// A run's scene is base <- preset <- block set <- its matrix values (later wins;
// a null value in a preset removes a key, so the scene's default applies).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene_file.hpp"

namespace campaign {

struct StudyRun {
  std::string id;       // run_id(scene): the content hash of its physics
  std::string label;    // its matrix values as written, "bed.amplitude=19.5 mm drive.slip=0.05"
  std::vector<std::pair<std::string, std::string>> matrix_values;  // key, value as written
  SceneFile scene;
  std::string bed_key;  // terra::bed_key: runs with the same key share one bed
  int replicate = 0;    // 0: the point's own bed; k > 0: its bed of another seed (study/replicates.hpp)
};

struct Study {
  std::string name;         // `study:`, or the file's stem
  std::string file;
  std::string description;
  std::string preset;       // the one expanded
  std::vector<std::string> presets;  // all, in file order
  int replicates = 1;                // beds per point: `replicates:` of the preset, else of the file
  std::vector<StudyRun> runs;        // replicate 0 of every point in matrix order, then replicate 1, ...;
                                     // duplicates (same id) merged
  int merged_duplicates = 0;
};

// Expands the study for one preset (the file's default_preset when none is given).
// Throws YamlError naming the file, line and key of anything it cannot accept.
Study load_study(const std::filesystem::path& path, const std::optional<std::string>& preset = {});

// The distinct bed keys of a study's runs, in first-use order, with a run that needs each.
std::vector<std::pair<std::string, const StudyRun*>> study_beds(const Study& study);

}  // namespace campaign
