#include "study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <memory>
#include <unordered_set>

#include "study/replicates.hpp"
#include "terra/bed_file.hpp"

namespace campaign {

namespace {

// One value a layer sets: "bed.amplitude" -> its node (null: remove the key).
using Overrides = std::vector<std::pair<std::string, YamlNode>>;

void set(Overrides& layer, const std::string& path, const YamlNode& value) {
  for (auto& [p, v] : layer)
    if (p == path) {
      v = value;
      return;
    }
  layer.emplace_back(path, value);
}

void check_path(const YamlNode& at, const std::string& path) {
  if (!is_scene_key(path))
    at.fail("'" + path + "' is not a scene value (expected section.key, e.g. bed.amplitude or drive.slip; "
            "see campaign/scene/scene_file.hpp)");
}

// A scene-shaped map ({experiment: ..., bed: {amplitude: ...}}) as one layer. A
// preset's map may also say how many replicates it runs (read by preset_replicates).
enum class Layer { kScene, kPreset };
Overrides scene_layer(const YamlNode& scene, Layer kind = Layer::kScene) {
  Overrides layer;
  if (scene.is_null()) return layer;
  if (!scene.is_map()) scene.fail("expected a map of scene sections (wheel, bed, drive, outputs)");
  for (const auto& [section, node] : scene.entries()) {
    if (kind == Layer::kPreset && section == "replicates") {
      (void)replicate_count(node);
      continue;
    }
    if (section == "experiment") {
      layer.emplace_back(section, node);
      continue;
    }
    if (!node.is_map()) {
      check_path(node, section + ".?");
      node.fail("expected a map of " + section + " values");
    }
    for (const auto& [key, value] : node.entries()) {
      const std::string path = section + "." + key;
      check_path(value, path);
      layer.emplace_back(path, value);
    }
  }
  return layer;
}

// A map of dotted keys ({bed.amplitude: 6.5 mm}) as one layer.
Overrides dotted_layer(const YamlNode& map) {
  if (!map.is_map()) map.fail("expected a map of scene values (bed.amplitude: 6.5 mm, ...)");
  Overrides layer;
  for (const auto& [path, value] : map.entries()) {
    check_path(value, path);
    if (!value.is_scalar()) value.fail("expected a single value");
    layer.emplace_back(path, value);
  }
  return layer;
}

// The scene of base <- layers, read by the same code as a scene file, so every
// value keeps its own line and column. The scene is an assembled map of the layers'
// own nodes (YamlNode::assembled): nothing is copied, so each run costs the same.
SceneFile resolve_scene(const YamlNode& where, const Overrides& merged) {
  const auto file = std::make_shared<const std::string>(where.file());
  std::vector<std::pair<std::string, YamlNode>> root;
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, YamlNode>>>> sections;
  for (const auto& [path, value] : merged) {
    if (value.is_null()) continue;  // removed by a preset
    const auto dot = path.find('.');
    if (dot == std::string::npos) {
      root.emplace_back(path, value.renamed(path));
      continue;
    }
    const std::string section = path.substr(0, dot);
    auto it = std::find_if(sections.begin(), sections.end(), [&](const auto& s) { return s.first == section; });
    if (it == sections.end()) it = sections.insert(sections.end(), {section, {}});
    it->second.emplace_back(path.substr(dot + 1), value.renamed(path));
  }
  // a section is placed where its first value is (a check across its keys fails there)
  for (auto& [name, entries] : sections) {
    const YAML::Mark first = entries.front().second.mark();
    root.emplace_back(name, YamlNode::assembled(std::move(entries), file, name, first));
  }
  return load_scene(YamlNode::assembled(std::move(root), file, ""));
}

// resolve_scene, with errors that a check across keys raised on a section or the
// root (which a study assembles, so it has no line) placed at `where`, and every
// error saying which run it is about.
SceneFile resolve(const YamlNode& where, const Overrides& merged, const std::string& run = "") {
  try {
    return resolve_scene(where, merged);
  } catch (const YamlError& e) {
    const bool unplaced = e.line() <= 1 && e.column() <= 1;
    const std::string context = run.empty() ? "" : " (run " + run + ")";
    throw YamlError(e.file(), unplaced ? where.line() : e.line(), unplaced ? where.column() : e.column(),
                    e.message() + context);
  }
}

Overrides merge(Overrides base, const Overrides& layer) {
  for (const auto& [path, value] : layer) set(base, path, value);
  return base;
}

// Above this many runs a study is refused before it is expanded: a study that large is
// a matrix written by mistake, or a campaign for several study files.
constexpr std::size_t kMaxStudyRuns = 100000;

// How many combinations a block makes, counted from its lists (none expanded), with
// the count capped so that a 10^6 x 10^6 product cannot overflow.
std::size_t combination_count(const YamlNode& block) {
  std::size_t n = 1;
  const auto times = [&n](std::size_t k) { n = k == 0 ? 0 : std::min(n * k, kMaxStudyRuns * 1000); };
  if (const auto product = block.find("product"); product && product->is_map())
    for (const auto& [path, values] : product->entries()) times(values.is_sequence() ? values.size() : 1);
  if (const auto zip = block.find("zip"); zip && zip->is_map() && zip->size() > 0)
    times(zip->entries().front().second.is_sequence() ? zip->entries().front().second.size() : 1);
  if (const auto rows = block.find("rows"); rows && rows->is_sequence()) times(rows->size());
  return n;
}

void check_not_empty(const YamlNode& block, std::string_view key) {
  const std::optional<YamlNode> part = block.find(key);
  if (part && part->size() == 0 && !part->is_scalar())
    part->fail("'" + std::string(key) + "' is empty: give its values, or leave the key out");
  if (part && !(key == "rows" ? part->is_sequence() : part->is_map()))
    part->fail(key == "rows" ? "expected a list of rows (maps of scene values)"
                             : "expected a map of scene keys to lists of values");
}

struct Combination {
  Overrides values;
  std::vector<std::pair<std::string, std::string>> written;
};

// product x zip x rows of one block, in document order (the last key varies fastest).
std::vector<Combination> combinations(const YamlNode& block) {
  std::vector<Combination> out{{}};
  const auto cross = [&out](const std::vector<Overrides>& options) {
    std::vector<Combination> next;
    for (const Combination& c : out)
      for (const Overrides& o : options) {
        Combination n = c;
        for (const auto& [path, value] : o) {
          set(n.values, path, value);
          n.written.emplace_back(path, value.as<std::string>());
        }
        next.push_back(std::move(n));
      }
    out = std::move(next);
  };
  if (const auto product = block.find("product")) {
    for (const auto& [path, values] : product->entries()) {
      check_path(values, path);
      if (!values.is_sequence() || values.size() == 0) values.fail("expected a non-empty list of values");
      std::vector<Overrides> options;
      for (const YamlNode& v : values.items()) options.push_back({{path, v}});
      cross(options);
    }
  }
  if (const auto zip = block.find("zip")) {
    std::vector<Overrides> tuples;
    std::size_t length = 0;
    for (const auto& [path, values] : zip->entries()) {
      check_path(values, path);
      if (!values.is_sequence() || values.size() == 0) values.fail("expected a non-empty list of values");
      if (tuples.empty()) {
        length = values.size();
        tuples.resize(length);
      } else if (values.size() != length) {
        values.fail("zip lists must have equal lengths: this one has " + std::to_string(values.size()) +
                    ", the first " + std::to_string(length));
      }
      for (std::size_t k = 0; k < length; ++k) tuples[k].emplace_back(path, values.at(k));
    }
    if (!tuples.empty()) cross(tuples);
  }
  if (const auto rows = block.find("rows")) {
    if (!rows->is_sequence()) rows->fail("expected a list of rows (maps of scene values)");
    std::vector<Overrides> options;
    for (const YamlNode& row : rows->items()) options.push_back(dotted_layer(row));
    if (!options.empty()) cross(options);
  }
  return out;
}

std::optional<std::string> field(const SceneFile& s, const std::string& path) {
  for (const auto& [key, value] : physics_fields(s))
    if (key == path) return value;
  return std::nullopt;
}

// An exclude entry matches a run when the run sets every key of the entry (in its
// base, preset, block or row) to the same value, compared after units are resolved.
// `matched` counts, per entry, the runs it removed (an entry that removes none is an error).
bool excluded(const YamlNode& where, const Overrides& run, const SceneFile& scene, const YamlNode& excludes,
              std::vector<int>& matched) {
  if (!excludes.is_sequence()) excludes.fail("expected a list of maps of scene values");
  matched.resize(excludes.size());
  std::size_t index = 0;
  for (const YamlNode& entry : excludes.items()) {
    const std::size_t k = index++;
    bool all = true;
    for (const auto& [path, value] : dotted_layer(entry)) {
      const auto mine = std::find_if(run.begin(), run.end(), [&key = path](const auto& kv) { return kv.first == key; });
      if (mine == run.end() || mine->second.is_null()) {
        all = false;
      } else if (const auto resolved = field(scene, path)) {
        try {
          all = field(resolve(where, merge(run, {{path, value}})), path) == resolved;
        } catch (const YamlError&) {
          all = false;  // the entry's value cannot stand in this run: it is not this run
        }
      } else {
        all = mine->second.as<std::string>() == value.as<std::string>();  // not a physics field
      }
      if (!all) break;
    }
    if (all) {
      ++matched[k];
      return true;
    }
  }
  return false;
}

void check_all_matched(const YamlNode& excludes, const std::vector<int>& matched) {
  for (std::size_t k = 0; k < matched.size(); ++k)
    if (matched[k] == 0)
      excludes.at(k).fail("this exclude entry matches no run of the matrix (a typo in a key or value?)");
}

// The preset's `replicates:`, else the file's, else 1.
int preset_replicates(const YamlNode& root, const std::optional<YamlNode>& preset) {
  const int file_wide = root.has("replicates") ? replicate_count(root.at("replicates")) : 1;  // checked either way
  if (preset && preset->is_map() && preset->has("replicates")) return replicate_count(preset->at("replicates"));
  return file_wide;
}

// Replicates 1 .. n-1 of every point, after all the points, so replicate 0 of each keeps
// its place (and an interrupted campaign has every point once before it has any twice).
void add_replicates(Study& study, std::unordered_set<std::string>& ids) {
  const std::size_t points = study.runs.size();
  for (int k = 1; k < study.replicates; ++k)
    for (std::size_t p = 0; p < points; ++p) {
      StudyRun r = replicate_of(study.runs[p], k);
      if (ids.insert(r.id).second) study.runs.push_back(std::move(r));
      else ++study.merged_duplicates;
    }
}

}  // namespace

Study load_study(const std::filesystem::path& path, const std::optional<std::string>& wanted) {
  const YamlDoc doc = load_yaml_file(path);
  const YamlNode root = doc.root();
  if (!root.is_map()) root.fail("a study file is a map with at least 'scene'");
  root.check_keys({"study", "description", "scene", "default_preset", "presets", "matrix", "exclude", "replicates"});
  Study study;
  study.file = path.string();
  study.name = root.optional<std::string>("study", path.stem().string());
  study.description = root.optional<std::string>("description", "");
  const Overrides base = scene_layer(root.at("scene"));

  // the preset: the one asked for, else the file's default
  Overrides preset;
  const std::optional<YamlNode> presets = root.find("presets");
  if (presets) {
    if (!presets->is_map()) presets->fail("expected a map of named presets");
    for (const auto& [name, node] : presets->entries()) {
      study.presets.push_back(name);
      (void)scene_layer(node, Layer::kPreset);  // every preset's keys are checked, not only the one run
    }
  }
  study.preset = wanted ? *wanted : root.optional<std::string>("default_preset", "base");
  if (study.preset != "base" || wanted) {
    if (!presets || !presets->has(study.preset)) {
      std::string known;
      for (const auto& p : study.presets) known += (known.empty() ? "" : ", ") + p;
      const std::string message = "no preset '" + study.preset + "' in " + study.file +
                                  " (presets: " + (known.empty() ? "none" : known) + ")";
      if (!wanted && root.has("default_preset")) root.at("default_preset").fail(message);
      throw YamlError(study.file, 0, 0, message);
    }
    preset = scene_layer(presets->at(study.preset), Layer::kPreset);
  }
  study.replicates =
      preset_replicates(root, presets && presets->has(study.preset) ? presets->find(study.preset) : std::nullopt);
  const Overrides scene = merge(base, preset);

  // the matrix: one block or a list of blocks
  std::vector<YamlNode> blocks;
  if (const auto matrix = root.find("matrix")) {
    if (matrix->is_sequence()) blocks = matrix->items();
    else blocks.push_back(*matrix);
  }
  const std::optional<YamlNode> global_exclude = root.find("exclude");
  std::unordered_set<std::string> ids;
  if (blocks.empty()) {
    const SceneFile s = resolve(root.at("scene"), scene, "of preset " + study.preset);
    study.runs.push_back({run_id(s), "(the study's one run)", {}, s, terra::bed_key(s.block, s.bed)});
    ids.insert(study.runs.back().id);
    add_replicates(study, ids);
    return study;
  }
  std::size_t planned = 0;
  for (const YamlNode& block : blocks) {
    if (!block.is_map()) block.fail("a matrix block is a map of product, zip, rows, set and exclude");
    block.check_keys({"product", "zip", "rows", "set", "exclude"});
    for (const std::string_view key : {"product", "zip", "rows"}) check_not_empty(block, key);
    planned += combination_count(block);
    if (planned > kMaxStudyRuns)
      block.fail(fmt::format("the matrix makes more than {} runs (this block alone {}); the limit is {}: split "
                             "the study, or narrow its lists", std::min(planned, kMaxStudyRuns * 1000),
                             combination_count(block), kMaxStudyRuns));
  }
  std::vector<int> global_matched;
  for (const YamlNode& block : blocks) {
    std::unordered_set<std::string> labels;  // a label is its block's values (two blocks may share rows)
    const Overrides constants = block.has("set") ? dotted_layer(block.at("set")) : Overrides{};
    std::vector<int> block_matched;
    for (const Combination& c : combinations(block)) {
      const Overrides run = merge(merge(scene, constants), c.values);
      std::string label;
      for (const auto& [k, v] : c.written) label += (label.empty() ? "" : " ") + k + "=" + v;
      const SceneFile s = resolve(block, run, "'" + label + "' of preset " + study.preset);
      const std::string id = run_id(s);
      // both are tried, so each entry's count is true
      const bool by_block = block.has("exclude") && excluded(block, run, s, block.at("exclude"), block_matched);
      const bool by_study = global_exclude && excluded(block, run, s, *global_exclude, global_matched);
      if (by_block || by_study) continue;
      if (!label.empty() && !labels.insert(label).second)
        block.fail("the run '" + label + "' is listed twice (the same matrix values in two places)");
      if (!ids.insert(id).second) {
        ++study.merged_duplicates;  // same physics under another label (e.g. flat beds of every wavenumber)
        continue;
      }
      study.runs.push_back({id, label, c.written, s, terra::bed_key(s.block, s.bed)});
    }
    if (block.has("exclude")) check_all_matched(block.at("exclude"), block_matched);
  }
  if (global_exclude) check_all_matched(*global_exclude, global_matched);
  add_replicates(study, ids);
  return study;
}

std::vector<std::pair<std::string, const StudyRun*>> study_beds(const Study& study) {
  std::vector<std::pair<std::string, const StudyRun*>> beds;
  std::unordered_set<std::string> seen;
  for (const StudyRun& r : study.runs)
    if (seen.insert(r.bed_key).second) beds.emplace_back(r.bed_key, &r);
  return beds;
}

}  // namespace campaign
