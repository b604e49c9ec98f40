#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/yaml_doc.hpp"

using campaign::load_yaml_file;
using campaign::load_yaml_string;
using campaign::YamlError;
using Catch::Matchers::Contains;

namespace {

template <class Action>
YamlError yaml_error_from(Action&& action) {
  try {
    action();
  } catch (const YamlError& e) {
    return e;
  }
  FAIL("expected campaign::YamlError");
  throw std::logic_error("unreachable");
}

// Line numbers in the tests below refer to this text.
constexpr const char* kStudy =
    "name: smoke\n"              // 1
    "matrix:\n"                  // 2
    "  slip: [0.1, 0.2, abc]\n"  // 3
    "  load: 40\n"               // 4
    "presets:\n"                 // 5
    "  smoke:\n"                 // 6
    "    duration: abc\n"        // 7
    "    seed: 7\n"              // 8
    "    amplitud: 3\n"          // 9
    "  full:\n"                  // 10
    "    duration: 2.5\n"        // 11
    "    tags: [a, b]\n"         // 12
    "    note:\n";               // 13

const campaign::YamlNode& study_root() {
  static const campaign::YamlDoc doc = load_yaml_string(kStudy, "studies/x.yaml");
  return doc.root();
}

}  // namespace

TEST_CASE("parse errors report file:line:column, 1-based", "[yaml]") {
  SECTION("a key indented under a scalar") {
    const YamlError e = yaml_error_from([] {
      (void)load_yaml_string("study: smoke\nduration: 2.0\n  slip: 0.2\n", "studies/x.yaml");
    });
    CHECK(std::string(e.what()) == "studies/x.yaml:3:7: illegal map value");
    CHECK(e.file() == "studies/x.yaml");
    CHECK(e.line() == 3);
    CHECK(e.column() == 7);
  }
  SECTION("an unclosed flow sequence") {
    const YamlError e = yaml_error_from(
        [] { (void)load_yaml_string("matrix:\n  slip: [0.1, 0.2\n  load: 3\n", "m.yaml"); });
    CHECK_THAT(e.what(), Contains("m.yaml:3:") && Contains("end of sequence flow not found"));
  }
  SECTION("more than one document") {
    const YamlError e =
        yaml_error_from([] { (void)load_yaml_string("a: 1\n---\nb: 2\n", "d.yaml"); });
    CHECK(std::string(e.what()) == "d.yaml:2:1: expected one YAML document, found 2");
  }
}

TEST_CASE("typed access follows nested keys", "[yaml]") {
  const auto& root = study_root();
  CHECK(root.required<std::string>("name") == "smoke");
  CHECK(root.at("matrix").required<int>("load") == 40);
  CHECK(root.at("presets").at("full").required<double>("duration") == 2.5);
  CHECK(root.at("presets").at("full").required<std::vector<std::string>>("tags") ==
        std::vector<std::string>{"a", "b"});
  CHECK(root.at("presets").at("smoke").optional<std::int64_t>("seed", 1) == 7);
  CHECK(root.at("presets").at("full").optional<std::int64_t>("seed", 1) == 1);
  CHECK(root.at("presets").at("full").at("note").is_null());
  CHECK(root.at("matrix").at("slip").at(1).as<double>() == 0.2);
  CHECK(root.at("matrix").at("slip").at(1).path() == "matrix.slip[1]");
  CHECK(root.at("presets").at("smoke").at("seed").path() == "presets.smoke.seed");
  CHECK(root.at("presets").at("smoke").at("seed").line() == 8);
  CHECK(root.at("presets").at("smoke").at("seed").column() == 11);
}

TEST_CASE("entries() keeps document order and items() walks sequences", "[yaml]") {
  const auto& root = study_root();
  std::vector<std::string> keys;
  for (const auto& [key, value] : root.at("presets").entries()) keys.push_back(key);
  CHECK(keys == std::vector<std::string>{"smoke", "full"});
  const auto tags = root.at("presets").at("full").at("tags").items();
  REQUIRE(tags.size() == 2);
  CHECK(tags[1].as<std::string>() == "b");
  CHECK(tags[1].path() == "presets.full.tags[1]");
}

TEST_CASE("a wrong type names the key path, the expectation and the value", "[yaml]") {
  const auto& smoke = study_root().at("presets").at("smoke");
  const YamlError e = yaml_error_from([&] { (void)smoke.required<double>("duration"); });
  CHECK(std::string(e.what()) ==
        "studies/x.yaml:7:15: key 'presets.smoke.duration': expected a number, got 'abc'");

  CHECK(std::string(yaml_error_from([] {
                      (void)study_root().at("matrix").required<std::vector<double>>("slip");
                    }).what()) ==
        "studies/x.yaml:3:20: item 'matrix.slip[2]': expected a number, got 'abc'");
  CHECK_THAT(yaml_error_from([] { (void)study_root().required<int>("matrix"); }).what(),
             Contains("studies/x.yaml:2:1: key 'matrix': expected an integer, got a map"));
  CHECK_THAT(yaml_error_from([&] { (void)smoke.required<bool>("seed"); }).what(),
             Contains("studies/x.yaml:8:11: key 'presets.smoke.seed': expected true or false"));
  CHECK_THAT(yaml_error_from([] {
               (void)study_root().at("presets").at("full").required<std::string>("note");
             }).what(),
             Contains("studies/x.yaml:13:5: key 'presets.full.note': expected a string, got null"));
}

TEST_CASE("a missing required key names the key and where it was looked for", "[yaml]") {
  const YamlError e = yaml_error_from([] { (void)study_root().at("matrix").at("amplitude"); });
  CHECK(std::string(e.what()) ==
        "studies/x.yaml:2:1: missing required key 'amplitude' in 'matrix'");
  CHECK_THAT(yaml_error_from([] { (void)study_root().at("seeds"); }).what(),
             Contains("studies/x.yaml:1:1: missing required key 'seeds' in the top level"));
  CHECK_THAT(yaml_error_from([] { (void)study_root().at("name").at("first"); }).what(),
             Contains("key 'name': expected a map (looking up 'first'), got 'smoke'"));
  CHECK_THAT(yaml_error_from([] { (void)study_root().at("matrix").at("slip").at(3); }).what(),
             Contains("key 'matrix.slip': no item 3 (it has 3)"));
}

TEST_CASE("check_keys rejects an unknown key at its own line, listing the allowed ones", "[yaml]") {
  const auto& smoke = study_root().at("presets").at("smoke");
  const YamlError e = yaml_error_from([&] { smoke.check_keys({"duration", "seed", "amplitude"}); });
  CHECK(std::string(e.what()) ==
        "studies/x.yaml:9:5: unknown key 'amplitud' in 'presets.smoke' "
        "(allowed: duration, seed, amplitude)");
  CHECK_NOTHROW(smoke.check_keys({"duration", "seed", "amplitud"}));
}

TEST_CASE("a stream on which yaml-cpp's LoadAll never ends is refused at once (found by fuzzing)", "[yaml]") {
  for (const char* text : {"!2,", ",input: # "}) {
    INFO(text);
    CHECK_THAT(yaml_error_from([&] { (void)load_yaml_string(text, "stuck.yaml"); }).what(),
               Contains("stuck.yaml:1:") && Contains("no progress"));
  }
}

TEST_CASE("a duplicated key, which yaml-cpp accepts, is refused when the document is read", "[yaml]") {
  CHECK(std::string(yaml_error_from([&] {
                      (void)load_yaml_string("slip: 0.1\nload: 3\nslip: 0.2\n", "dup.yaml");
                    }).what()) ==
        "dup.yaml:3:1: duplicate key 'slip' in the top level (first at line 1)");
  // at any depth, with its path
  CHECK(std::string(yaml_error_from([&] {
                      (void)load_yaml_string("drive:\n  dt: 1\n  dt: 2\n", "deep.yaml");
                    }).what()) ==
        "deep.yaml:3:3: duplicate key 'dt' in 'drive' (first at line 2)");
}

TEST_CASE("callers can raise their own errors located at a node", "[yaml]") {
  const auto load = study_root().at("matrix").at("load");
  CHECK(std::string(yaml_error_from([&] { load.fail("load must be below 30 N"); }).what()) ==
        "studies/x.yaml:4:9: load must be below 30 N");
}

TEST_CASE("an empty document has a null root", "[yaml]") {
  const auto doc = load_yaml_string("# only a comment\n", "empty.yaml");
  CHECK(doc.root().is_null());
  CHECK(doc.file() == "empty.yaml");
  CHECK_THAT(yaml_error_from([&] { (void)doc.root().at("name"); }).what(),
             Contains("empty.yaml:1:1: the document root: expected a map"));
}

TEST_CASE("file errors carry the path, and a missing file says so", "[yaml]") {
  const std::filesystem::path dir = WHEELSOIL_TEST_TMP;
  std::filesystem::create_directories(dir);
  const auto path = dir / "yaml_doc_study.yaml";
  { std::ofstream(path) << "name: smoke\nmatrix:\n  slip: high\n"; }

  const auto doc = load_yaml_file(path);
  CHECK(doc.file() == path.string());
  CHECK(std::string(yaml_error_from([&] {
                      (void)doc.root().at("matrix").required<double>("slip");
                    }).what()) ==
        path.string() + ":3:9: key 'matrix.slip': expected a number, got 'high'");

  const auto missing = dir / "no_such_study.yaml";
  const YamlError e = yaml_error_from([&] { (void)load_yaml_file(missing); });
  CHECK(std::string(e.what()) == missing.string() + ": no such file");
  CHECK(e.line() == 0);
}
