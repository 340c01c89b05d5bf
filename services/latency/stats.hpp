#pragma once
// One row of dg-latency's result: the one-way latencies measured for one cloud size.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dg::latency {

struct Row {
  int points = 0;
  int samples = 0;     // round trips measured; the statistics are over these
  int lost = 0;        // pings whose pong did not come back within the timeout
  int mismatched = 0;  // pongs of another ping (a late one) or with the wrong size, dropped
  // One-way latency, ms; NaN when no sample came back.
  double avg_ms, min_ms, max_ms, p50_ms, p99_ms;
};

// Percentiles by nearest rank, so every reported value is one that was measured (p99 of 20
// samples is their max).
Row summarize(int points, std::vector<double> one_way_ms, int lost, int mismatched);

// The list of {points, samples, avg_ms, min_ms, max_ms, p50_ms, p99_ms, lost, mismatched}; a NaN
// statistic is null. Milliseconds rounded to the microsecond.
nlohmann::ordered_json to_json(const std::vector<Row>& rows);
std::string table(const std::vector<Row>& rows);
// What a link profile configures for a cloud of `points` one way: its delay plus the serialization
// of the cloud's bytes at `rate_mbit` (0: unlimited), 12 B a point and ~130 B of headers.
double configured_ms(double delay_ms, double rate_mbit, int points);
// Whether a row's median is within 10 % of configured_ms; false without samples. The median, not
// the mean: on a shared host one descheduled round trip moves a mean of 20 by milliseconds.
bool within_10pct(const Row& r, double configured);
// Measured against configured, one line a size.
std::string link_table(const std::vector<Row>& rows, double delay_ms, double rate_mbit);

// Latency against cloud size: the p50 line over the min–max band, p99 as markers.
std::string svg(const std::vector<Row>& rows, const std::string& title);

}  // namespace dg::latency
