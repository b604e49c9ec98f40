#pragma once
// The `campaign` executable as a subprocess, and what a finished campaign left in its
// database: shared by the local pool's and SLURM's end-to-end tests.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "store/sqlite_db.hpp"

namespace campaign_process {

namespace fs = std::filesystem;

inline std::string tmp(const std::string& name) { return std::string(WHEELSOIL_TEST_TMP) + "/" + name; }

// A fresh, empty folder in the tests' scratch space.
inline std::string fresh_dir(const std::string& name) {
  const std::string d = tmp(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Starts `args` (args[0]: the program) with stdout and stderr to `log`.
inline pid_t start(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits at most `seconds` for the process; kills it (and fails) if it is still there.
inline int wait_exit_within(pid_t pid, double seconds) {
  for (double waited = 0; waited < seconds; waited += 0.1) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  FAIL("the process did not end within " << seconds << " s");
  return -1;
}

inline std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// run id -> "quantity.statistic" -> value, for every stored metric except wall-clock ones
inline std::map<std::string, std::map<std::string, double>> metrics(const std::string& db_path) {
  campaign::SqliteDb db = campaign::SqliteDb::open(db_path, campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(
      "SELECT run_id, quantity, statistic, value FROM metrics WHERE quantity NOT LIKE '%wall%' AND value IS NOT NULL");
  std::map<std::string, std::map<std::string, double>> out;
  for (auto& row : q.rows()) out[row.column_text(0)][row.column_text(1) + "." + row.column_text(2)] = row.column_double(3);
  return out;
}

inline int count(const std::string& db_path, const std::string& sql) {
  campaign::SqliteDb db = campaign::SqliteDb::open(db_path, campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(sql);
  q.step();
  return static_cast<int>(q.column_int64(0));
}

inline std::string text(const std::string& db_path, const std::string& sql) {
  campaign::SqliteDb db = campaign::SqliteDb::open(db_path, campaign::OpenMode::ReadOnly);
  campaign::Statement q = db.prepare(sql);
  return q.step() ? q.column_text(0) : "";
}

// Every metric of campaign a equals campaign b's, bit for bit, over the same `runs` run ids.
inline void same_metrics(const std::string& db_a, const std::string& db_b, size_t runs) {
  const auto ma = metrics(db_a), mb = metrics(db_b);
  REQUIRE(ma.size() == runs);
  REQUIRE(mb.size() == runs);
  for (const auto& [id, values] : ma) {
    INFO("run " << id);
    REQUIRE(mb.count(id) == 1);
    CHECK(values.size() == mb.at(id).size());
    for (const auto& [name, v] : values) {
      INFO(name);
      CHECK(mb.at(id).at(name) == v);
    }
  }
}

// Waits (up to `seconds`) until some run under `work`/runs has written a checkpoint.
inline bool wait_for_checkpoint(const std::string& work, double seconds = 60) {
  for (double waited = 0; waited < seconds; waited += 0.05) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(work + "/runs")) continue;
    for (const auto& e : fs::recursive_directory_iterator(work + "/runs"))
      if (e.path().filename() == "checkpoint.h5") return true;
  }
  return false;
}

inline int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// How often each run under `work`/runs was started by a worker (its "run <id>: ..." line,
// in log.txt and every slurm-*.out of its folder).
inline std::map<std::string, int> worker_starts(const std::string& work) {
  std::map<std::string, int> out;
  for (const auto& dir : fs::directory_iterator(work + "/runs")) {
    const std::string id = dir.path().filename();
    int n = 0;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      const std::string name = f.path().filename();
      if (name == "log.txt" || (name.rfind("slurm-", 0) == 0 && f.path().extension() == ".out"))
        n += occurrences(read(f.path()), "run " + id + ": ");
    }
    out[id] = n;
  }
  return out;
}

}  // namespace campaign_process
