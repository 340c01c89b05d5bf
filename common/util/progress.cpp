#include "util/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace dg::util {

namespace {

constexpr int kBarColumns = 24;
constexpr auto kRedrawPeriod = std::chrono::milliseconds(100);

int terminal_columns(std::FILE* out) {
  winsize ws{};
  if (ioctl(fileno(out), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

std::string eta_text(double s) {
  char buf[32];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "eta %.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "eta %.0f min", s / 60);
  return buf;
}

}  // namespace

std::string format_progress(const std::string& label, double fraction, const std::string& detail, double eta_s,
                            int width) {
  fraction = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(fraction * kBarColumns));
  std::string bar(kBarColumns, ' ');
  std::fill_n(bar.begin(), filled, '=');
  if (filled < kBarColumns) bar[filled] = '>';
  char pct[8];
  std::snprintf(pct, sizeof pct, "%3.0f%%", 100 * fraction);
  std::string line = label + " [" + bar + "] " + pct;
  if (!detail.empty()) line += "  " + detail;
  if (eta_s >= 0 && fraction < 1) line += "  " + eta_text(eta_s);
  // One column short of the width: a line that fills the terminal wraps and \r then redraws the wrong line.
  if (width > 1 && static_cast<int>(line.size()) > width - 1) line.resize(width - 1);
  return line;
}

ProgressBar::ProgressBar(std::string label) : ProgressBar(std::move(label), stderr, isatty(STDERR_FILENO)) {}

ProgressBar::ProgressBar(std::string label, std::FILE* out, bool draw)
    : label_(std::move(label)), out_(out), draw_(draw), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(double done, double total, const std::string& detail) {
  if (!draw_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool complete = done >= total;
  if (drawn_ && !complete && now - last_ < kRedrawPeriod) return;
  last_ = now;
  const double fraction = total > 0 ? done / total : 0.0;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 0.01 ? elapsed * (1 - fraction) / fraction : -1.0;
  // \033[K clears what a longer previous line left behind.
  std::fprintf(out_, "\r%s\033[K", format_progress(label_, fraction, detail, eta, terminal_columns(out_)).c_str());
  std::fflush(out_);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (draw_ && drawn_) std::fputc('\n', out_);
  drawn_ = false;
}

}  // namespace dg::util
