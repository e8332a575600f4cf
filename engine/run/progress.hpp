#pragma once
/// @file progress.hpp
/// @brief A one-line progress display (simulated time, steps/s, ETA) on a terminal; silent when
/// stderr is not a terminal (logs, CI) unless forced.
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace crater {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = isatty(2)) : label_(std::move(label)), on_(enabled) {
    start_ = last_ = std::chrono::steady_clock::now();
  }
  /// Report progress `done` of `total` (simulated seconds) after `steps` steps.
  void update(double done, double total, long steps) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < 0.5) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double frac = total > 0 ? done / total : 0.0;
    const double eta = frac > 0 ? el * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "\r%s t = %.4g / %.4g s  %5.1f%%  %.0f steps/s  ETA %.0f s   ", label_.c_str(), done, total,
                 100.0 * frac, steps / std::max(el, 1e-9), eta);
    std::fflush(stderr);
    shown_ = true;
  }
  void finish() {
    if (on_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }
  ~Progress() { finish(); }

 private:
  std::string label_;
  bool on_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace crater
