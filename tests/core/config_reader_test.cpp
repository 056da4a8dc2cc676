#include "teleop/core/config_reader.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "config_error.hpp"

namespace teleop {
namespace {

// Runs `read` on a mapping parsed from `text` and returns the ConfigError it throws.
ConfigError ErrorOf(const std::string& text, const std::function<void(ConfigMap&)>& read) {
  return test::ConfigErrorOf([&] {
    ConfigMap map = ConfigMap::LoadString(text, "test.yaml");
    read(map);
  });
}

TEST(ConfigReader, ReadsTypedValuesAndNestedMaps) {
  ConfigMap map = ConfigMap::LoadString(
      "radius_m: 0.25\ncount: 3\nenabled: true\nname: leg\nangles_deg: [1, 2.5, -3]\n"
      "drive:\n  lead_m: 0.01\n",
      "test.yaml");
  EXPECT_DOUBLE_EQ(map.Number("radius_m", NumberRange::Positive()), 0.25);
  EXPECT_EQ(map.Integer("count", 0, 10), 3);
  EXPECT_TRUE(map.Boolean("enabled"));
  EXPECT_EQ(map.String("name"), "leg");
  EXPECT_EQ(map.Numbers("angles_deg", 3), (std::vector<double>{1.0, 2.5, -3.0}));
  ConfigMap drive = map.Map("drive");
  EXPECT_DOUBLE_EQ(drive.Number("lead_m"), 0.01);
  EXPECT_NO_THROW(drive.Finish());
  EXPECT_NO_THROW(map.Finish());
}

TEST(ConfigReader, UnknownKeyNamesFileLineAndKey) {
  const ConfigError error = ErrorOf("a_m: 1\ndrive:\n  lead_m: 0.01\n  leed_m: 2\n",
                                    [](ConfigMap& map) {
                                      (void)map.Number("a_m");
                                      ConfigMap drive = map.Map("drive");
                                      (void)drive.Number("lead_m");
                                      drive.Finish();
                                    });
  EXPECT_EQ(error.file(), "test.yaml");
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.key(), "drive.leed_m");
  EXPECT_NE(std::string{error.what()}.find("test.yaml:4: drive.leed_m: unknown key"),
            std::string::npos)
      << error.what();
}

// A misspelt key is what a missing key usually is: the error names the key written, at its
// line, as unknown, and the key it was probably meant to be.
TEST(ConfigReader, AMisspeltKeyIsNamedAsUnknownWithTheKeyMeant) {
  const ConfigError missing = ErrorOf("top: 1\ndrive:\n  lead_m: 0.01\n  efficency: 0.9\n",
                                      [](ConfigMap& map) {
                                        ConfigMap drive = map.Map("drive");
                                        (void)drive.Number("lead_m");
                                        (void)drive.Number("efficiency");
                                      });
  EXPECT_EQ(missing.key(), "drive.efficency");
  EXPECT_EQ(missing.line(), 4);
  EXPECT_NE(std::string{missing.what()}.find("unknown key (did you mean 'efficiency'? it is missing)"),
            std::string::npos)
      << missing.what();
  // Read first, the misspelling is found by Finish, with the nearest key that was read.
  const ConfigError late = ErrorOf("lead_m: 0.01\nmax_speed_mps: 1\nmax_sped_mps: 2\n",
                                   [](ConfigMap& map) {
                                     (void)map.Number("lead_m");
                                     (void)map.Number("max_speed_mps");
                                     map.Finish();
                                   });
  EXPECT_EQ(late.key(), "max_sped_mps");
  EXPECT_NE(std::string{late.what()}.find("unknown key (did you mean 'max_speed_mps'?)"),
            std::string::npos)
      << late.what();
  // Nothing like any known key: no suggestion.
  const ConfigError unrelated = ErrorOf("lead_m: 0.01\ncolour: red\n", [](ConfigMap& map) {
    (void)map.Number("lead_m");
    map.Finish();
  });
  EXPECT_NE(std::string{unrelated.what()}.find("colour: unknown key"), std::string::npos);
  EXPECT_EQ(std::string{unrelated.what()}.find("did you mean"), std::string::npos)
      << unrelated.what();
}

TEST(ConfigReader, MissingKeyNamesTheMappingLine) {
  const ConfigError error =
      ErrorOf("top: 1\ndrive:\n  lead_m: 0.01\n", [](ConfigMap& map) {
        ConfigMap drive = map.Map("drive");
        (void)drive.Number("efficiency");
      });
  EXPECT_EQ(error.key(), "drive.efficiency");
  EXPECT_EQ(error.line(), 3);
  EXPECT_NE(std::string{error.what()}.find("missing key"), std::string::npos);
}

TEST(ConfigReader, WrongTypesAreRejected) {
  EXPECT_EQ(ErrorOf("a: abc\n", [](ConfigMap& m) { (void)m.Number("a"); }).key(), "a");
  EXPECT_EQ(ErrorOf("a: true\n", [](ConfigMap& m) { (void)m.Number("a"); }).line(), 1);
  EXPECT_EQ(ErrorOf("a: [1, 2]\n", [](ConfigMap& m) { (void)m.Number("a"); }).key(), "a");
  EXPECT_EQ(ErrorOf("a: 1.5\n", [](ConfigMap& m) { (void)m.Integer("a", 0, 9); }).key(), "a");
  EXPECT_EQ(ErrorOf("a: yes\n", [](ConfigMap& m) { (void)m.Boolean("a"); }).key(), "a");
  EXPECT_EQ(ErrorOf("a: 3\n", [](ConfigMap& m) { (void)m.Map("a"); }).key(), "a");
  EXPECT_EQ(ErrorOf("a: {b: 1}\n", [](ConfigMap& m) { (void)m.String("a"); }).key(), "a");
  EXPECT_EQ(ErrorOf("a:\n", [](ConfigMap& m) { (void)m.Number("a"); }).key(), "a");
}

TEST(ConfigReader, NonFiniteAndOutOfRangeNumbersAreRejected) {
  for (const char* text : {"a: .nan\n", "a: .inf\n", "a: -.inf\n", "a: 1e999\n"}) {
    const ConfigError error = ErrorOf(text, [](ConfigMap& m) { (void)m.Number("a"); });
    EXPECT_EQ(error.key(), "a") << text;
  }
  const ConfigError negative =
      ErrorOf("r_m: -0.1\n", [](ConfigMap& m) { (void)m.Number("r_m", NumberRange::Positive()); });
  EXPECT_NE(std::string{negative.what()}.find("out of range: must be in (0, inf)"),
            std::string::npos)
      << negative.what();
  const ConfigError zero =
      ErrorOf("r_m: 0\n", [](ConfigMap& m) { (void)m.Number("r_m", NumberRange::Positive()); });
  EXPECT_EQ(zero.key(), "r_m");
  EXPECT_NO_THROW(
      (void)ConfigMap::LoadString("r_m: 0\n", "t").Number("r_m", NumberRange::NonNegative()));
}

TEST(ConfigReader, SequencesNeedTheirLengthAndEachElementIsChecked) {
  const ConfigError too_short =
      ErrorOf("v: [1, 2]\n", [](ConfigMap& m) { (void)m.Numbers("v", 3); });
  EXPECT_NE(std::string{too_short.what()}.find("expected 3 numbers, got 2"), std::string::npos);
  const ConfigError bad_element = ErrorOf("v:\n  - 1\n  - .nan\n  - 3\n",
                                          [](ConfigMap& m) { (void)m.Numbers("v", 3); });
  EXPECT_EQ(bad_element.key(), "v[1]");
  EXPECT_EQ(bad_element.line(), 3);
}

TEST(ConfigReader, DuplicateKeysAreRejected) {
  const ConfigError error = ErrorOf("a: 1\nb: 2\na: 3\n", [](ConfigMap&) {});
  EXPECT_EQ(error.key(), "a");
  EXPECT_EQ(error.line(), 3);
  EXPECT_NE(std::string{error.what()}.find("duplicate key"), std::string::npos);
}

TEST(ConfigReader, SyntaxErrorsAndNonMappingsNameTheLine) {
  const ConfigError syntax = ErrorOf("a: 1\nb: [1, 2\n", [](ConfigMap&) {});
  EXPECT_GT(syntax.line(), 0);
  EXPECT_NE(std::string{syntax.what()}.find("YAML syntax error"), std::string::npos);
  EXPECT_NE(std::string{ErrorOf("- 1\n- 2\n", [](ConfigMap&) {}).what()}.find("mapping"),
            std::string::npos);
}

TEST(ConfigReader, ChoiceListsTheAllowedValues) {
  const ConfigError error = ErrorOf(
      "feedback: gps\n", [](ConfigMap& m) { (void)m.Choice("feedback", {"encoder", "pot"}); });
  EXPECT_NE(std::string{error.what()}.find("'gps' is not one of: encoder, pot"),
            std::string::npos);
}

TEST(ConfigReader, MissingFileIsAClearError) {
  try {
    (void)ConfigMap::LoadFile("/nonexistent/teleop.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string{error.what()}.find("/nonexistent/teleop.yaml: cannot open"),
              std::string::npos);
  }
}

TEST(ConfigReader, FailNamesTheKeyOfARuleAcrossValues) {
  const ConfigError error = ErrorOf("min_m: 2\nmax_m: 1\n", [](ConfigMap& m) {
    const double lo = m.Number("min_m");
    const double hi = m.Number("max_m");
    if (!(lo < hi)) {
      m.Fail("max_m", "must be greater than min_m");
    }
  });
  EXPECT_EQ(error.line(), 2);
  EXPECT_EQ(error.key(), "max_m");
}

}  // namespace
}  // namespace teleop
