#pragma once
// What the build puts beside dg-report (build/share/deformguide, made by web/report): the viewer
// bundle that goes inline into every report.html, and Foxglove's JSON schemas for the MCAP export.
#include <string>

namespace dg::report {

// $DG_SHARE_DIR if set, else ../share/deformguide from the running executable.
std::string share_dir();
// The file `name` of share_dir(), whole; std::runtime_error naming the path when it is not there.
std::string read_asset(const std::string& name);

}  // namespace dg::report
