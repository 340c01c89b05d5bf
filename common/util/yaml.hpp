#pragma once
// YAML access whose every error names the file, the key path and the reason, so a person can fix a
// scenario or shape file without reading code. Wraps yaml-cpp; nothing else in the project touches
// YAML::Node directly.
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace dg::util {

// "file.yaml: agents.count: expected an integer, got 'seven'"
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Yaml {
 public:
  // Throws ConfigError naming the file if it is missing, larger than limits::kMaxFileBytes (checked
  // before parsing: yaml-cpp takes 100 to 250 bytes of memory a byte of a list) or not valid YAML.
  static Yaml load_file(const std::string& path);
  static Yaml parse(const std::string& text, const std::string& name = "<string>");

  bool has(const std::string& key) const;
  // Child by key; throws ConfigError if required and missing.
  Yaml operator[](const std::string& key) const;
  Yaml at(std::size_t i) const;
  std::size_t size() const;  // sequence length; throws if not a sequence
  // The sequence length, refused above `bound` ("100000 vertices, more than the limit of 1024"),
  // for a caller to check before it walks or builds anything from the list.
  std::size_t size_at_most(std::size_t bound, const std::string& what) const;
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_map() const { return node_.IsMap(); }
  std::vector<std::string> keys() const;  // map keys in file order

  template <class T>
  T as() const;
  template <class T>
  T get(const std::string& key, const T& fallback) const {
    return has(key) ? (*this)[key].as<T>() : fallback;
  }

  // Throws ConfigError("<file>: <path>: <reason>").
  [[noreturn]] void fail(const std::string& reason) const;
  // Rejects keys not in `allowed` (catches typos such as `radious:`).
  void only_keys(const std::vector<std::string>& allowed) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  Yaml(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Supported: bool, int, double (finite only), std::string, std::vector<double>, std::vector<int>.
template <>
bool Yaml::as<bool>() const;
template <>
int Yaml::as<int>() const;
template <>
double Yaml::as<double>() const;
template <>
std::string Yaml::as<std::string>() const;
template <>
std::vector<double> Yaml::as<std::vector<double>>() const;
template <>
std::vector<int> Yaml::as<std::vector<int>>() const;

}  // namespace dg::util
