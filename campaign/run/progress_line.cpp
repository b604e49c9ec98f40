#include "run/progress_line.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ostream>

namespace campaign {

double estimate_eta(double simulated_left, double wall_per_simulated, int parallel) {
  if (wall_per_simulated <= 0 || parallel <= 0) return -1.0;
  return simulated_left * wall_per_simulated / parallel;
}

std::string ProgressLine::format(const ProgressState& s) {
  std::string line = fmt::format("done {} | running {}", s.done, s.running);
  if (s.queued > 0) line += fmt::format(" | queued {}", s.queued);
  line += fmt::format(" | failed {} | left {}", s.failed, s.left);
  for (const ProgressState::Item& it : s.items)
    line += it.is_bed ? fmt::format(" | {}", it.label)
                      : fmt::format(" | {} {:.2f}/{:.2f} s", it.label, it.sim_time, it.total_time);
  if (s.eta_seconds >= 0) line += fmt::format(" | ETA {:.0f} min", s.eta_seconds / 60);
  return line;
}

void ProgressLine::event(const std::string& line) {
  if (live_ && shown_) fmt::print(out_, "\r\033[K");
  fmt::print(out_, "{}\n", line);
  shown_ = false;
  out_.flush();
}

void ProgressLine::update(const ProgressState& s, double now) {
  if (last_ < -1e299 && !live_) last_ = now;  // log lines: the first a minute in
  if (now - last_ < (live_ ? 1.0 : 60.0)) return;
  last_ = now;
  if (live_) {
    fmt::print(out_, "\r\033[K{}", format(s).substr(0, 160));
    shown_ = true;
  } else {
    fmt::print(out_, "{}\n", format(s));
  }
  out_.flush();
}

void ProgressLine::finish() {
  if (live_ && shown_) fmt::print(out_, "\n");
  shown_ = false;
}

}  // namespace campaign
