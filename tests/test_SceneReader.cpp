// The scene reader: typed getters with ranges, unknown keys, overrides, and messages
// that name the file, the line and the key.
#include <gtest/gtest.h>

#include "flexmech/scene/SceneReader.h"

using namespace flexmech::scene;

namespace {

const char* kScene = R"(# a small scene
[bearing]
k = 1e6
c = 3000

[[shafts]]
name = "driving"
stations = [0.0, 0.0635, 0.127]

[[shafts]]
name = "driven"
stations = [0.0, 0.1]
elements = -2
)";

// Expect SceneError with the given line, key and a message fragment.
template <class F>
void expectSceneError(F&& f, int line, const std::string& key, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no SceneError; expected one for '" << key << "'";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.getLine(), line) << e.what();
    EXPECT_EQ(e.getKey(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(SceneReader, ReadsTypedValues) {
  const SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  const SceneTable root = doc.getRoot();
  EXPECT_DOUBLE_EQ(root.getTable("bearing").getPositive("k"), 1e6);
  EXPECT_DOUBLE_EQ(root.getTable("bearing").getNonNegative("c"), 3000);
  EXPECT_DOUBLE_EQ(root.getTable("bearing").getNumber("missing", 7.5), 7.5);
  const auto shafts = root.getTableArray("shafts");
  ASSERT_EQ(shafts.size(), 2u);
  EXPECT_EQ(shafts[0].getString("name"), "driving");
  EXPECT_EQ(shafts[0].getNumbers("stations").size(), 3u);
  EXPECT_EQ(shafts[1].getPath(), "shafts[1]");
  EXPECT_TRUE(root.getTableArray("gears").empty());
}

TEST(SceneReader, MessagesNameFileLineAndKey) {
  const SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  const SceneTable root = doc.getRoot();
  const auto shafts = root.getTableArray("shafts");
  expectSceneError([&] { shafts[1].getInteger("elements", 1); }, 13, "shafts[1].elements", "at least 1 (got -2)");
  expectSceneError([&] { shafts[0].getPositive("name"); }, 7, "shafts[0].name", "must be a number (got a string)");
  expectSceneError([&] { root.getTable("bearing").getPositive("damping"); }, 2, "bearing.damping",
                   "missing in table 'bearing'");
  expectSceneError([&] { root.getTable("bearing").requireOnly({"k"}); }, 4, "bearing.c",
                   "unknown key (allowed here: 'k')");
  expectSceneError(
      [&] {
        shafts[0].getChoice("name", {"left", "right"});
      },
      7, "shafts[0].name", "'driving' is not allowed (allowed: 'left', 'right')");
  try {
    shafts[1].getInteger("elements", 1);
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene.toml:13: key 'shafts[1].elements'", 0), 0u) << e.what();
  }
}

TEST(SceneReader, SyntaxErrorsCarryTheLine) {
  try {
    SceneDocument::parse("[a]\nx = 1\ny = = 2\n", "broken.toml");
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.getFile(), "broken.toml");
    EXPECT_EQ(e.getLine(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid TOML"), std::string::npos);
  }
  EXPECT_THROW(SceneDocument::load("/nonexistent/scene.toml"), SceneError);
}

TEST(SceneReader, OverridesChangeExistingKeysOnly) {
  SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  doc.applyOverride("bearing.k=1e7");
  doc.applyOverride("shafts[1].name=\"output\"");
  doc.applyOverride("shafts[0].stations=[0.0, 0.2]");
  const SceneTable root = doc.getRoot();
  EXPECT_DOUBLE_EQ(root.getTable("bearing").getNumber("k"), 1e7);
  EXPECT_EQ(root.getTableArray("shafts")[1].getString("name"), "output");
  EXPECT_EQ(root.getTableArray("shafts")[0].getNumbers("stations").size(), 2u);
  EXPECT_EQ(doc.getOverrides().size(), 3u);
  // A new key in an existing table is accepted here and judged by that table's requireOnly.
  doc.applyOverride("bearing.kyz=5");
  EXPECT_THROW(doc.getRoot().getTable("bearing").requireOnly({"k", "c"}), SceneError);
  expectSceneError([&] { doc.applyOverride("bearings.k=1"); }, 0, "bearings.k", "no table 'bearings'");
  expectSceneError([&] { doc.applyOverride("shafts[5].name=\"x\""); }, 0, "shafts[5].name", "no entry [5]");
  expectSceneError([&] { doc.applyOverride("bearing.k"); }, 0, "", "expected path=value");
  expectSceneError([&] { doc.applyOverride("bearing.k=1e7 N/m"); }, 0, "bearing.k", "not a TOML value");
  expectSceneError([&] { doc.applyOverride("bearing=1"); }, 0, "bearing", "is a table");
}

TEST(SceneReader, CopiesAreIndependent) {
  const SceneDocument a = SceneDocument::parse(kScene, "scene.toml");
  SceneDocument b = a;
  b.applyOverride("bearing.k=2e6");
  EXPECT_DOUBLE_EQ(a.getRoot().getTable("bearing").getNumber("k"), 1e6);
  EXPECT_DOUBLE_EQ(b.getRoot().getTable("bearing").getNumber("k"), 2e6);
  EXPECT_TRUE(a.getOverrides().empty());
}

TEST(SceneReader, ResolvedSceneRoundTrips) {
  SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  doc.applyOverride("bearing.k=12345.678901234567");
  const SceneDocument again = SceneDocument::parse(doc.toToml(), "resolved.toml");
  EXPECT_EQ(again.getRoot().getTable("bearing").getNumber("k"), 12345.678901234567);  // bit for bit
  EXPECT_EQ(again.getRoot().getTableArray("shafts")[1].getInteger("elements", -5), -2);
}

// Issue 15: what toml11 gets wrong silently or fatally is refused with the line.
TEST(SceneReader, RefusesNestingThatWouldCrashTheParser) {
  const std::string deep = "x = " + std::string(30000, '[') + std::string(30000, ']') + "\n";
  expectSceneError([&] { SceneDocument::parse("a = 1\n" + deep, "deep.toml"); }, 2, "", "nest deeper than 64 levels");
  const std::string tables = "y = " + [] {
    std::string s;
    for (int i = 0; i < 30000; ++i) s += "{a = ";
    return s + "1" + std::string(30000, '}');
  }() + "\n";
  expectSceneError([&] { SceneDocument::parse(tables, "deep.toml"); }, 1, "", "nest deeper than 64 levels");
  std::string dotted = "z";
  for (int i = 0; i < 100; ++i) dotted += ".a";
  expectSceneError([&] { SceneDocument::parse(dotted + " = 1\n", "deep.toml"); }, 1, "", "dotted keys nest deeper");
  // Brackets inside strings and comments are not nesting.
  EXPECT_NO_THROW(SceneDocument::parse("s = \"" + std::string(100, '[') + "\" # " + std::string(100, '{') +
                                           "\n"
                                           "t = '''\n" +
                                           std::string(100, '[') + "'''\n",
                                       "strings.toml"));
  std::string wide = "w = [";
  for (int i = 0; i < 10001; ++i) wide += "1,";
  expectSceneError([&] { SceneDocument::parse(wide + "1]\n", "wide.toml"); }, 1, "", "more than 10000 entries");
}

TEST(SceneReader, RefusesNumbersTheParserWouldClamp) {
  expectSceneError([&] { SceneDocument::parse("[a]\nn = 99999999999999999999\n", "n.toml"); }, 2, "a.n",
                   "out of range (allowed: |n| < 2^63");
  expectSceneError([&] { SceneDocument::parse("[a]\nx = -1e400\n", "x.toml"); }, 2, "a.x",
                   "out of the range of a double");
  expectSceneError([&] { SceneDocument::parse("[a]\nx = 1e-400\n", "x.toml"); }, 2, "a.x",
                   "out of the range of a double");
  expectSceneError([&] { SceneDocument::parse("x = [1.0, nan]\n", "x.toml"); }, 1, "x[1]", "must be a finite number");
  const SceneDocument ok = SceneDocument::parse("x = 1.7976931348623157e308\ny = 0.0\nz = 1_000\n", "ok.toml");
  EXPECT_EQ(ok.getRoot().getNumber("z"), 1000);
  SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  expectSceneError([&] { doc.applyOverride("bearing.k=1e400"); }, 0, "bearing.k", "out of the range of a double");
  expectSceneError([&] { doc.applyOverride("bearing.k=" + std::string(100, '[') + std::string(100, ']')); }, 0,
                   "bearing.k", "nest deeper");
}

TEST(SceneReader, ErrorsAboutOverriddenValuesNameTheOption) {
  SceneDocument doc = SceneDocument::parse(kScene, "scene.toml");
  doc.applyOverride("bearing.k=-3");
  doc.applyOverride("bearing.q=1", "--vary");
  const SceneTable bearing = doc.getRoot().getTable("bearing");
  expectSceneError([&] { bearing.getPositive("k"); }, 0, "bearing.k", "(from --set bearing.k=-3): must be positive");
  expectSceneError([&] { bearing.requireOnly({"k", "c"}); }, 0, "bearing.q", "(from --vary bearing.q=1): unknown key");
  EXPECT_EQ(doc.findValue("shafts[1].elements")->as_integer(), -2);
  EXPECT_EQ(doc.findValue("shafts[7].elements"), nullptr);
  expectSceneError([&] { SceneDocument::load("/tmp"); }, 0, "", "is a directory");
}
