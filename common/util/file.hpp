#pragma once
// Whole-file writes for the tools' outputs (JSON, SVG, run-folder files).
#include <string>

namespace dg::util {

// Writes `text` to `path`, replacing it; false (and "cannot write PATH" logged) when the file
// cannot be opened or written.
bool write_file(const std::string& path, const std::string& text);

}  // namespace dg::util
