#pragma once
// YAML loading over yaml-cpp where every error says where it is:
//   studies/x.yaml:12:5: key 'presets.smoke.duration': expected a number, got 'abc'
// YamlNode is a read-only view that carries the file name and its key path.
#include <yaml-cpp/yaml.h>

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/error.hpp"

namespace campaign {

// A study or scene file that cannot be accepted (bad input), located in its file.
class YamlError : public wheelsoil::Error {
 public:
  // line and column are 1-based; 0 when unknown (then what() is "file: message").
  YamlError(std::string file, int line, int column, const std::string& message);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  // what() without the "file:line:column: " in front
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string message_;
  std::string file_;
  int line_;
  int column_;
};

namespace detail {
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
}  // namespace detail

// Scalars yaml-cpp converts, and vectors of them.
template <class T>
concept YamlScalar = std::same_as<T, std::string> || std::same_as<T, bool> ||
    std::floating_point<T> || std::integral<T>;
template <class T>
concept YamlValue = YamlScalar<T> ||
    (detail::IsVector<T>::value&& YamlScalar<typename T::value_type>);

class YamlNode {
 public:
  YamlNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path,
           YAML::Mark mark);
  YamlNode(const YamlNode&) = default;
  // A map assembled from values of other maps (a study's base, preset and matrix
  // layers): each entry keeps its own node and location, and no YAML is copied, so
  // assembling costs the same for every run however large the study.
  [[nodiscard]] static YamlNode assembled(std::vector<std::pair<std::string, YamlNode>> entries,
                                          std::shared_ptr<const std::string> file, std::string path,
                                          YAML::Mark mark = YAML::Mark());
  // The same value under another key path (where it sits in an assembled map).
  [[nodiscard]] YamlNode renamed(std::string path) const;
  // YAML::Node's own assignment writes through to the node it refers to (it would
  // change the document); a view must rebind instead.
  YamlNode& operator=(const YamlNode& other);

  [[nodiscard]] const std::string& file() const { return *file_; }
  // Dotted key path from the document root, e.g. "presets.smoke.slip[2]"; "" for the root.
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const { return mark_.line + 1; }
  [[nodiscard]] int column() const { return mark_.column + 1; }
  [[nodiscard]] const YAML::Mark& mark() const { return mark_; }

  [[nodiscard]] bool is_map() const { return assembled_ != nullptr || node_.IsMap(); }
  [[nodiscard]] bool is_sequence() const { return node_.IsSequence(); }
  [[nodiscard]] bool is_scalar() const { return node_.IsScalar(); }
  [[nodiscard]] bool is_null() const { return assembled_ == nullptr && node_.IsNull(); }
  [[nodiscard]] std::size_t size() const { return assembled_ != nullptr ? assembled_->size() : node_.size(); }

  [[nodiscard]] bool has(std::string_view key) const;
  // The value at key; throws "missing required key 'k' in 'path'".
  [[nodiscard]] YamlNode at(std::string_view key) const;
  [[nodiscard]] std::optional<YamlNode> find(std::string_view key) const;
  // Sequence element; throws if out of range.
  [[nodiscard]] YamlNode at(std::size_t index) const;

  template <YamlValue T>
  [[nodiscard]] T as() const;
  template <YamlValue T>
  [[nodiscard]] T required(std::string_view key) const {
    return at(key).as<T>();
  }
  // The fallback only when the key is absent; a present value must convert.
  template <YamlValue T>
  [[nodiscard]] T optional(std::string_view key, T fallback) const {
    const std::optional<YamlNode> child = find(key);
    return child ? child->as<T>() : std::move(fallback);
  }

  // Throws at the first key not in `allowed` (naming it and the allowed ones),
  // and at a duplicated key (which yaml-cpp otherwise accepts silently).
  void check_keys(std::span<const std::string_view> allowed) const;
  void check_keys(std::initializer_list<std::string_view> allowed) const {
    check_keys(std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }

  // Map entries in document order, and sequence items.
  [[nodiscard]] std::vector<std::pair<std::string, YamlNode>> entries() const;
  [[nodiscard]] std::vector<YamlNode> items() const;

  // Throws a YamlError located at this node, e.g. for a semantic check by the caller.
  [[noreturn]] void fail(const std::string& message) const;
  [[nodiscard]] const YAML::Node& raw() const { return node_; }

 private:
  [[nodiscard]] std::string describe_path() const;   // "'a.b'" or "the document root"
  [[nodiscard]] std::string describe_value() const;  // "'abc'", "a map", ...
  void require_map(std::string_view wanted) const;
  [[nodiscard]] YamlNode child(const YAML::Node& key, const YAML::Node& value) const;
  [[noreturn]] void fail_conversion(std::string_view expected) const;
  template <YamlScalar T>
  [[nodiscard]] static std::string_view expected_name();

  using Entries = std::vector<std::pair<std::string, YamlNode>>;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  YAML::Mark mark_;
  std::shared_ptr<const Entries> assembled_;  // set: an assembled map (node_ is unused)
};

template <YamlScalar T>
std::string_view YamlNode::expected_name() {
  if constexpr (std::same_as<T, std::string>)
    return "a string";
  else if constexpr (std::same_as<T, bool>)
    return "true or false";
  else if constexpr (std::floating_point<T>)
    return "a number";
  else if constexpr (std::unsigned_integral<T>)
    return "a non-negative integer";
  else
    return "an integer";
}

template <YamlValue T>
T YamlNode::as() const {
  if constexpr (detail::IsVector<T>::value) {
    if (!node_.IsSequence()) fail_conversion("a sequence");
    T values;
    for (const YamlNode& item : items()) values.push_back(item.as<typename T::value_type>());
    return values;
  } else {
    if (!node_.IsScalar()) fail_conversion(expected_name<T>());
    try {
      return node_.as<T>();
    } catch (const YAML::BadConversion&) {
      fail_conversion(expected_name<T>());
    }
  }
}

class YamlDoc {
 public:
  explicit YamlDoc(YamlNode root) : root_(std::move(root)) {}
  [[nodiscard]] const YamlNode& root() const { return root_; }
  [[nodiscard]] const std::string& file() const { return root_.file(); }

 private:
  YamlNode root_;
};

// Exactly one document per file; an empty file gives a null root.
[[nodiscard]] YamlDoc load_yaml_file(const std::filesystem::path& path);
[[nodiscard]] YamlDoc load_yaml_string(std::string_view text, std::string virtual_name);

}  // namespace campaign
