#include "util/yaml.hpp"

#include <cmath>
#include <filesystem>

#include "limits/limits.hpp"

namespace dg::util {

Yaml Yaml::load_file(const std::string& path) {
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  if (!error && bytes > limits::kMaxFileBytes)
    throw ConfigError(path + ": " + limits::too_many(double(bytes), double(limits::kMaxFileBytes), "bytes"));
  try {
    return Yaml(YAML::LoadFile(path), path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Yaml Yaml::parse(const std::string& text, const std::string& name) {
  try {
    return Yaml(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void Yaml::fail(const std::string& reason) const {
  throw ConfigError(file_ + ": " + (path_.empty() ? "(top level)" : path_) + ": " + reason);
}

bool Yaml::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }

Yaml Yaml::operator[](const std::string& key) const {
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!node_.IsMap()) fail("expected a map with key '" + key + "'");
  if (!has(key)) throw ConfigError(file_ + ": " + child + ": missing required key");
  return Yaml(node_[key], file_, child);
}

Yaml Yaml::at(std::size_t i) const {
  const std::string child = path_ + "[" + std::to_string(i) + "]";
  if (!node_.IsSequence()) fail("expected a list");
  if (i >= node_.size()) throw ConfigError(file_ + ": " + child + ": index out of range");
  return Yaml(node_[i], file_, child);
}

std::size_t Yaml::size() const {
  if (!node_.IsSequence()) fail("expected a list");
  return node_.size();
}

std::size_t Yaml::size_at_most(std::size_t bound, const std::string& what) const {
  const std::size_t n = size();
  if (n > bound) fail(limits::too_many(double(n), double(bound), what));
  return n;
}

std::vector<std::string> Yaml::keys() const {
  if (!node_.IsMap()) fail("expected a map");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void Yaml::only_keys(const std::vector<std::string>& allowed) const {
  for (const auto& k : keys()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == k;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Yaml(node_[k], file_, path_.empty() ? k : path_ + "." + k).fail("unknown key (expected one of: " + list + ")");
    }
  }
}

namespace {
template <class T>
T scalar(const Yaml& y, const char* what) {
  if (!y.node().IsScalar()) y.fail(std::string("expected ") + what);
  try {
    return y.node().as<T>();
  } catch (const YAML::Exception&) {
    y.fail(std::string("expected ") + what + ", got '" + y.node().Scalar() + "'");
  }
}
}  // namespace

template <>
bool Yaml::as<bool>() const {
  return scalar<bool>(*this, "true or false");
}
template <>
int Yaml::as<int>() const {
  return scalar<int>(*this, "an integer");
}
template <>
double Yaml::as<double>() const {
  const double v = scalar<double>(*this, "a number");
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}
template <>
std::string Yaml::as<std::string>() const {
  return scalar<std::string>(*this, "a string");
}
template <>
std::vector<double> Yaml::as<std::vector<double>>() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).as<double>());
  return out;
}
template <>
std::vector<int> Yaml::as<std::vector<int>>() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).as<int>());
  return out;
}

}  // namespace dg::util
