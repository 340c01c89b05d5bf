#pragma once
// report.html: one self-contained page, the data as inline JSON and the viewer bundle (web/report)
// as an inline script, so the file can be mailed, archived or opened offline. A Content-Security-
// Policy that allows no fetch at all keeps it that way, also for a future viewer change.
#include <string>

#include <nlohmann/json.hpp>

namespace dg::report {

// data["title"] is the page title. connect_src: where the page may connect (CSP connect-src), e.g.
// "'self'" for dg-viz's live page and its WebSocket; empty: nowhere. std::runtime_error if the
// bundle could end its own script tag.
std::string html_page(const nlohmann::json& data, const std::string& bundle, const std::string& connect_src = {});

}  // namespace dg::report
