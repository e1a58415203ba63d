// Progress reports on stderr for long runs, throttled to one line per second, so that any
// phase that takes longer than a second says what it is doing and how far it got.
#pragma once

#include <chrono>
#include <string>

namespace frdp {

class Progress {
 public:
  /// `enabled = false` makes every call a no-op (the CLI's --quiet).
  explicit Progress(bool enabled = true) : enabled_(enabled) {}

  /// Starts a named phase (e.g. "successors"); `total` units of work, 0 if unknown.
  void Begin(const std::string& phase, long long total = 0);
  /// Reports `done` units of the current phase, plus a free-form detail; prints at most
  /// once per second.
  void Update(long long done, const std::string& detail = "");
  /// Ends the phase; prints a closing line if the phase took longer than a second.
  void End(const std::string& detail = "");
  bool enabled() const { return enabled_; }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  std::string phase_;
  long long total_ = 0;
  Clock::time_point start_, last_;
  bool printed_ = false;
};

/// Seconds since `start`, as a double.
double SecondsSince(std::chrono::steady_clock::time_point start);

}  // namespace frdp
