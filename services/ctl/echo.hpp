#pragma once
#include <string>

namespace dg::ctl {

// Prints every valid sample of `topic` as one JSON line on stdout until `count` samples (0: no
// limit) or `timeout_s` (0: none) or a signal. Returns the process exit code: 0, or 1 when a count
// was asked for and not reached.
int echo(const std::string& topic, int count, double timeout_s);

}  // namespace dg::ctl
