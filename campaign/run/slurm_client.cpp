#include "run/slurm_client.hpp"

#include <fmt/format.h>

#include <sstream>

#include "run/subprocess.hpp"

namespace campaign {

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Runs a SLURM command; its stderr (or stdout) is the message when it fails.
ProgramResult slurm(const std::vector<std::string>& argv) {
  const ProgramResult r = run_program(argv);
  if (r.exit_code != 0) {
    const std::string msg = trim(r.err.empty() ? r.out : r.err);
    throw SlurmError(fmt::format("{} failed (exit {}): {}", argv[0], r.exit_code, msg.empty() ? "no message" : msg));
  }
  return r;
}

// The value of " Key=" in one line of `scontrol -o` output ("" when absent).
std::string field(const std::string& line, const std::string& key) {
  const std::string k = key + "=";
  size_t p = line.rfind(k, 0) == 0 ? 0 : line.find(" " + k);
  if (p == std::string::npos) return "";
  p += (p == 0 ? 0 : 1) + k.size();
  return line.substr(p, line.find(' ', p) - p);
}

}  // namespace

void SlurmClient::require_tools() {
  for (const char* tool : {"sbatch", "squeue", "scontrol", "scancel"})
    if (!find_on_path(tool))
      throw SlurmError(fmt::format("--executor slurm needs SLURM's `{}` on PATH, and it is not there (PATH={}); "
                                   "run on the cluster's login node, or try scripts/local-slurm.sh start",
                                   tool, std::getenv("PATH") ? std::getenv("PATH") : ""));
}

std::string SlurmClient::submit(const std::vector<std::string>& args, const std::filesystem::path& script) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script.string());
  const std::string out = trim(slurm(argv).out);
  // "4711" or "4711;cluster"
  const std::string id = out.substr(0, out.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw SlurmError("sbatch printed no job id: '" + out + "'");
  return id;
}

std::map<std::string, QueuedTask> SlurmClient::queue() const {
  return parse_squeue(slurm({"squeue", "--me", "--noheader", "--array", "--format=%i|%T|%r|%j"}).out);
}

std::vector<EndedTask> SlurmClient::show_job(const std::string& job_id) const {
  const ProgramResult r = run_program({"scontrol", "--oneliner", "show", "job", job_id});
  if (r.exit_code != 0) return {};  // purged after MinJobAge: "Invalid job id specified"
  return parse_scontrol_jobs(r.out);
}

void SlurmClient::cancel(const std::vector<std::string>& job_ids) const {
  if (job_ids.empty()) return;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), job_ids.begin(), job_ids.end());
  slurm(argv);
}

int SlurmClient::max_array_size() const {
  std::istringstream lines(slurm({"scontrol", "show", "config"}).out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("MaxArraySize", 0) != 0) continue;
    const size_t eq = line.find('=');
    if (eq != std::string::npos) return std::stoi(trim(line.substr(eq + 1)));
  }
  return 1001;  // SLURM's default
}

std::optional<int> SlurmClient::partition_max_minutes(const std::string& partition) const {
  std::vector<std::string> argv = {"scontrol", "--oneliner", "show", "partition"};
  if (!partition.empty()) argv.push_back(partition);
  std::istringstream lines(slurm(argv).out);
  for (std::string line; std::getline(lines, line);) {
    // without --partition: the default partition's
    if (partition.empty() && field(line, "Default") != "YES") continue;
    return parse_slurm_minutes(field(line, "MaxTime"));
  }
  return std::nullopt;
}

std::string array_of(const std::string& task_id) { return task_id.substr(0, task_id.find('_')); }

std::map<std::string, QueuedTask> parse_squeue(const std::string& text) {
  std::map<std::string, QueuedTask> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream cols(trim(line));
    QueuedTask t;
    std::getline(cols, t.id, '|');
    std::getline(cols, t.state, '|');
    std::getline(cols, t.reason, '|');
    std::getline(cols, t.name);
    if (!t.id.empty()) out[t.id] = t;
  }
  return out;
}

std::vector<EndedTask> parse_scontrol_jobs(const std::string& text) {
  std::vector<EndedTask> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    line = trim(line);
    if (line.rfind("JobId=", 0) != 0) continue;
    EndedTask t;
    const std::string array = field(line, "ArrayJobId"), task = field(line, "ArrayTaskId");
    t.id = array.empty() ? field(line, "JobId") : array + "_" + task;
    t.state = field(line, "JobState");
    t.exit_code = field(line, "ExitCode");
    t.reason = field(line, "Reason");
    out.push_back(t);
  }
  return out;
}

std::optional<int> parse_slurm_minutes(const std::string& text) {
  if (text.empty() || text == "UNLIMITED" || text == "INFINITE" || text == "NONE") return std::nullopt;
  int days = 0, h = 0, m = 0, s = 0;
  std::string rest = text;
  if (const size_t dash = rest.find('-'); dash != std::string::npos) {
    days = std::stoi(rest.substr(0, dash));
    rest = rest.substr(dash + 1);
  }
  std::vector<int> parts;
  std::istringstream in(rest);
  for (std::string p; std::getline(in, p, ':');) parts.push_back(std::stoi(p));
  if (days > 0) {  // d-h[:m[:s]]
    h = parts.size() > 0 ? parts[0] : 0;
    m = parts.size() > 1 ? parts[1] : 0;
    s = parts.size() > 2 ? parts[2] : 0;
  } else if (parts.size() == 1) m = parts[0];  // minutes
  else if (parts.size() == 2) m = parts[0], s = parts[1];  // m:s
  else if (parts.size() == 3) h = parts[0], m = parts[1], s = parts[2];
  return days * 1440 + h * 60 + m + (s + 59) / 60;
}

}  // namespace campaign
