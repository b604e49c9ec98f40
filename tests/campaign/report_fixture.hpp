#pragma once
// A study of known rows for the tests of `campaign report` (unit and browser): 2
// amplitudes x 2 wavenumbers x 2 slips on rough profiles, where PAPER.md gives published
// changes (A 19.5 mm, ω_p 32.2 rad/m, slip 0.05; A 6.5 mm, ω_p 16.1, slip 0.05), and the
// flat control of each slip, whose published means it also gives. Of its 10 runs one
// failed (with a log in the work folder), one is pending, one is done without series
// samples, and the rough runs at ω_p 16.1 have drawbar-pull errors (3 N) large enough
// that their changes are within two standard errors of zero; every other change is clear.
#include <filesystem>
#include <fstream>
#include <string>

#include "known_runs.hpp"
#include "store/campaign_store.hpp"
#include "store/series_samples.hpp"

namespace report_fixture {

inline const char* kStudy = R"(study: report_rough
description: Known rows for the report tests <b>& a tag that must stay text</b>
scene:
  experiment: rough_drive
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.5 m, depth: 0.04 m}
  drive: {slip: 0.3, hold: 3 s}
default_preset: default
presets:
  default: {}
  deeper: {bed: {depth: 0.06 m}}
matrix:
  - product: {bed.amplitude: [6.5 mm, 19.5 mm], bed.wavenumber: [16.1, 32.2], drive.slip: [0.05, 0.3]}
  - rows: [{drive.slip: 0.05}, {drive.slip: 0.3}]
)";

inline constexpr int kRuns = 10, kDone = 8;
inline constexpr int kStudyFigures = 7;  // 2 percent-change maps, 2 spreads, profile-period, wheel-path, slip-curve
inline constexpr int kRunFigures = 7;    // the done runs with series samples
inline constexpr const char* kFailure = "a stability guard stopped the run at step 4321: overlap 0.4 d";

struct Files {
  std::filesystem::path dir, study, db, work;
};

// A fresh folder tmp/<name> with the study file, its database and a work folder holding
// the failed run's log (30 lines: "log line 0" ... "log line 29").
inline Files make(const std::string& name) {
  Files f;
  f.dir = std::filesystem::path(WHEELSOIL_TEST_TMP) / name;
  std::filesystem::remove_all(f.dir);
  std::filesystem::create_directories(f.dir);
  f.study = f.dir / "report_rough.yaml";
  f.db = f.dir / "campaign.db";
  f.work = f.dir / "work";
  std::ofstream(f.study) << kStudy;
  const campaign::Study study = campaign::load_study(f.study.string());
  campaign::CampaignStore store = campaign::CampaignStore::open(f.db);
  store.register_study(study);
  for (const campaign::StudyRun& r : study.runs) {
    const double a = r.scene.bed.profile.amplitude, w = r.scene.bed.profile.wavenumber, slip = r.scene.drive.slip;
    const bool rough = a > 0;
    if (rough && std::abs(a - 0.0065) < 1e-9 && std::abs(w - 32.2) < 1e-9 && slip > 0.1) continue;  // pending
    if (rough && std::abs(a - 0.0195) < 1e-9 && std::abs(w - 16.1) < 1e-9 && slip > 0.1) {
      store.mark_started(r.id, campaign::RunStatus::kRunning, 1, "local");
      store.record_failure(r.id, campaign::RunStatus::kFailed, kFailure, 12.0, 11.5);
      std::filesystem::create_directories(f.work / "runs" / r.id);
      std::ofstream log(f.work / "runs" / r.id / "log.txt");
      for (int k = 0; k < 30; ++k) log << "log line " << k << "\n";
      continue;
    }
    campaign::RunOutcome o = known_runs::outcome(20 * slip - 2 + 300 * a, 4 * slip + 100 * a * (slip < 0.1 ? 1 : -1));
    if (rough && w < 20) o.metrics["drawbar_pull"]["std_error"] = 3.0;
    o.metrics["torque"]["std_error"] = 0.01;
    o.cpu_seconds = 100 + 1000 * a + 10 * slip;  // distinct, for sorting
    o.threads = 1;
    o.tracking_ok = true;
    o.tracking_message = "slip held within 0.02";
    o.engine_version = "0.1.0";
    o.git_commit = "abc1234";
    o.host = "testhost";
    o.soil_particles = 1000;
    store.mark_started(r.id, campaign::RunStatus::kRunning, 1, "local");
    store.record_outcome(r.id, o, 50 + 1000 * a);
    if (!rough && slip > 0.1) continue;  // done without series samples
    campaign::Transaction t(store.db());
    campaign::store_series_samples(store.db(), r.id, campaign::downsample(known_runs::synthetic_series(a, w)));
    t.commit();
  }
  return f;
}

}  // namespace report_fixture
