#include "latency/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "util/percentile.hpp"

namespace dg::latency {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::ordered_json ms(double v) {
  if (std::isnan(v)) return nullptr;
  return std::round(v * 1000.0) / 1000.0;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string xml_text(const std::string& t) {
  std::string out;
  for (char c : t) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// 1, 2 or 5 times a power of ten: axis steps people read at a glance.
double nice_step(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * mag) return m * mag;
  return 10.0 * mag;
}

}  // namespace

Row summarize(int points, std::vector<double> one_way_ms, int lost, int mismatched) {
  Row r{points, static_cast<int>(one_way_ms.size()), lost, mismatched, kNaN, kNaN, kNaN, kNaN, kNaN};
  if (one_way_ms.empty()) return r;
  std::sort(one_way_ms.begin(), one_way_ms.end());
  r.avg_ms = std::accumulate(one_way_ms.begin(), one_way_ms.end(), 0.0) / static_cast<double>(one_way_ms.size());
  r.min_ms = one_way_ms.front();
  r.max_ms = one_way_ms.back();
  r.p50_ms = util::nearest_rank(one_way_ms, 0.5);
  r.p99_ms = util::nearest_rank(one_way_ms, 0.99);
  return r;
}

nlohmann::ordered_json to_json(const std::vector<Row>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& r : rows)
    out.push_back({{"points", r.points},
                   {"samples", r.samples},
                   {"avg_ms", ms(r.avg_ms)},
                   {"min_ms", ms(r.min_ms)},
                   {"max_ms", ms(r.max_ms)},
                   {"p50_ms", ms(r.p50_ms)},
                   {"p99_ms", ms(r.p99_ms)},
                   {"lost", r.lost},
                   {"mismatched", r.mismatched}});
  return out;
}

std::string table(const std::vector<Row>& rows) {
  std::string out = "points  samples     avg     min     max     p50     p99  lost\n";
  for (const auto& r : rows) {
    char line[160];
    std::snprintf(line, sizeof line, "%6d  %7d", r.points, r.samples);
    out += line;
    for (double v : {r.avg_ms, r.min_ms, r.max_ms, r.p50_ms, r.p99_ms})
      out += std::isnan(v) ? "       -" : fmt(" %7.3f", v);
    std::snprintf(line, sizeof line, "  %4d\n", r.lost);
    out += line;
  }
  return out;
}

double configured_ms(double delay_ms, double rate_mbit, int points) {
  if (rate_mbit <= 0) return delay_ms;
  const double bytes = 12.0 * points + 130.0;  // a cloud split in parts has ~130 B more a part: noise
  return delay_ms + bytes * 8e-3 / rate_mbit;
}

bool within_10pct(const Row& r, double configured) {
  return r.samples > 0 && std::abs(r.p50_ms - configured) <= 0.1 * configured;
}

std::string link_table(const std::vector<Row>& rows, double delay_ms, double rate_mbit) {
  std::string out = "points  configured     p50     avg  p50 diff  within 10 %\n";
  for (const auto& r : rows) {
    const double c = configured_ms(delay_ms, rate_mbit, r.points);
    char line[160];
    if (r.samples == 0)
      std::snprintf(line, sizeof line, "%6d  %10.3f       -       -       -  no\n", r.points, c);
    else
      std::snprintf(line, sizeof line, "%6d  %10.3f %7.3f %7.3f  %+6.1f %%  %s\n", r.points, c, r.p50_ms, r.avg_ms,
                    100.0 * (r.p50_ms - c) / c, within_10pct(r, c) ? "yes" : "no");
    out += line;
  }
  return out;
}

std::string svg(const std::vector<Row>& rows, const std::string& title) {
  constexpr double W = 640, H = 400, L = 64, R = 20, T = 40, B = 48;
  std::vector<const Row*> shown;
  for (const auto& r : rows)
    if (r.samples > 0) shown.push_back(&r);
  std::sort(shown.begin(), shown.end(), [](const Row* a, const Row* b) { return a->points < b->points; });
  double x_max = 1, y_max = 0;
  for (const Row* r : shown) {
    x_max = std::max(x_max, static_cast<double>(r->points));
    y_max = std::max(y_max, r->max_ms);
  }
  const double x_step = nice_step(x_max, 5), y_step = nice_step(y_max > 0 ? y_max : 1, 5);
  x_max = std::ceil(x_max / x_step) * x_step;
  y_max = std::max(1.0, std::ceil(y_max / y_step)) * y_step;
  const auto X = [&](double v) { return L + (W - L - R) * v / x_max; };
  const auto Y = [&](double v) { return H - B - (H - T - B) * v / y_max; };
  const auto pt = [&](double x, double y) { return fmt("%.1f", X(x)) + "," + fmt("%.1f", Y(y)) + " "; };

  std::string s =
      fmt("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\"", W) + fmt(" height=\"%.0f\"", H) +
      " font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + fmt("%.0f", W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" + xml_text(title) +
       "</text>\n";
  for (double v = 0; v <= x_max + 1e-9; v += x_step)
    s += "<line x1=\"" + fmt("%.1f", X(v)) + "\" y1=\"" + fmt("%.1f", Y(0)) + "\" x2=\"" + fmt("%.1f", X(v)) +
         "\" y2=\"" + fmt("%.1f", Y(y_max)) + "\" stroke=\"#eee\"/><text x=\"" + fmt("%.1f", X(v)) + "\" y=\"" +
         fmt("%.1f", Y(0) + 16) + "\" text-anchor=\"middle\">" + fmt("%g", v) + "</text>\n";
  for (double v = 0; v <= y_max + 1e-9; v += y_step)
    s += "<line x1=\"" + fmt("%.1f", X(0)) + "\" y1=\"" + fmt("%.1f", Y(v)) + "\" x2=\"" + fmt("%.1f", X(x_max)) +
         "\" y2=\"" + fmt("%.1f", Y(v)) + "\" stroke=\"#eee\"/><text x=\"" + fmt("%.1f", X(0) - 6) + "\" y=\"" +
         fmt("%.1f", Y(v) + 4) + "\" text-anchor=\"end\">" + fmt("%g", v) + "</text>\n";
  s += "<text x=\"" + fmt("%.0f", (L + W - R) / 2) + "\" y=\"" + fmt("%.0f", H - 10) +
       "\" text-anchor=\"middle\">points per cloud</text>\n<text transform=\"translate(16," +
       fmt("%.0f", (T + H - B) / 2) + ") rotate(-90)\" text-anchor=\"middle\">one-way latency, ms</text>\n";
  if (!shown.empty()) {
    std::string band, line;
    for (const Row* r : shown) band += pt(r->points, r->max_ms);
    for (auto it = shown.rbegin(); it != shown.rend(); ++it) band += pt((*it)->points, (*it)->min_ms);
    for (const Row* r : shown) line += pt(r->points, r->p50_ms);
    s += "<polygon points=\"" + band + "\" fill=\"#4a90d9\" fill-opacity=\"0.25\" stroke=\"none\"/>\n";
    s += "<polyline points=\"" + line + "\" fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"2\"/>\n";
    for (const Row* r : shown)
      s += "<circle cx=\"" + fmt("%.1f", X(r->points)) + "\" cy=\"" + fmt("%.1f", Y(r->p99_ms)) +
           "\" r=\"3.5\" fill=\"#d9534f\"/>\n";
  }
  const double lx = L + 12, ly = T + 8;
  s += "<rect x=\"" + fmt("%.0f", lx) + "\" y=\"" + fmt("%.0f", ly) +
       "\" width=\"14\" height=\"10\" fill=\"#4a90d9\" fill-opacity=\"0.25\"/><text x=\"" + fmt("%.0f", lx + 20) +
       "\" y=\"" + fmt("%.0f", ly + 9) + "\">min–max</text>\n";
  s += "<line x1=\"" + fmt("%.0f", lx) + "\" y1=\"" + fmt("%.0f", ly + 23) + "\" x2=\"" + fmt("%.0f", lx + 14) +
       "\" y2=\"" + fmt("%.0f", ly + 23) + "\" stroke=\"#1f5fa8\" stroke-width=\"2\"/><text x=\"" +
       fmt("%.0f", lx + 20) + "\" y=\"" + fmt("%.0f", ly + 27) + "\">p50</text>\n";
  s += "<circle cx=\"" + fmt("%.0f", lx + 7) + "\" cy=\"" + fmt("%.0f", ly + 41) +
       "\" r=\"3.5\" fill=\"#d9534f\"/><text x=\"" + fmt("%.0f", lx + 20) + "\" y=\"" + fmt("%.0f", ly + 45) +
       "\">p99</text>\n</svg>\n";
  return s;
}

}  // namespace dg::latency
