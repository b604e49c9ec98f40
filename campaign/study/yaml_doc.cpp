#include "study/yaml_doc.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace campaign {

namespace {

// yaml-cpp marks are 0-based, with -1 for "no position" (null_mark()).
YamlError located(const std::string& file, const YAML::Mark& mark, const std::string& message) {
  if (mark.is_null()) return YamlError(file, 0, 0, message);
  return YamlError(file, mark.line + 1, mark.column + 1, message);
}

std::string location_of(const std::string& file, int line, int column) {
  return line > 0 ? fmt::format("{}:{}:{}", file, line, column) : file;
}

std::string quoted_path(const std::string& path) {
  return path.empty() ? std::string("the top level") : fmt::format("'{}'", path);
}

}  // namespace

YamlError::YamlError(std::string file, int line, int column, const std::string& message)
    : wheelsoil::Error(wheelsoil::ErrorCategory::kBadInput, fmt::format("{}: {}", location_of(file, line, column), message)),
      message_(message),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

YamlNode::YamlNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path,
                   YAML::Mark mark)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), mark_(mark) {}

YamlNode& YamlNode::operator=(const YamlNode& other) {
  if (this == &other) return *this;
  node_.reset(other.node_);
  file_ = other.file_;
  path_ = other.path_;
  mark_ = other.mark_;
  assembled_ = other.assembled_;
  return *this;
}

YamlNode YamlNode::assembled(Entries entries, std::shared_ptr<const std::string> file, std::string path,
                             YAML::Mark mark) {
  YamlNode map(YAML::Node(), std::move(file), std::move(path), mark);
  map.assembled_ = std::make_shared<const Entries>(std::move(entries));
  return map;
}

YamlNode YamlNode::renamed(std::string path) const {
  YamlNode copy = *this;
  copy.path_ = std::move(path);
  return copy;
}

void YamlNode::fail(const std::string& message) const { throw located(*file_, mark_, message); }

std::string YamlNode::describe_path() const {
  if (path_.empty()) return "the document root";
  return fmt::format("{} '{}'", path_.back() == ']' ? "item" : "key", path_);
}

std::string YamlNode::describe_value() const {
  if (is_map()) return "a map";
  if (node_.IsSequence()) return "a sequence";
  if (!node_.IsScalar()) return "null";
  constexpr std::size_t kMaxShown = 40;
  const std::string& text = node_.Scalar();
  if (text.size() <= kMaxShown) return fmt::format("'{}'", text);
  return fmt::format("'{}...'", text.substr(0, kMaxShown));
}

void YamlNode::fail_conversion(std::string_view expected) const {
  fail(fmt::format("{}: expected {}, got {}", describe_path(), expected, describe_value()));
}

void YamlNode::require_map(std::string_view wanted) const {
  if (!is_map()) {
    fail(fmt::format("{}: expected a map (looking up '{}'), got {}", describe_path(), wanted,
                     describe_value()));
  }
}

YamlNode YamlNode::child(const YAML::Node& key, const YAML::Node& value) const {
  // A scalar's own mark is exact. Block maps and sequences are marked at their
  // first entry (the next line), and a null value at the *next* token, so
  // those are located at their key instead.
  const YAML::Mark mark = value.IsScalar() ? value.Mark() : key.Mark();
  const std::string& name = key.Scalar();
  return YamlNode(value, file_, path_.empty() ? name : fmt::format("{}.{}", path_, name), mark);
}

std::optional<YamlNode> YamlNode::find(std::string_view key) const {
  if (assembled_ != nullptr) {
    for (const auto& [name, value] : *assembled_)
      if (name == key) return value;
    return std::nullopt;
  }
  if (!node_.IsMap()) return std::nullopt;
  // Iterate rather than node_[key]: the key's own mark is needed, and the first
  // of duplicated keys wins, as in yaml-cpp's lookup.
  for (const auto& entry : node_) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key)
      return child(entry.first, entry.second);
  }
  return std::nullopt;
}

bool YamlNode::has(std::string_view key) const { return find(key).has_value(); }

YamlNode YamlNode::at(std::string_view key) const {
  require_map(key);
  std::optional<YamlNode> found = find(key);
  if (!found) fail(fmt::format("missing required key '{}' in {}", key, quoted_path(path_)));
  return std::move(*found);
}

YamlNode YamlNode::at(std::size_t index) const {
  if (!node_.IsSequence()) fail_conversion("a sequence");
  if (index >= node_.size()) {
    fail(fmt::format("{}: no item {} (it has {})", describe_path(), index, node_.size()));
  }
  const YAML::Node item = node_[index];
  // A null item is marked at the next token; the sequence's own mark is closer.
  return YamlNode(item, file_, fmt::format("{}[{}]", path_, index),
                  item.IsNull() ? mark_ : item.Mark());
}

std::vector<YamlNode> YamlNode::items() const {
  if (!node_.IsSequence()) fail_conversion("a sequence");
  std::vector<YamlNode> result;
  result.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) result.push_back(at(i));
  return result;
}

std::vector<std::pair<std::string, YamlNode>> YamlNode::entries() const {
  if (assembled_ != nullptr) return *assembled_;
  if (!node_.IsMap()) fail_conversion("a map");
  std::vector<std::pair<std::string, YamlNode>> result;
  for (const auto& entry : node_)
    result.emplace_back(entry.first.Scalar(), child(entry.first, entry.second));
  return result;
}

void YamlNode::check_keys(std::span<const std::string_view> allowed) const {
  if (assembled_ != nullptr) {
    // entries of an assembled map are unique by construction; each is placed at its value
    for (const auto& [name, value] : *assembled_)
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        value.fail(fmt::format("unknown key '{}' in {} (allowed: {})", name, quoted_path(path_),
                               fmt::join(allowed, ", ")));
    return;
  }
  if (!node_.IsMap()) fail_conversion("a map");
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& entry : node_) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) {
      throw located(*file_, key.Mark(),
                    fmt::format("keys in {} must be plain names", quoted_path(path_)));
    }
    const std::string& name = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw located(*file_, key.Mark(),
                    fmt::format("unknown key '{}' in {} (allowed: {})", name, quoted_path(path_),
                                fmt::join(allowed, ", ")));
    }
    for (const auto& [other, other_mark] : seen) {
      if (other == name) {
        throw located(*file_, key.Mark(),
                      fmt::format("duplicate key '{}' in {} (first at line {})", name,
                                  quoted_path(path_), other_mark.line + 1));
      }
    }
    seen.emplace_back(name, key.Mark());
  }
}

// --- loading -----------------------------------------------------------------

namespace {

// Far above any real study or scene (the largest committed study has a few hundred
// nodes), far below what an alias bomb expands to: the walk below stops there.
constexpr std::size_t kMaxNodes = 200000;

// Every map of the document, once: duplicated keys (which yaml-cpp accepts, keeping
// the first) are errors at the second, and a document whose aliases expand past
// kMaxNodes is refused instead of walked for ever.
void check_document(const std::string& file, const YAML::Node& node, const std::string& path, std::size_t& visited,
                    int depth) {
  if (++visited > kMaxNodes || depth > 64)
    throw located(file, node.Mark(),
                  fmt::format("the document expands to more than {} nodes or {} levels (aliases of aliases?)",
                              kMaxNodes, 64));
  if (node.IsSequence()) {
    for (const auto& item : node) check_document(file, item, path, visited, depth + 1);
  } else if (node.IsMap()) {
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& entry : node) {
      if (entry.first.IsScalar()) {
        const std::string& name = entry.first.Scalar();
        for (const auto& [other, other_mark] : seen)
          if (other == name)
            throw located(file, entry.first.Mark(),
                          fmt::format("duplicate key '{}' in {} (first at line {})", name, quoted_path(path),
                                      other_mark.line + 1));
        seen.emplace_back(name, entry.first.Mark());
      }
      const std::string child = entry.first.IsScalar()
                                    ? (path.empty() ? entry.first.Scalar() : path + "." + entry.first.Scalar())
                                    : path;
      check_document(file, entry.first, path, visited, depth + 1);
      check_document(file, entry.second, child, visited, depth + 1);
    }
  }
}

// Where each document of a stream starts: yaml-cpp's LoadAll loops for ever on some
// malformed streams ("!2," yields empty documents without end, found by fuzzing), so
// the documents are counted here, up to kMaxDocuments, and only the first is built.
constexpr std::size_t kMaxDocuments = 1000;
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::vector<YAML::Mark> document_starts(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts handler;
  while (handler.starts.size() <= kMaxDocuments && parser.HandleNextDocument(handler)) {
  }
  return handler.starts;
}

// Line and column of byte `offset` of `text`, 1-based.
std::pair<int, int> position_of(std::string_view text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

YamlDoc load_yaml_string(std::string_view text, std::string virtual_name) {
  auto file = std::make_shared<const std::string>(std::move(virtual_name));
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark: allowed by YAML
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const auto [line, column] = position_of(text, nul);
    throw YamlError(*file, line, column, "not a text file: a NUL byte (binary data, or UTF-16/32 text)");
  }
  const std::string owned(text);
  YAML::Node document;
  try {
    const std::vector<YAML::Mark> starts = document_starts(owned);
    if (starts.size() > kMaxDocuments)  // no file has that many: the parser is stuck
      throw located(*file, starts[0], "malformed YAML: the parser makes no progress here (a stray ',' or tag?)");
    if (starts.size() > 1)
      throw located(*file, starts[1], fmt::format("expected one YAML document, found {}", starts.size()));
    if (starts.empty()) return YamlDoc(YamlNode(YAML::Node(), file, "", YAML::Mark()));
    document = YAML::Load(owned);
  } catch (const YAML::Exception& e) {  // ParserException and friends carry a mark
    throw located(*file, e.mark, e.msg);
  }
  std::size_t visited = 0;
  check_document(*file, document, "", visited, 0);
  return YamlDoc(YamlNode(document, file, "", document.Mark()));
}

YamlDoc load_yaml_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw YamlError(path.string(), 0, 0, "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw YamlError(path.string(), 0, 0, "is a directory");
  constexpr std::uintmax_t kMaxBytes = 4 << 20;  // a study is a page or two; 4 MB is a mistake
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxBytes)
    throw YamlError(path.string(), 0, 0, fmt::format("{} bytes: larger than the {} a study or scene file may be",
                                                     bytes, kMaxBytes));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in) throw YamlError(path.string(), 0, 0, "cannot read file");
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos)
    throw YamlError(path.string(), 0, 0, "an empty file (expected a YAML map)");
  return load_yaml_string(text.str(), path.string());
}

}  // namespace campaign
