#include "experiments/fbm/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace fbm::cli {
namespace {

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

}  // namespace

Progress::Progress(std::string what, long total, std::string unit, long already, Log log)
    : what_(std::move(what)), unit_(std::move(unit)), total_(total), already_(already),
      terminal_(isatty(STDERR_FILENO) == 1), quiet_(!terminal_ && log == Log::kQuiet),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Advance(long done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (quiet_) return;
  if ((terminal_ && since >= 0.2 && elapsed >= 1.0) || (!terminal_ && since >= 60.0)) {
    last_draw_ = now;
    Draw(false);
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  // A bar that was never drawn (the work took under a second) stays undrawn.
  if (quiet_ || (terminal_ && !drawn_) || (!terminal_ && done_ == 0)) return;
  Draw(true);
}

void Progress::Draw(bool final_line) {
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long done = already_ + done_, left = total_ - done;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const std::string eta = rate > 0 ? Duration(static_cast<double>(left) / rate) : "?";
  char line[256];
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * static_cast<double>(done) / static_cast<double>(total_)) : kWidth;
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') + std::string(static_cast<std::size_t>(kWidth - filled), '.');
    std::snprintf(line, sizeof line, "\r%s [%s] %ld/%ld %s, %.2f/s, %s %s\033[K", what_.c_str(), bar.c_str(), done, total_,
                  unit_.c_str(), rate, final_line ? "took" : "left", final_line ? Duration(elapsed).c_str() : eta.c_str());
    std::fputs(line, stderr);
    if (final_line) std::fputc('\n', stderr);
  } else {
    std::snprintf(line, sizeof line, "%s: %ld/%ld %s, %.2f/s, %s %s\n", what_.c_str(), done, total_, unit_.c_str(), rate,
                  final_line ? "took" : "left", final_line ? Duration(elapsed).c_str() : eta.c_str());
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

}  // namespace fbm::cli
