#pragma once
/** @file
Reading scene files (TOML, SI units) with messages that name the file, the line
and the key, and say what would be allowed.

    scene::SceneDocument doc = scene::SceneDocument::load("examples/paper.toml");
    doc.applyOverride("bearing.k=1e7");             // --set on the command line
    scene::SceneTable root = doc.getRoot();
    root.requireOnly({"scene", "materials", ...});   // unknown keys are errors
    double k = root.getTable("bearing").getPositive("k");

Every getter checks type and range and throws SceneError, whose what() reads

    examples/paper.toml:12: key 'bearings[1].k': must be positive (got -3)

Overrides (`path=value`) address keys with dots and [index] for arrays of
tables; the value is parsed as a TOML value (1e7, "text", true, [1, 2]). The key
must already exist, or its table must (new keys are then checked by that
table's requireOnly like any other), so a mistyped override is an error, never a
silent no-op. A value that came from an override keeps its origin: an error
about it names the option ("key 'bearing.k' (from --set bearing.k=-1): ...").

Before the tree is used, the text and every value are checked for what the TOML
parser would get wrong silently or fatally: arrays and inline tables nested
deeper than kMaxNesting (toml11 recurses once per level: tens of thousands of
levels overflow the stack), arrays longer than kMaxArrayEntries, integers beyond 64 bits (toml11 clamps them to
+-2^63), and numbers beyond the range of a double (1e400 is read as 1.8e308,
1e-400 as 0) or not finite (inf, nan). Each is refused naming the line and key.
*/
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml.hpp>

namespace flexmech::scene {

/// How deep arrays, inline tables and dotted keys may nest (the scene format needs 4).
constexpr int kMaxNesting = 64;
/// Entries of one array or inline table (toml11 takes 0.6 s for 1e4, minutes for 1e5).
constexpr long kMaxArrayEntries = 10000;
/// Size of a scene file (or the resolved scene of a record).
constexpr size_t kMaxSceneBytes = 4u << 20;

class SceneError : public std::runtime_error {
 public:
  /// `source`: where the value came from when not the file ("--set bearing.k=-1").
  SceneError(std::string file, int line, std::string key, const std::string& problem, std::string source = "");
  const std::string& getFile() const { return file_; }
  int getLine() const { return line_; }  ///< 0 when not known (command line)
  const std::string& getKey() const { return key_; }
  const std::string& getSource() const { return source_; }
  /// What is wrong, without the file, line and key.
  const std::string& getProblem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string source_;
  std::string problem_;
};

/// A table of the scene with its key path ("bearings[1]") for messages.
class SceneTable {
 public:
  /// `owner` keeps the document's tree alive as long as any table of it.
  SceneTable(std::shared_ptr<const toml::value> owner, const toml::value& table, std::string path, std::string file);

  const std::string& getPath() const { return path_; }
  const std::string& getFile() const { return file_; }
  int getLine() const;
  bool has(const std::string& key) const;
  /// The raw value (for records).
  const toml::value& getValue() const { return *table_; }

  double getNumber(const std::string& key) const;
  double getNumber(const std::string& key, double fallback) const;
  double getPositive(const std::string& key) const;
  double getPositive(const std::string& key, double fallback) const;
  double getNonNegative(const std::string& key) const;
  double getNonNegative(const std::string& key, double fallback) const;
  /// A whole number of at least `minimum`.
  int getInteger(const std::string& key, int minimum) const;
  int getInteger(const std::string& key, int minimum, int fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  /// One of `allowed`; the message lists them.
  std::string getChoice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string getChoice(const std::string& key, const std::vector<std::string>& allowed,
                        const std::string& fallback) const;
  std::vector<double> getNumbers(const std::string& key) const;

  SceneTable getTable(const std::string& key) const;
  std::optional<SceneTable> findTable(const std::string& key) const;
  /// An array of tables ([[key]]); empty when absent.
  std::vector<SceneTable> getTableArray(const std::string& key) const;

  /// Throws SceneError for the first key not in `allowed`, listing them.
  void requireOnly(const std::vector<std::string>& allowed) const;

  /// A SceneError about `key` of this table (for checks that span keys).
  SceneError makeError(const std::string& key, const std::string& problem) const;

 private:
  const toml::value& require(const std::string& key) const;
  std::string keyPath(const std::string& key) const;
  int lineOf(const toml::value& v) const;
  /// The override a value came from ("--set k=v"), or "" when it is from the file.
  std::string sourceOf(const toml::value& v) const;
  std::shared_ptr<const toml::value> owner_;
  const toml::value* table_;
  std::string path_;
  std::string file_;
};

/// A parsed scene file and the overrides applied to it.
class SceneDocument {
 public:
  /// Throws SceneError (with the parser's line) if the file is missing, a
  /// directory, or not TOML.
  static SceneDocument load(const std::string& path);
  static SceneDocument parse(const std::string& text, const std::string& name);

  /// Copies are independent: overriding one leaves the other as it was.
  SceneDocument(const SceneDocument& other);
  SceneDocument& operator=(const SceneDocument& other);
  SceneDocument(SceneDocument&&) = default;
  SceneDocument& operator=(SceneDocument&&) = default;

  /// `path=value`; throws SceneError naming the override if the path does not
  /// exist or the value is not TOML. `option` names where it came from in
  /// messages ("--set", "--vary").
  void applyOverride(const std::string& assignment, const std::string& option = "--set");
  const std::vector<std::string>& getOverrides() const { return overrides_; }
  /// The value at an override path ("bearings[1].k"), or nullptr if there is none.
  const toml::value* findValue(const std::string& path) const;

  SceneTable getRoot() const { return SceneTable(root_, *root_, "", file_); }
  const std::string& getFile() const { return file_; }
  /// The resolved scene (file plus overrides) as TOML text.
  std::string toToml() const;

 private:
  SceneDocument() = default;
  std::shared_ptr<toml::value> root_;
  std::string file_;
  std::vector<std::string> overrides_;
};

}  // namespace flexmech::scene
