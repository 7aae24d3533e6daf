#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cli {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  char buf[32];
  const long t = long(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), tty_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()), last_draw_(start_ - std::chrono::seconds(1)) {}

void ProgressBar::update(double done, double total, const std::string& detail) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (start_done_ < 0) {
    start_done_ = done;
    start_ = now;
  }
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? (done - start_done_) / elapsed : 0;
  const double left = rate > 0 ? (total - done) / rate : NAN;
  const double frac = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0;
  const int width = 28, filled = int(frac * width);
  std::string bar(filled, '#');
  bar.resize(width, '.');
  char rate_text[32];
  if (rate >= 1e6) std::snprintf(rate_text, sizeof rate_text, "%.2fM/s", rate / 1e6);
  else if (rate >= 1e3) std::snprintf(rate_text, sizeof rate_text, "%.1fk/s", rate / 1e3);
  else std::snprintf(rate_text, sizeof rate_text, "%.0f/s", rate);
  std::fprintf(stderr, "\r%s [%s] %5.1f%% %s  %s steps  left %s   ", label_.c_str(), bar.c_str(),
               100 * frac, detail.c_str(), rate_text, format_duration(left).c_str());
  std::fflush(stderr);
}

void ProgressBar::finish(const std::string& message) {
  if (tty_) std::fprintf(stderr, "\r\033[K");
  if (!message.empty()) std::fprintf(stderr, "%s\n", message.c_str());
}

}  // namespace cli
