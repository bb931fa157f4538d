#pragma once
/** @file
The scene format defined once: every table, every key, its type, unit, range,
default and meaning. The readers take their allowed-key lists from it (the
Simbody model's, SceneModel, and the reference formulation's,
validation/reference), and `flexmech keys` prints the documentation from it, so
that a key added to the format is either in all three or refused by the readers.

    const scene::SceneSchema& schema = scene::getSceneSchema();
    for (const scene::TableSpec& t : schema.getTables()) ...
    root.requireOnly(schema.getKeyNames("integrator"));
    scene::checkSceneKeys(document.getRoot());   // every table of the file

Table paths name where a table sits: "" is the file's top level, "drive" a
table, "shafts[]" an entry of an array of tables, "materials.NAME" a table whose
name the user chooses. Some tables have variants whose keys differ: a section by
its `shape`, a probe by its `kind`, the crank by whether it names a `shaft`
(coupled) or not; each variant is a TableSpec of its own with the same path.

Pure data: no TOML parser and no Simbody part is needed to use the schema
itself (checkSceneKeys works on a SceneTable).
*/
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace flexmech::scene {

class SceneTable;

enum class KeyType {
  Number,   ///< a float or an integer
  Integer,  ///< a whole number
  Boolean,
  String,       ///< free text or a name defined elsewhere in the scene
  Choice,       ///< one of KeySpec::choices
  Numbers,      ///< an array of numbers
  Strings,      ///< an array of strings
  Table,        ///< a table (its keys: the TableSpec at path.key)
  TableArray,   ///< an array of tables [[key]] (its keys: path.key[])
  NamedTables,  ///< a table of tables named by the user (its keys: path.key.NAME)
};

/// "number", "integer", ..., as printed in the documentation.
const char* toString(KeyType type);

/// A closed or open interval; either end may be absent (infinite).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minOpen = false;  ///< min itself is not allowed
  bool maxOpen = false;
  bool isUnbounded() const { return min == -max && std::isinf(max); }
  bool contains(double x) const;
  /// "> 0", "[0, 0.5]", "(-1, 0.5)", or "" when unbounded.
  std::string describe() const;
};

struct KeySpec {
  std::string name;
  KeyType type = KeyType::Number;
  std::string unit;                  ///< SI unit, "" for none
  Range range;                       ///< for numbers, integers and their arrays
  std::vector<std::string> choices;  ///< for Choice
  /// As TOML when there is one value (what the reader takes when the key is
  /// absent), else words: "required", "see meaning" when it depends on other keys.
  std::string defaultValue;
  std::string meaning;
  /// A valid value as TOML text (for Table/TableArray/NamedTables: ""): what the
  /// documentation shows and what the schema tests insert into a scene.
  std::string example;
};

/// How a variant of a table is chosen.
struct Selector {
  enum class Kind { Always, KeyEquals, KeyPresent, KeyAbsent };
  Kind kind = Kind::Always;
  std::string key;
  std::string value;  ///< for KeyEquals
  /// "shape = \"solid-circle\"", "shaft given", "shaft not given", or "".
  std::string describe() const;
};

struct TableSpec {
  std::string path;
  Selector selector;
  std::string meaning;
  std::vector<KeySpec> keys;
  std::vector<std::string> getKeyNames() const;
  const KeySpec* findKey(const std::string& name) const;
};

class SceneSchema {
 public:
  explicit SceneSchema(std::vector<TableSpec> tables);
  const std::vector<TableSpec>& getTables() const { return tables_; }
  /// Every variant at `path` (none: an unknown path).
  std::vector<const TableSpec*> getVariants(const std::string& path) const;
  /// The keys of the only variant at `path`; std::logic_error if there is not
  /// exactly one (a variant table needs getVariant).
  std::vector<std::string> getKeyNames(const std::string& path) const;
  /// The variant at `path` whose selecting key has `selectorValue` (KeyEquals:
  /// "solid-circle"); std::logic_error if none.
  const TableSpec& getVariant(const std::string& path, const std::string& selectorValue) const;
  /// The variant at `path` chosen by its selecting key being present or absent
  /// (KeyPresent/KeyAbsent: the crank's shaft). A name of its own: a string
  /// literal would convert to bool.
  const TableSpec& getVariantByPresence(const std::string& path, bool selectorKeyPresent) const;
  /// The choices of the Choice key `key` at `path` (of its first variant that has
  /// it: the selecting keys, shape and kind, have the same choices in every
  /// variant); std::logic_error if there is no such key.
  const std::vector<std::string>& getChoices(const std::string& path, const std::string& key) const;
  /// The documentation: every table and key, in Markdown.
  std::string toMarkdown() const;

 private:
  std::vector<TableSpec> tables_;
};

/// The scene format (SceneSchema.cpp).
const SceneSchema& getSceneSchema();

/// Calls `visit(table, spec)` for every table of the scene that the schema
/// describes, from the top level down: the TableSpec of its variant, with the
/// table's own SceneTable (key paths for messages). A table whose variant cannot
/// be told (a section without a valid shape, a probe without a valid kind) is
/// refused (SceneError about that key); sub-tables whose value has the wrong
/// type are skipped: the readers report those themselves.
void forEachSceneTable(const SceneTable& root,
                       const std::function<void(const SceneTable& table, const TableSpec& spec)>& visit);

/// Refuses (SceneError naming file:line and key, "unknown key (allowed here:
/// ...)") the first key of any table of the scene that the schema does not
/// define there: also in tables the reader would not otherwise read, such as a
/// section no shaft uses.
void checkSceneKeys(const SceneTable& root);

}  // namespace flexmech::scene
