#pragma once
// What a running campaign shows: events as lines, and its state as one live line on a
// terminal (log lines once a minute otherwise):
//   done 12 | running 2 | queued 5 | failed 0 | left 49 | a1b2c3 3.20/8.50 s | ETA 34 min
#include <iosfwd>
#include <string>
#include <vector>

namespace campaign {

struct ProgressState {
  int done = 0, running = 0, queued = 0, failed = 0, left = 0;
  struct Item {
    std::string label;  // a run id's first characters, or "bed <key>"
    double sim_time = 0.0, total_time = 0.0;
    bool is_bed = false;
  };
  std::vector<Item> items;
  double eta_seconds = -1.0;  // < 0: not known yet
};

// Wall seconds left: the simulated seconds still to run times the wall seconds per
// simulated second (of finished runs, else of the running ones), over the runs at once.
double estimate_eta(double simulated_left, double wall_per_simulated, int parallel);

class ProgressLine {
 public:
  ProgressLine(std::ostream& out, bool live) : out_(out), live_(live) {}
  // A line of its own (clears a live line first).
  void event(const std::string& line);
  // Shows the state at most once a second (live) or once a minute (log lines); now:
  // a steady-clock time in seconds.
  void update(const ProgressState& s, double now);
  // Ends a live line.
  void finish();
  [[nodiscard]] static std::string format(const ProgressState& s);

 private:
  std::ostream& out_;
  bool live_;
  bool shown_ = false;
  double last_ = -1e300;
};

}  // namespace campaign
