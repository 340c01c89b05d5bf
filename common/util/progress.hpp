#pragma once
// A progress bar for long runs (dg-run, dg-bench gap) on stderr. A terminal gets one line redrawn in
// place; anything else (a log, a pipe, CI) gets nothing, because a bar redrawn with \r turns into
// pages of noise in a file: the tools log their own result line at the end.
#include <chrono>
#include <cstdio>
#include <string>

namespace dg::util {

// The line the bar draws: "label [=====>    ]  42%  detail  eta 12 s", cut to `width` columns. eta_s < 0:
// no eta yet.
std::string format_progress(const std::string& label, double fraction, const std::string& detail, double eta_s,
                            int width);

class ProgressBar {
 public:
  // To stderr, drawn only when stderr is a terminal.
  explicit ProgressBar(std::string label);
  // To `out`, drawn when `draw` (tests).
  ProgressBar(std::string label, std::FILE* out, bool draw);
  ~ProgressBar() { finish(); }  // also when an exception unwinds, so the error starts on its own line
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool drawing() const { return draw_; }
  // Redraws at most 10 times a second, and always when done >= total.
  void update(double done, double total, const std::string& detail = {});
  // Ends the bar's line so that what follows starts on its own.
  void finish();

 private:
  std::string label_;
  std::FILE* out_;
  bool draw_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace dg::util
