// A one-line progress bar with rate and time left, drawn on stderr only when it is a terminal.
#pragma once
#include <chrono>
#include <string>

namespace cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  // done/total in any unit (steps); `detail` is appended (e.g. the strain). Redraws at most 10/s.
  void update(double done, double total, const std::string& detail = "");
  void finish(const std::string& message = "");

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  double start_done_ = -1;
};

std::string format_duration(double seconds);

}  // namespace cli
