#include "run/run_status.hpp"

#include <array>
#include <stdexcept>
#include <utility>

namespace campaign {

namespace {

constexpr std::array<std::pair<RunStatus, std::string_view>, 6> kTexts{{
    {RunStatus::kPending, "pending"},
    {RunStatus::kQueued, "queued"},
    {RunStatus::kRunning, "running"},
    {RunStatus::kDone, "done"},
    {RunStatus::kFailed, "failed"},
    {RunStatus::kInterrupted, "interrupted"},
}};

}  // namespace

std::string_view status_text(RunStatus s) {
  for (const auto& [status, text] : kTexts)
    if (status == s) return text;
  throw std::logic_error("run status without a text");
}

RunStatus parse_run_status(std::string_view text) {
  for (const auto& [status, t] : kTexts)
    if (t == text) return status;
  throw std::invalid_argument("unknown run status '" + std::string(text) +
                              "' (expected pending, queued, running, done, failed or interrupted)");
}

}  // namespace campaign
