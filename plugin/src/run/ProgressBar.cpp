#include "flexmech/run/ProgressBar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace flexmech {

ProgressBar::ProgressBar(double endTime, std::FILE* stream)
    : ProgressBar(endTime, stream, stream && isatty(fileno(stream))) {}

ProgressBar::ProgressBar(double endTime, std::FILE* stream, bool enabled)
    : endTime_(endTime),
      stream_(stream),
      enabled_(enabled && stream),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

std::string ProgressBar::formatLine(double t, double wall) const {
  const double fraction = endTime_ > 0 ? std::clamp(t / endTime_, 0.0, 1.0) : 1.0;
  const int width = 30, filled = static_cast<int>(fraction * width);
  std::string bar(static_cast<size_t>(filled), '=');
  if (filled < width) bar += '>' + std::string(static_cast<size_t>(width - filled - 1), ' ');
  const double rate = wall > 0 ? t / wall : 0.0;
  char eta[32] = "--:--";
  if (rate > 0 && fraction < 1) {
    const long left = std::lround((endTime_ - t) / rate);
    std::snprintf(eta, sizeof eta, "%ld:%02ld", left / 60, left % 60);
  }
  char line[160];
  std::snprintf(line, sizeof line, "[%s] %3.0f%%  t = %.4g / %.4g s  %.3g sim-s/s  ETA %s", bar.c_str(), 100 * fraction,
                t, endTime_, rate, eta);
  return line;
}

void ProgressBar::update(double t) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - lastDraw_ < std::chrono::milliseconds(200)) return;
  lastDraw_ = now;
  drawn_ = true;
  const double wall = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stream_, "\r%s", formatLine(t, wall).c_str());
  std::fflush(stream_);
}

void ProgressBar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stream_, "\r%*s\r", 100, "");  // erase the bar
  std::fflush(stream_);
  drawn_ = false;
}

}  // namespace flexmech
