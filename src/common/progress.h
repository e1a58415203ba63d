// Progress reports on stderr for long runs, throttled to one line per second, so that any
// phase that takes longer than a second says what it is doing and how far it got.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "common/error.h"

namespace frdp {

/// A run stopped at the request of its Progress observer (e.g. Ctrl-C in the Python
/// bindings). Thrown from Progress outside parallel regions; nothing is written.
class Cancelled : public UserError {
 public:
  using UserError::UserError;
};

class Progress {
 public:
  /// `enabled = false` makes every call a no-op (the CLI's --quiet).
  explicit Progress(bool enabled = true) : enabled_(enabled) {}

  /// Receives every report instead of stderr: the phase, units done and total (0 if
  /// unknown), the detail; `finished` on End. Returns true to stop the run: Progress then
  /// throws Cancelled from the next call made outside an OpenMP parallel region; a loop
  /// whose updates come from inside one (the successor integration and stencils, the
  /// trajectories of simulate) checks cancelled() per item, skips the rest, and End()
  /// throws after the region. Called at most every 0.1 s, on the thread that calls Update.
  using Observer = std::function<bool(const std::string& phase, long long done, long long total,
                                      const std::string& detail, bool finished)>;
  explicit Progress(Observer observer) : enabled_(true), observer_(std::move(observer)) {}

  /// Starts a named phase (e.g. "successors"); `total` units of work, 0 if unknown.
  void Begin(const std::string& phase, long long total = 0);
  /// Reports `done` units of the current phase, plus a free-form detail; prints at most
  /// once per second.
  void Update(long long done, const std::string& detail = "");
  /// Ends the phase; prints a closing line if the phase took longer than a second.
  void End(const std::string& detail = "");
  bool enabled() const { return enabled_; }
  /// Whether the observer has asked to stop (safe to read from any thread).
  bool cancelled() const { return cancelled_; }

 private:
  // Forwards to the observer; throws Cancelled once it has asked to stop, if not inside a
  // parallel region.
  void Notify(long long done, const std::string& detail, bool finished);
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  std::string phase_;
  long long total_ = 0;
  Clock::time_point start_, last_;
  bool printed_ = false;
  Observer observer_;
  std::atomic<bool> cancelled_ = false;
};

/// Seconds since `start`, as a double.
double SecondsSince(std::chrono::steady_clock::time_point start);

}  // namespace frdp
