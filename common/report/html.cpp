#include "report/html.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace dg::report {

namespace {

std::string escape_html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// '<' only occurs inside JSON strings, where \u003c means the same: no "</script>" or "<!--" can
// then end or confuse the data's script element.
std::string script_safe_json(const nlohmann::json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

bool contains_script_end(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text.find("</script") != std::string::npos;
}

}  // namespace

std::string html_page(const nlohmann::json& data, const std::string& bundle, const std::string& connect_src) {
  if (contains_script_end(bundle)) throw std::runtime_error("the viewer bundle contains '</script': cannot inline it");
  const std::string title = escape_html(data.value("title", std::string("deformguide report")));
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
         "style-src 'unsafe-inline'; img-src data: blob:" +
         (connect_src.empty() ? "" : "; connect-src " + connect_src) +
         "\">\n"
         "<title>" +
         title +
         "</title>\n</head>\n<body>\n<div id=\"app\"></div>\n"
         "<script id=\"dg-data\" type=\"application/json\">" +
         script_safe_json(data) +
         "</script>\n"
         "<script>" +
         bundle + "</script>\n</body>\n</html>\n";
}

}  // namespace dg::report
