#pragma once
// The lines a second vendor's echo tool prints (cyclone-echo, cyclone-px4-echo): "kind key=value ...",
// read back by kind for the wire tests.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dg::test {

using Fields = std::map<std::string, std::string>;

inline std::multimap<std::string, Fields> read_echo(const std::string& log) {
  std::multimap<std::string, Fields> lines;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string kind, word;
    words >> kind;
    Fields f;
    while (words >> word)
      if (const auto eq = word.find('='); eq != std::string::npos) f[word.substr(0, eq)] = word.substr(eq + 1);
    lines.emplace(kind, f);
  }
  return lines;
}

// The lines of `kind` whose `key` is `value`.
inline std::vector<Fields> of(const std::multimap<std::string, Fields>& lines, const std::string& kind,
                              const std::string& key, const std::string& value) {
  std::vector<Fields> out;
  const auto [from, to] = lines.equal_range(kind);
  for (auto it = from; it != to; ++it)
    if (it->second.count(key) && it->second.at(key) == value) out.push_back(it->second);
  return out;
}

inline double num(const Fields& f, const std::string& key) { return std::stod(f.at(key)); }

}  // namespace dg::test
