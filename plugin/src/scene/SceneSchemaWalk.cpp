// Walking a scene's tables along the schema (SceneSchema.h): the variant of each
// table, and the check that every key of every table is one the schema defines.
#include <toml.hpp>

#include "flexmech/scene/SceneReader.h"
#include "flexmech/scene/SceneSchema.h"

namespace flexmech::scene {
namespace {

// The variant of `table` among those at one path. A selecting key (shape, kind)
// that is missing or names no variant is refused with the reader's own message
// (SceneTable::getChoice), so that a reader that does not use the table (the
// reference and the probes) refuses it too.
const TableSpec* selectVariant(const SceneTable& table, const std::vector<const TableSpec*>& variants) {
  for (const TableSpec* spec : variants) {
    const Selector& s = spec->selector;
    switch (s.kind) {
      case Selector::Kind::Always: return spec;
      case Selector::Kind::KeyPresent:
        if (table.has(s.key)) return spec;
        break;
      case Selector::Kind::KeyAbsent:
        if (!table.has(s.key)) return spec;
        break;
      case Selector::Kind::KeyEquals:
        if (table.has(s.key)) {
          const toml::value& v = table.getValue().as_table().at(s.key);
          if (v.is_string() && v.as_string().str == s.value) return spec;
        }
        break;
    }
  }
  if (!variants.empty() && variants.front()->selector.kind == Selector::Kind::KeyEquals) {
    const std::string& key = variants.front()->selector.key;
    table.getChoice(key, variants.front()->findKey(key)->choices);  // throws: no variant matched
  }
  return nullptr;
}

using Visit = std::function<void(const SceneTable&, const TableSpec&)>;

void walk(const SceneSchema& schema, const SceneTable& table, const std::string& path, const Visit& visit) {
  if (!table.getValue().is_table()) return;
  const TableSpec* spec = selectVariant(table, schema.getVariants(path));
  if (!spec) return;
  visit(table, *spec);
  for (const KeySpec& key : spec->keys) {
    if (!table.has(key.name)) continue;
    const toml::value& v = table.getValue().as_table().at(key.name);
    const std::string child = path.empty() ? key.name : path + "." + key.name;
    if (key.type == KeyType::Table && v.is_table()) {
      walk(schema, table.getTable(key.name), child, visit);
    } else if (key.type == KeyType::TableArray && v.is_array()) {
      for (const toml::value& e : v.as_array())
        if (!e.is_table()) return;  // the reader's getTableArray reports it
      for (const SceneTable& e : table.getTableArray(key.name)) walk(schema, e, child + "[]", visit);
    } else if (key.type == KeyType::NamedTables && v.is_table()) {
      const SceneTable named = table.getTable(key.name);
      for (const auto& [name, e] : v.as_table())
        if (e.is_table()) walk(schema, named.getTable(name), child + ".NAME", visit);
    }
  }
}

}  // namespace

void forEachSceneTable(const SceneTable& root, const Visit& visit) { walk(getSceneSchema(), root, "", visit); }

void checkSceneKeys(const SceneTable& root) {
  forEachSceneTable(root,
                    [](const SceneTable& table, const TableSpec& spec) { table.requireOnly(spec.getKeyNames()); });
}

}  // namespace flexmech::scene
