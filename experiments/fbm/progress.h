#pragma once
// Progress of long work on standard error: a bar with the count done, the rate and the time left
// when standard error is a terminal (redrawn at most 5 times a second, from one second on: work
// that ends sooner shows nothing), otherwise one line per minute (kMinuteLines, for sweeps that
// run for hours under a scheduler) or nothing (kQuiet). Thread-safe; Finish() ends the bar's line.

#include <chrono>
#include <mutex>
#include <string>

namespace fbm::cli {

class Progress {
 public:
  enum class Log { kMinuteLines, kQuiet };  // without a terminal
  // `total` units of work named `unit` ("tasks"); `already` of them done before this run.
  Progress(std::string what, long total, std::string unit, long already = 0, Log log = Log::kMinuteLines);
  ~Progress();
  void Advance(long done = 1);
  void Finish();

 private:
  void Draw(bool final_line);
  std::string what_, unit_;
  long total_, already_, done_ = 0;
  bool terminal_, quiet_, finished_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace fbm::cli
