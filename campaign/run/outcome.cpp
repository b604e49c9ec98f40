#include "run/outcome.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/checksum.hpp"
#include "common/error.hpp"

#include <dem/version.hpp>
#include <unistd.h>
#include <wheelsoil/version.hpp>

namespace campaign {

namespace {

constexpr std::string_view kChecksumKey = "checksum: ";

bool looks_like_run_id(const std::string& name) {
  return name.size() == 16 && name.find_first_not_of("0123456789abcdef") == std::string::npos;
}

RunOutcome parse_outcome(const std::string& body, const std::filesystem::path& path);

}  // namespace

RunOutcome outcome_of(const terra::WheelTestResult& r, const terra::WheelTestParams& p) {
  RunOutcome o;
  o.engine_version = dem::kEngineVersion;
  o.git_commit = wheelsoil::kGitCommit;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) o.host = host;
  o.status = r.completed && r.tracking_ok ? RunStatus::kDone : RunStatus::kFailed;
  if (!r.completed) o.error = "stopped at t = " + std::to_string(r.simulated_time) + " s: " + r.status.message;
  else if (!r.tracking_ok) o.error = "controllers did not hold the drive: " + r.tracking_message;
  o.effects = r.effects;
  o.soil_particles = r.soil_particles;
  o.wheel_members = r.wheel_members;
  o.escaped_grains = r.escaped_grains;
  o.simulated_time = r.simulated_time;
  o.wall_seconds = r.wall_seconds;
  o.window_start = r.window_start;
  o.window_end = r.window_end;
  o.tracking_ok = r.tracking_ok;
  o.tracking_message = r.tracking_message;
  for (const auto& [name, st] : r.stats) {
    auto& m = o.metrics[name];
    m = {{"mean", st.mean}, {"std_error", st.std_error}, {"stddev", st.stddev}, {"min", st.min},
         {"p05", st.p05},   {"p25", st.p25},             {"p50", st.p50},       {"p75", st.p75},
         {"p95", st.p95},   {"max", st.max},             {"samples", static_cast<double>(st.samples)}};
  }
  if (r.sleep.checks > 0)  // sleeping soil was on: how much of it slept (effects names it too)
    o.metrics["sleeping"] = {{"mean_awake_fraction", r.sleep.mean_awake_fraction()},
                             {"fell_asleep", static_cast<double>(r.sleep.fell_asleep)},
                             {"woke", static_cast<double>(r.sleep.woke)}};
  for (const auto& [name, values] : r.at_times)
    for (size_t k = 0; k < values.size() && k < p.report_times.size(); ++k) {
      char key[48];
      std::snprintf(key, sizeof key, "at %.6g s", p.report_times[k]);
      o.metrics[name][key] = values[k];
    }
  return o;
}

void write_outcome(const std::filesystem::path& path, const RunOutcome& o) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "run_id" << YAML::Value << o.run_id;
  e << YAML::Key << "status" << YAML::Value << std::string(status_text(o.status));
  e << YAML::Key << "error" << YAML::Value << o.error;
  e << YAML::Key << "effects" << YAML::Value << o.effects;
  e << YAML::Key << "soil_particles" << YAML::Value << o.soil_particles;
  e << YAML::Key << "wheel_members" << YAML::Value << o.wheel_members;
  e << YAML::Key << "escaped_grains" << YAML::Value << o.escaped_grains;
  e << YAML::Key << "simulated_time" << YAML::Value << o.simulated_time;
  e << YAML::Key << "wall_seconds" << YAML::Value << o.wall_seconds;
  e << YAML::Key << "cpu_seconds" << YAML::Value << o.cpu_seconds;
  e << YAML::Key << "window_start" << YAML::Value << o.window_start;
  e << YAML::Key << "window_end" << YAML::Value << o.window_end;
  e << YAML::Key << "tracking_ok" << YAML::Value << o.tracking_ok;
  e << YAML::Key << "tracking_message" << YAML::Value << o.tracking_message;
  e << YAML::Key << "resumed_from_step" << YAML::Value << o.resumed_from_step;
  e << YAML::Key << "series_file" << YAML::Value << o.series_file;
  e << YAML::Key << "engine_version" << YAML::Value << o.engine_version;
  e << YAML::Key << "git_commit" << YAML::Value << o.git_commit;
  e << YAML::Key << "host" << YAML::Value << o.host;
  e << YAML::Key << "threads" << YAML::Value << o.threads;
  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  for (const auto& [q, stats] : o.metrics) {
    e << YAML::Key << q << YAML::Value << YAML::BeginMap;
    // NaN (e.g. no standard error from too few samples) is written as null
    for (const auto& [name, v] : stats) {
      e << YAML::Key << name << YAML::Value;
      if (std::isfinite(v)) e << v;
      else e << YAML::Null;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  const std::string body = std::string(e.c_str()) + "\n";
  wheelsoil::write_file_atomically(path, body + std::string(kChecksumKey) + wheelsoil::hex16(wheelsoil::fnv1a64(body)) + "\n");
}

namespace {

RunOutcome load_outcome(const std::filesystem::path& path, const std::string& expected_run_id) {
  const auto refuse = [&path](const std::string& why) { return wheelsoil::IntegrityError(path.string() + ": " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw refuse("no outcome file (or it cannot be read)");
  std::ostringstream text_stream;
  text_stream << in.rdbuf();
  const std::string text = text_stream.str();
  const std::size_t at = text.rfind(kChecksumKey);
  if (at == std::string::npos || (at > 0 && text[at - 1] != '\n'))
    throw refuse("no checksum line: damaged, or written before outcomes carried one (the run is run again)");
  const std::string body = text.substr(0, at);
  std::string stored = text.substr(at + kChecksumKey.size());
  while (!stored.empty() && (stored.back() == '\n' || stored.back() == '\r')) stored.pop_back();
  if (stored != wheelsoil::hex16(wheelsoil::fnv1a64(body)))
    throw refuse("edited or damaged: its checksum is " + wheelsoil::hex16(wheelsoil::fnv1a64(body)) +
                 ", its last line says " + stored);
  RunOutcome o = parse_outcome(body, path);
  const std::string folder = path.parent_path().filename().string();
  const std::string expected = !expected_run_id.empty() ? expected_run_id : looks_like_run_id(folder) ? folder : "";
  if (!expected.empty() && o.run_id != expected)
    throw refuse("the outcome of run " + o.run_id + ", not of run " + expected + " (copied from another run?)");
  return o;
}

}  // namespace

RunOutcome read_outcome(const std::filesystem::path& path, const std::string& expected_run_id) {
  try {
    return load_outcome(path, expected_run_id);
  } catch (const wheelsoil::IntegrityError& e) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw;
    const std::filesystem::path aside = wheelsoil::set_aside(path);
    throw wheelsoil::IntegrityError(std::string(e.what()) + "; moved aside to " + aside.string());
  }
}

namespace {

RunOutcome parse_outcome(const std::string& body, const std::filesystem::path& path) {
  try {
    const YAML::Node n = YAML::Load(body);
    if (!n.IsMap()) throw wheelsoil::IntegrityError(path.string() + ": malformed outcome file: not a map");
    RunOutcome o;
    o.read_from = path;
    o.run_id = n["run_id"].as<std::string>();
    o.status = parse_run_status(n["status"].as<std::string>());
    if (in_flight(o.status) || o.status == RunStatus::kPending)
      throw wheelsoil::IntegrityError(path.string() + ": an outcome's status is done, failed or interrupted, not " +
                                      n["status"].as<std::string>());
    o.error = n["error"].as<std::string>("");
    o.effects = n["effects"].as<std::string>("");
    o.soil_particles = n["soil_particles"].as<int>(0);
    o.wheel_members = n["wheel_members"].as<int>(0);
    o.escaped_grains = n["escaped_grains"].as<int>(0);
    o.simulated_time = n["simulated_time"].as<double>(0);
    o.wall_seconds = n["wall_seconds"].as<double>(0);
    o.cpu_seconds = n["cpu_seconds"].as<double>(0);
    o.window_start = n["window_start"].as<double>(0);
    o.window_end = n["window_end"].as<double>(0);
    o.tracking_ok = n["tracking_ok"].as<bool>(false);
    o.tracking_message = n["tracking_message"].as<std::string>("");
    o.resumed_from_step = n["resumed_from_step"].as<std::int64_t>(0);
    o.series_file = n["series_file"].as<std::string>("");
    o.engine_version = n["engine_version"].as<std::string>("");
    o.git_commit = n["git_commit"].as<std::string>("");
    o.host = n["host"].as<std::string>("");
    o.threads = n["threads"].as<int>(0);
    for (const auto& q : n["metrics"])
      for (const auto& st : q.second)
        o.metrics[q.first.as<std::string>()][st.first.as<std::string>()] =
            st.second.IsNull() ? NAN : st.second.as<double>();
    return o;
  } catch (const YAML::Exception& e) {
    throw wheelsoil::IntegrityError(path.string() + ": malformed outcome file: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw wheelsoil::IntegrityError(path.string() + ": " + e.what());
  }
}

}  // namespace

std::string worker_error(std::string_view output) {
  constexpr std::string_view kPrefix = "campaign worker: ";
  const size_t at = output.rfind(kPrefix);
  if (at == std::string_view::npos || (at > 0 && output[at - 1] != '\n')) return "";
  // to the end (a worker says nothing after it), HDF5's line breaks made spaces, at most 600 characters
  std::string said(output.substr(at + kPrefix.size(), 600));
  for (char& c : said)
    if (c == '\n' || c == '\r') c = ' ';
  while (!said.empty() && said.back() == ' ') said.pop_back();
  return said;
}

std::string worker_error_in_log(const std::filesystem::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return worker_error(text.str());
}

}  // namespace campaign
