#include "run/work_plan.hpp"

#include <map>

#include "common/atomic_file.hpp"
#include "run/run_scene.hpp"

namespace campaign {

bool bed_cached(const std::filesystem::path& beds_dir, const StudyRun& run) {
  return std::filesystem::exists(bed_path(beds_dir, run.scene));
}

namespace {

// replaced whole: another campaign's bed job may be reading the old one
std::filesystem::path write_scene(const std::filesystem::path& path, const SceneFile& scene) {
  std::filesystem::create_directories(path.parent_path());
  wheelsoil::write_file_atomically(path, resolved_scene_yaml(scene));
  return path;
}

}  // namespace

std::filesystem::path write_run_scene(const std::filesystem::path& work_dir, const StudyRun& run) {
  return write_scene(work_dir / "runs" / run.id / "scene.yaml", run.scene);
}

std::filesystem::path write_bed_scene(const std::filesystem::path& work_dir, const StudyRun& run) {
  return write_scene(work_dir / "beds" / (run.bed_key + ".scene.yaml"), run.scene);
}

WorkPlan plan_work(const Study& study, const std::vector<size_t>& runs, const std::filesystem::path& beds_dir) {
  WorkPlan plan;
  plan.runs = runs;
  std::map<std::string, size_t> index;  // bed key -> position in plan.beds
  for (size_t i : runs) {
    const StudyRun& r = study.runs[i];
    auto [it, fresh] = index.try_emplace(r.bed_key, plan.beds.size());
    if (fresh) plan.beds.push_back({r.bed_key, i, {}, bed_cached(beds_dir, r)});
    plan.beds[it->second].runs.push_back(i);
  }
  return plan;
}

}  // namespace campaign
