#include "quadsag/config/yaml_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

namespace quadsag::config {
namespace {

struct Gains {
  double kp = 0;
  double kd = 0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp, Bounds{0.0, 1000.0});
    a->Visit("kd", &kd, Bounds{0.0, 100.0});
  }
};

struct Controller {
  std::string name;
  int rate_hz = 0;
  bool enabled = false;
  Gains gains;
  std::array<double, 3> axis{};
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  std::optional<double> timeout;
  double stale_s = 0.05;
  std::string gait = "stand";
  std::map<std::string, Gains> per_leg;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("rate_hz", &rate_hz, Bounds{1, 10000});
    a->Visit("enabled", &enabled);
    a->Visit("gains", &gains);
    a->Visit("axis", &axis);
    a->Visit("offset", &offset);
    a->Visit("channels", &channels);
    a->Visit("timeout", &timeout);
    a->VisitOptional("stale_s", &stale_s, Bounds{0.0, 1.0});
    a->VisitEnum("gait", &gait, {"stand", "trot"}, false);
    a->VisitOptional("per_leg", &per_leg);
  }
  bool IsValid(std::string* error) const {
    if (gains.kd > gains.kp) {
      *error = "gains.kd must not exceed gains.kp";
      return false;
    }
    return true;
  }
};

const char* kGood = R"(
name: trunk
rate_hz: 250
enabled: true
gains: {kp: 400, kd: 26}
axis: [0, 0, 1]
offset: [0.1, 0.2, 0.3]
channels: [ROBOT_STATE, BASE_COMMAND]
per_leg:
  lf: {kp: 300, kd: 20}
)";

std::string Error(const std::string& text) {
  Controller c;
  std::string error;
  EXPECT_FALSE(LoadYamlString(text, "ctrl.yaml", &c, &error));
  return error;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(YamlReader, LoadsEveryFieldKind) {
  Controller c;
  std::string error;
  ASSERT_TRUE(LoadYamlString(kGood, "ctrl.yaml", &c, &error)) << error;
  EXPECT_EQ(c.name, "trunk");
  EXPECT_EQ(c.rate_hz, 250);
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.gains.kp, 400);
  EXPECT_DOUBLE_EQ(c.gains.kd, 26);
  EXPECT_DOUBLE_EQ(c.axis[2], 1);
  EXPECT_DOUBLE_EQ(c.offset.y(), 0.2);
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels[1], "BASE_COMMAND");
  EXPECT_FALSE(c.timeout.has_value());
  EXPECT_DOUBLE_EQ(c.stale_s, 0.05);  // default kept
  EXPECT_EQ(c.gait, "stand");
  EXPECT_DOUBLE_EQ(c.per_leg.at("lf").kp, 300);
}

TEST(YamlReader, MissingKey) {
  EXPECT_EQ(Error(Replace(kGood, "rate_hz: 250\n", "")),
            "ctrl.yaml: rate_hz: missing required key (line 2)");
}

TEST(YamlReader, MissingNestedKey) {
  EXPECT_EQ(Error(Replace(kGood, "{kp: 400, kd: 26}", "{kp: 400}")),
            "ctrl.yaml: gains.kd: missing required key (line 5)");
}

TEST(YamlReader, WrongType) {
  EXPECT_EQ(Error(Replace(kGood, "kp: 400", "kp: fast")),
            "ctrl.yaml: gains.kp: expected a number, got 'fast' (line 5)");
  EXPECT_EQ(Error(Replace(kGood, "rate_hz: 250", "rate_hz: 2.5")),
            "ctrl.yaml: rate_hz: expected an integer, got '2.5' (line 3)");
  EXPECT_EQ(Error(Replace(kGood, "enabled: true", "enabled: 1")),
            "ctrl.yaml: enabled: expected true or false, got '1' (line 4)");
  EXPECT_EQ(Error(Replace(kGood, "{kp: 400, kd: 26}", "[400, 26]")),
            "ctrl.yaml: gains: expected a mapping (line 5)");
}

TEST(YamlReader, UnknownKey) {
  EXPECT_EQ(Error(Replace(kGood, "kd: 26}", "kd: 26, ki: 3}")),
            "ctrl.yaml: gains.ki: unknown key (known keys: kd, kp) (line 5)");
  EXPECT_EQ(Error(std::string(kGood) + "rate: 3\n"),
            "ctrl.yaml: rate: unknown key (known keys: axis, channels, enabled, gains, gait, name, "
            "offset, per_leg, rate_hz, stale_s, timeout) (line 11)");
}

TEST(YamlReader, OutOfRange) {
  EXPECT_EQ(Error(Replace(kGood, "kp: 400", "kp: -1")),
            "ctrl.yaml: gains.kp: -1 is out of range [0, 1000] (line 5)");
  EXPECT_EQ(Error(Replace(kGood, "rate_hz: 250", "rate_hz: 0")),
            "ctrl.yaml: rate_hz: 0 is out of range [1, 10000] (line 3)");
  EXPECT_EQ(Error(std::string(kGood) + "stale_s: 2\n"),
            "ctrl.yaml: stale_s: 2 is out of range [0, 1] (line 11)");
}

TEST(YamlReader, NanAndInfAreRejected) {
  EXPECT_EQ(Error(Replace(kGood, "kp: 400", "kp: .nan")),
            "ctrl.yaml: gains.kp: expected a number, got '.nan' (line 5)");
  EXPECT_EQ(Error(Replace(kGood, "kp: 400", "kp: inf")),
            "ctrl.yaml: gains.kp: expected a finite number, got 'inf' (line 5)");
}

TEST(YamlReader, SequenceLength) {
  EXPECT_EQ(Error(Replace(kGood, "axis: [0, 0, 1]", "axis: [0, 1]")),
            "ctrl.yaml: axis: expected 3 elements, got 2 (line 6)");
  EXPECT_EQ(Error(Replace(kGood, "offset: [0.1, 0.2, 0.3]", "offset: 7")),
            "ctrl.yaml: offset: expected a sequence of numbers, got '7' (line 7)");
  EXPECT_EQ(Error(Replace(kGood, "offset: [0.1, 0.2, 0.3]", "offset: [0.1, x, 0.3]")),
            "ctrl.yaml: offset[1]: expected a number, got 'x' (line 7)");
}

TEST(YamlReader, EnumAndCrossFieldChecks) {
  EXPECT_EQ(Error(std::string(kGood) + "gait: gallop\n"),
            "ctrl.yaml: gait: 'gallop' is not one of: stand, trot (line 11)");
  EXPECT_EQ(Error(Replace(kGood, "{kp: 400, kd: 26}", "{kp: 10, kd: 26}")),
            "ctrl.yaml: <root>: gains.kd must not exceed gains.kp (line 2)");
}

TEST(YamlReader, SyntaxErrorsAndMissingFiles) {
  EXPECT_EQ(Error("name: [unclosed\n"),
            "ctrl.yaml:2:1: YAML syntax error: end of sequence flow not found");
  Controller c;
  std::string error;
  EXPECT_FALSE(LoadYamlFile("/nonexistent/ctrl.yaml", &c, &error));
  EXPECT_EQ(error, "/nonexistent/ctrl.yaml: cannot open file");
  EXPECT_EQ(Error("- 1\n- 2\n"), "ctrl.yaml: expected a mapping at the top level");
}

// Issue 17: duplicate keys were accepted (yaml-cpp keeps the first), and a 100 MB file cost
// about 16 GB and minutes before its error.
TEST(YamlReader, DuplicateKeysAreAnError) {
  EXPECT_EQ(Error("name: a\nrate_hz: 5\nname: b\n"),
            "ctrl.yaml:3:1: duplicate key 'name' (first at line 1)");
  EXPECT_EQ(Error("name: a\ngains:\n  kp: 1\n  kd: 0.5\n  kp: 2\n"),
            "ctrl.yaml:5:3: duplicate key 'kp' (first at line 3)");
  EXPECT_EQ(Error("name: a\nper_leg: {lf: {kp: 1, kd: 1}, lf: {kp: 2, kd: 1}}\n"),
            "ctrl.yaml:2:31: duplicate key 'lf' (first at line 2)");
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(ParseYamlString("a:\n  - {x: 1, x: 2}\n", "list.yaml", &node, &error));
  EXPECT_EQ(error, "list.yaml:2:12: duplicate key 'x' (first at line 2)");
}

// Found by fuzz_graph in CI: a key that is not a plain word (`? [a]`, `? {a: 1}`, `~`) threw
// yaml-cpp's TypedBadConversion out of the unknown-key check and aborted the loader.
TEST(YamlReader, KeysThatAreNotPlainWordsAreAnError) {
  EXPECT_EQ(Error("name: a\n? [x, y]\n: 1\n"),
            "ctrl.yaml:2:3: a mapping key must be a plain word, got a sequence");
  EXPECT_EQ(Error("name: a\ngains: {? {kp: 1}: 2}\n"),
            "ctrl.yaml:2:11: a mapping key must be a plain word, got a mapping");
  EXPECT_EQ(Error("name: a\n~: 1\n"),
            "ctrl.yaml:2:1: a mapping key must be a plain word, got nothing");
  // An explicit key with nothing after the `?` (the fuzzer's input): yaml-cpp makes it a mapping.
  EXPECT_EQ(Error("?\n:\n"), "ctrl.yaml:2:1: a mapping key must be a plain word, got a mapping");
}

TEST(YamlReader, FilesOverTheSizeLimitAreRefusedAtOnce) {
  char path[] = "/tmp/quadsag-config-test-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, off_t{100} << 20), 0);  // 100 MB, sparse: nothing to read
  close(fd);
  Controller c;
  std::string error;
  EXPECT_FALSE(LoadYamlFile(path, &c, &error));
  EXPECT_EQ(error, std::string(path) +
                       ": 104857600 bytes, over the limit of 16777216 bytes (16 MB) for a YAML "
                       "file");
  unlink(path);
  YAML::Node node;
  EXPECT_FALSE(ParseYamlString(std::string(kMaxYamlFileBytes + 1, '#'), "big.yaml", &node, &error));
  EXPECT_EQ(error,
            "big.yaml: 16777217 bytes, over the limit of 16777216 bytes (16 MB) for a YAML "
            "file");
}

TEST(YamlReader, AliasBombsAreRefused) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i)
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) +
            ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + "]\n";
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(ParseYamlString(text, "bomb.yaml", &node, &error));
  EXPECT_EQ(error, "bomb.yaml: more than 4194304 nodes once its aliases are expanded");
}

}  // namespace
}  // namespace quadsag::config
