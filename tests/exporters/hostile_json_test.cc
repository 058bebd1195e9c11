// Hostile JSON in the bundle's files (nlohmann_json 3.11.2 parses and
// destroys without recursion): a million levels of nesting, a number of a
// million digits, strings of megabytes. Each is refused in well under a
// second or two with a BundleError of one short line, not a stack overflow,
// and not a message as long as the file.
#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace motive {
namespace {

/// The BundleError's message of `read`; "accepted" when it throws none.
template <class Read>
std::string ErrorOrAccepted(const Read& read) {
  try {
    read();
  } catch (const BundleError& e) {
    return e.what();
  }
  return "accepted";
}

std::string DomainError(const std::string& text) {
  return ErrorOrAccepted([&] { (void)ParseDomainJson(text, "domain.json"); });
}

std::string DemoError(const std::string& text) {
  return ErrorOrAccepted([&] { (void)ParseDemoJson(text, "demo.json", "000001"); });
}

bool StartsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

TEST(HostileJson, AMillionLevelsOfNestingAreRefused) {
  constexpr size_t kLevels = 1000000;
  const std::string open(kLevels, '[');
  EXPECT_EQ(DomainError(open),
            "domain.json: JSON does not parse: parse error at line 1, column 1000001: syntax error while parsing "
            "value - unexpected end of input; expected '[', '{', or a literal");
  EXPECT_EQ(DemoError(open + std::string(kLevels, ']')),
            "demo.json: expected a JSON object at the top level, found array");
  std::string objects;
  for (size_t i = 0; i < kLevels; ++i) objects += "{\"table\":";
  objects += "1" + std::string(kLevels, '}');
  EXPECT_EQ(DomainError(objects), "domain.json: table: missing required field \"min\"");
}

TEST(HostileJson, ANumberOfAMillionDigitsIsNamedShortly) {
  const std::string message = DemoError("{\"fps\": 1" + std::string(1000000, '0') + ", \"num_frames\": 4}");
  EXPECT_TRUE(StartsWith(message, "demo.json: JSON does not parse: number 1000000000")) << message.substr(0, 200);
  EXPECT_NE(message.find("... is not finite, at line 1, column 9"), std::string::npos) << message.substr(0, 200);
  EXPECT_LT(message.size(), 200u);
}

TEST(HostileJson, MegabyteStringsGiveOneShortLine) {
  const std::string long_text(8u << 20, 'x');
  // Read where it is valid...
  EXPECT_EQ(DemoError("{\"fps\": 30, \"num_frames\": 4, \"task\": \"" + long_text + "\"}"), "accepted");
  // ... and refused in few words where it is not: a control character in
  // it, or no end.
  for (const std::string& bad : {"{\"task\": \"" + long_text + "\x01\"}", "{\"task\": \"" + long_text}) {
    const std::string message = DemoError(bad);
    EXPECT_TRUE(StartsWith(message, "demo.json: JSON does not parse: parse error at line 1, column 83886")) << message;
    EXPECT_LE(message.size(), 503u);
    EXPECT_EQ(message.substr(message.size() - 3), "...");
  }
  // A region named with megabytes, or with a newline: still one short line.
  const auto domain_with_region = [](const std::string& key) {
    return R"({"table": {"min": [0, 0], "max": [1, 1]}, "regions": {")" + key + R"(": [[0, 0], [1, 1]]}})";
  };
  const std::string long_key = DomainError(domain_with_region(long_text));
  EXPECT_TRUE(StartsWith(long_key, "domain.json: regions.xxxx")) << long_key.substr(0, 200);
  EXPECT_LE(long_key.size(), 503u);
  EXPECT_EQ(DomainError(domain_with_region("a\\nb")),  // the JSON escape: the key holds a newline
            "domain.json: regions: \"a\\nb\" is not a region name: letters, digits, '_', '-' and '.' only (as "
            "region_predicates name them)");
}

}  // namespace
}  // namespace motive
