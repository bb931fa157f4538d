// `flexmech keys` (Commands.h): the scene format's documentation printed from the
// schema lists every table and every key, in the schema's order, with its type,
// unit, range or choices, default and meaning; -o writes the same text to a file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flexmech/scene/SceneSchema.h"

using flexmech::scene::getSceneSchema;
using flexmech::scene::KeySpec;
using flexmech::scene::TableSpec;

namespace {

const std::string kExe = FLEXMECH_CLI_EXE;
namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;
};

// Runs the command with its standard output to a file.
Result run(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("flexmech_keys_" + std::to_string(::getpid()) + ".out");
  const int status = std::system((kExe + " " + args + " > " + out.string() + " 2>&1").c_str());
  std::ifstream in(out);
  std::ostringstream text;
  text << in.rdbuf();
  fs::remove(out);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

std::vector<std::string> sectionsOf(const std::string& markdown) {
  std::vector<std::string> sections;
  size_t at = markdown.find("\n## ");
  while (at != std::string::npos) {
    const size_t next = markdown.find("\n## ", at + 1);
    sections.push_back(markdown.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1));
    at = next;
  }
  return sections;
}

}  // namespace

TEST(FlexmechKeys, ListsEveryTableAndKeyOfTheSchema) {
  const Result r = run("keys");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, getSceneSchema().toMarkdown());
  const auto& tables = getSceneSchema().getTables();
  const std::vector<std::string> sections = sectionsOf(r.out);
  ASSERT_EQ(sections.size(), tables.size());
  int rows = 0;
  for (size_t i = 0; i < tables.size(); ++i) {
    const TableSpec& t = tables[i];
    const std::string& s = sections[i];
    // The heading names the table as a scene file writes it, and its variant.
    const std::string last = t.path.substr(t.path.rfind('.') == std::string::npos ? 0 : t.path.rfind('.') + 1);
    EXPECT_NE(s.substr(0, s.find('\n')).find(t.path.empty() ? "Top level" : last.substr(0, last.find('['))),
              std::string::npos)
        << s.substr(0, s.find('\n'));
    if (!t.selector.describe().empty()) {
      EXPECT_NE(s.find(t.selector.describe()), std::string::npos) << t.path;
    }
    size_t after = 0;
    for (const KeySpec& k : t.keys) {
      // One row per key, in order: | `key` | type | unit | allowed | default | meaning |
      const size_t row = s.find("| `" + k.name + "` | " + flexmech::scene::toString(k.type) + " | ", after);
      ASSERT_NE(row, std::string::npos) << t.path << "." << k.name;
      const std::string line = s.substr(row, s.find('\n', row) - row);
      EXPECT_NE(line.find(" | " + k.unit + " | "), std::string::npos) << line;
      EXPECT_NE(line.find(k.range.describe()), std::string::npos) << line;
      for (const std::string& c : k.choices) EXPECT_NE(line.find("\"" + c + "\""), std::string::npos) << line;
      EXPECT_NE(line.find(k.defaultValue), std::string::npos) << line;
      EXPECT_NE(line.find(k.meaning.substr(0, k.meaning.find('|'))), std::string::npos) << line;
      after = row + 1;
      ++rows;
    }
  }
  EXPECT_GT(rows, 150);  // the format has about 170 keys across its tables and variants
}

TEST(FlexmechKeys, WritesTheSameTextToAFile) {
  const fs::path file = fs::temp_directory_path() / ("flexmech_keys_" + std::to_string(::getpid()) + ".md");
  const Result r = run("keys --format md -o " + file.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "");
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  fs::remove(file);
  EXPECT_EQ(text.str(), getSceneSchema().toMarkdown());
}

TEST(FlexmechKeys, RefusesAnUnknownFormatAndAnUnwritableFile) {
  EXPECT_EQ(run("keys --format html").code, 2);
  const Result r = run("keys -o /nonexistent_dir/keys.md");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("/nonexistent_dir/keys.md"), std::string::npos) << r.out;
}
