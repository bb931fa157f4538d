// The scene schema (SceneSchema.h) against both readers: every key it documents is
// accepted by the Simbody model's reader and by the reference formulation's (or
// refused by the reference only as "not supported by the reference formulation",
// for exactly the keys it lists), and a key it does not define is refused by both,
// naming file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "flexmech/run/IntegratorSettings.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneSchema.h"
#include "flexmech_reference/ReferenceScene.h"

using flexmech::scene::getSceneSchema;
using flexmech::scene::KeySpec;
using flexmech::scene::KeyType;
using flexmech::scene::SceneDocument;
using flexmech::scene::SceneError;
using flexmech::scene::SceneModel;
using flexmech::scene::Selector;
using flexmech::scene::TableSpec;

namespace {

const std::string kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;

toml::value load(const std::string& name) { return toml::parse(kExamples + "/" + name); }

toml::value parseValue(const std::string& text) {
  std::istringstream in("v = " + text);
  return toml::find(toml::parse(in, "example"), "v");
}

bool isSubTable(KeyType t) { return t == KeyType::Table || t == KeyType::TableArray || t == KeyType::NamedTables; }

bool selects(const toml::value& table, const Selector& s) {
  const bool has = table.is_table() && table.as_table().count(s.key);
  switch (s.kind) {
    case Selector::Kind::Always: return true;
    case Selector::Kind::KeyPresent: return has;
    case Selector::Kind::KeyAbsent: return !has;
    case Selector::Kind::KeyEquals:
      return has && table.as_table().at(s.key).is_string() && table.as_table().at(s.key).as_string().str == s.value;
  }
  return false;
}

// The tables of `root` at a schema path ("gear_pairs[].transmission_error[]",
// "materials.NAME"), of the variant `spec`.
std::vector<toml::value*> tablesOf(toml::value& root, const TableSpec& spec) {
  std::vector<toml::value*> level{&root};
  std::string rest = spec.path;
  while (!rest.empty()) {
    const size_t dot = rest.find('.');
    std::string part = rest.substr(0, dot);
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
    std::vector<toml::value*> next;
    const bool array = part.size() > 2 && part.compare(part.size() - 2, 2, "[]") == 0;
    if (array) part.resize(part.size() - 2);
    for (toml::value* t : level) {
      if (part == "NAME") {
        for (auto& [name, child] : t->as_table()) next.push_back(&child);
        continue;
      }
      if (!t->as_table().count(part)) continue;
      toml::value& child = t->as_table().at(part);
      if (array)
        for (toml::value& e : child.as_array()) next.push_back(&e);
      else
        next.push_back(&child);
    }
    level = next;
  }
  std::vector<toml::value*> out;
  for (toml::value* t : level)
    if (selects(*t, spec.selector)) out.push_back(t);
  return out;
}

// The example scenes with a table of each variant. Section shapes that no example
// uses replace the rod's section (a square rod keeps the reference's Iy = Iz).
toml::value baseFor(const TableSpec& spec, bool reference) {
  const bool modal = !reference && spec.selector.kind == Selector::Kind::Always &&
                     (spec.path == "shafts[]" || spec.path == "mechanism.rod");
  if (spec.path == "mechanism.crank" && spec.selector.kind == Selector::Kind::KeyAbsent)
    return load("paper_uncoupled.toml");
  toml::value root = load(modal ? "paper_coupled_modal.toml" : "paper_coupled.toml");
  // Tables that no example scene has (issue 17): one made of the required keys' examples.
  if (spec.path == "unbalances[]" || spec.path == "gravity" || spec.path == "static_loads[]") {
    toml::value table(toml::table{});
    for (const KeySpec& k : spec.keys)
      if (k.defaultValue == "required") table.as_table()[k.name] = parseValue(k.example);
    if (spec.path == "gravity")
      root.as_table()["gravity"] = table;
    else if (spec.path == "unbalances[]")
      root.as_table()["unbalances"] = toml::value(toml::array{table});
    else {  // a static load needs a force or a moment, neither required alone
      table.as_table()["force"] = parseValue(spec.findKey("force")->example);
      root.as_table()["static_loads"] = toml::value(toml::array{table});
    }
  }
  // [[drives]] and [[loads]] (SceneLoads.cpp): one entry of the variant's required
  // keys (shaft and station: "required unless body"); a prescribed speed with a
  // profile (its `speed` replaces both arrays). A pin body "crank" for the `body`
  // key's example (the reference refuses drives and loads as a whole).
  if (spec.path == "drives[]" || spec.path == "loads[]") {
    toml::value table(toml::table{});
    for (const KeySpec& k : spec.keys)
      if (k.defaultValue.rfind("required", 0) == 0 || k.name == "times" || k.name == "speeds")
        table.as_table()[k.name] = parseValue(k.example);
    root.as_table()[spec.path.substr(0, spec.path.size() - 2)] = toml::value(toml::array{table});
    if (!reference) {
      toml::value body(toml::table{});
      body.as_table()["name"] = toml::value("crank");
      body.as_table()["joint"] = toml::value("pin");
      body.as_table()["mass"] = toml::value(1.0);
      body.as_table()["inertia"] = toml::value(toml::array{0.01, 0.01, 0.01});
      root.as_table()["bodies"] = toml::value(toml::array{body});
    }
  }
  // A work probe (the base scenes have none).
  if (spec.path == "probes[]" && spec.selector.value == "work") {
    toml::value probe(toml::table{});
    probe.as_table()["kind"] = toml::value("work");
    probe.as_table()["quantity"] = toml::value("drives");
    root.as_table().at("probes").as_array().push_back(probe);
  }
  // Rigid bodies, loops, couplings and their probes (issue 17, SceneBodies.cpp):
  // a body "arm" made of the required keys' examples (on the coupled scene's crank
  // node for a bodies[] variant, a bushing to Ground under a loop, a pin to
  // Ground otherwise), then the table itself. The reference refuses bodies, loops
  // and couplings each as a whole, so its bases have the table alone.
  auto required = [](const TableSpec& t) {
    toml::value table(toml::table{});
    for (const KeySpec& k : t.keys)
      if (k.defaultValue == "required") table.as_table()[k.name] = parseValue(k.example);
    return table;
  };
  auto append = [&](const std::string& key, const toml::value& table) {
    if (!root.as_table().count(key)) root.as_table()[key] = toml::value(toml::array{});
    root.as_table().at(key).as_array().push_back(table);
  };
  const bool bodyProbe =
      spec.path == "probes[]" && (spec.selector.value == "body" || spec.selector.value == "reaction");
  if (spec.path == "bodies[]") {
    toml::value body = required(spec);
    body.as_table()["shaft"] = parseValue("\"driven\"");
    body.as_table()["station"] = parseValue("0.284");
    append("bodies", body);
  } else if (!reference && (spec.path == "loops[]" || spec.path == "couplings[]" || bodyProbe)) {
    toml::value arm = required(getSceneSchema().getVariant("bodies[]", spec.path == "loops[]" ? "bushing" : "pin"));
    append("bodies", arm);
  }
  if (spec.path == "loops[]") append("loops", required(spec));
  if (spec.path == "couplings[]") {
    toml::value coupling = required(spec);
    coupling.as_table()["shaft1"] = parseValue("\"driven\"");
    coupling.as_table()["station1"] = parseValue("0.284");
    coupling.as_table()["body2"] = parseValue("\"arm\"");
    append("couplings", coupling);
  }
  if (bodyProbe) {
    toml::value probe = required(spec);
    root.as_table().at("probes").as_array().push_back(probe);
  }
  if (spec.path == "sections.NAME" && (spec.selector.value == "hollow-circle" || spec.selector.value == "rectangle")) {
    toml::value section(toml::table{});
    for (const KeySpec& k : spec.keys)
      if (k.defaultValue == "required") section.as_table()[k.name] = parseValue(k.example);
    root.as_table().at("sections").as_table()["rod"] = section;
  }
  return root;
}

SceneDocument documentOf(const toml::value& root, const std::string& name) {
  std::ostringstream text;
  text << std::setprecision(17) << root;
  return SceneDocument::parse(text.str(), name);
}

// Keys that exclude or need others: inserting one takes its partner out.
void makeRoomFor(toml::value& table, const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> exclusive{
      {"G", "nu"},
      {"nu", "G"},
      {"sections", "section"},
      {"section", "sections"},
      {"modes", "cutoff_hz"},
      {"cutoff_hz", "modes"},
      // A body's parent and a coupling's side: Ground or a body, or a shaft node.
      {"parent", "shaft"},
      {"parent", "station"},
      {"body1", "shaft1"},
      {"body1", "station1"},
      {"shaft2", "body2"},
      {"station2", "body2"},
      {"speed", "times"},
      {"speed", "speeds"},
      // A drive's or load's target: a body, or a shaft node.
      {"body", "shaft"},
      {"body", "station"}};
  for (const auto& [inserted, removed] : exclusive)
    if (key == inserted) table.as_table().erase(removed);
  // A shaft node needs both its keys (a coupling's side 2 on another node of the crank's shaft).
  static const std::vector<std::pair<std::string, std::string>> partners{{"shaft2", "station2"},
                                                                         {"station2", "shaft2"}};
  for (const auto& [inserted, partner] : partners)
    if (key == inserted && !table.as_table().count(partner))
      table.as_table()[partner] = parseValue(partner == "shaft2" ? "\"driven\"" : "0.254");
}

struct Placed {
  SceneDocument document;
  std::string path;  ///< the key's path in the document ("shafts[0].origin")
};

// `root` with `key = value` in the first table of `spec` (kept when already there).
Placed withKey(toml::value root, const TableSpec& spec, const std::string& key, const std::string& value,
               const std::string& name) {
  const auto tables = tablesOf(root, spec);
  if (tables.empty())
    throw std::logic_error("no table '" + spec.path + "' " + spec.selector.describe() + " in the base");
  toml::value& t = *tables.front();
  if (!t.as_table().count(key)) {
    makeRoomFor(t, key);
    t.as_table()[key] = parseValue(value);
  }
  SceneDocument doc = documentOf(root, name);
  return {doc, key};
}

std::string label(const TableSpec& spec, const std::string& key) {
  const std::string v = spec.selector.describe();
  return (spec.path.empty() ? "" : spec.path + ".") + key + (v.empty() ? "" : " (" + v + ")");
}

// The key's last part in a SceneError key path ("shafts[0].origin" -> "origin").
std::string leaf(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::set<std::string> referenceUnsupported() {
  std::set<std::string> out;
  for (const auto& e : flexmech_reference::getReferenceKeyExceptions())
    if (e.use == flexmech_reference::ReferenceKeyUse::Unsupported) out.insert(e.table + "." + e.key);
  return out;
}

}  // namespace

TEST(SceneSchema, EveryTableHasKeysWithMeaningsAndValidExamples) {
  std::set<std::string> seen;
  for (const TableSpec& t : getSceneSchema().getTables()) {
    EXPECT_FALSE(t.keys.empty()) << t.path;
    EXPECT_FALSE(t.meaning.empty()) << t.path;
    std::set<std::string> names;
    for (const KeySpec& k : t.keys) {
      EXPECT_TRUE(names.insert(k.name).second) << "twice: " << label(t, k.name);
      EXPECT_FALSE(k.meaning.empty()) << label(t, k.name);
      EXPECT_FALSE(k.defaultValue.empty()) << label(t, k.name);
      if (isSubTable(k.type)) continue;
      const toml::value v = parseValue(k.example);  // throws if the example is not TOML
      if (k.type == KeyType::Number) {
        ASSERT_TRUE(v.is_floating() || v.is_integer()) << label(t, k.name);
        EXPECT_TRUE(k.range.contains(v.is_floating() ? v.as_floating() : double(v.as_integer()))) << label(t, k.name);
      }
      if (k.type == KeyType::Integer) {
        ASSERT_TRUE(v.is_integer()) << label(t, k.name);
        EXPECT_TRUE(k.range.contains(double(v.as_integer()))) << label(t, k.name);
      }
      if (k.type == KeyType::Choice) {
        ASSERT_TRUE(v.is_string()) << label(t, k.name);
        EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), v.as_string().str), k.choices.end())
            << label(t, k.name);
      }
    }
    // A sub-table key names a table the schema defines.
    for (const KeySpec& k : t.keys) {
      if (!isSubTable(k.type)) continue;
      const std::string child = (t.path.empty() ? "" : t.path + ".") + k.name +
                                (k.type == KeyType::TableArray    ? "[]"
                                 : k.type == KeyType::NamedTables ? ".NAME"
                                                                  : "");
      EXPECT_FALSE(getSceneSchema().getVariants(child).empty()) << "no table " << child;
      seen.insert(child);
    }
  }
  // And every table but the top level is reached from it.
  for (const TableSpec& t : getSceneSchema().getTables())
    if (!t.path.empty()) {
      EXPECT_TRUE(seen.count(t.path)) << t.path << " is not reached from the top level";
    }
}

TEST(SceneSchema, IntegratorTypesAreTheRunnersOwn) {
  // The schema is pure data; the runner's list is the one the integrators are made from.
  const KeySpec* type = getSceneSchema().getVariants("integrator").front()->findKey("type");
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->choices, flexmech::IntegratorSettings::getTypeNames());
}

TEST(SceneSchema, EveryDocumentedKeyIsAcceptedByTheSimbodyReader) {
  for (const TableSpec& spec : getSceneSchema().getTables()) {
    for (const KeySpec& k : spec.keys) {
      if (isSubTable(k.type)) continue;  // their tables' keys are checked one by one
      SCOPED_TRACE(label(spec, k.name));
      // A turned shaft cannot carry the coupled scene's crank (refused, SceneModel.cpp):
      // the axis is placed in the rotor alone.
      const bool axis = spec.path == "shafts[]" && k.name == "axis";
      const Placed p = withKey(axis ? load("paper_geared_rotor.toml") : baseFor(spec, false), spec, k.name, k.example,
                               "schema_key.toml");
      EXPECT_NO_THROW({ SceneModel model(p.document); }) << [&] {
        try {
          SceneModel model(p.document);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      }();
    }
  }
}

TEST(SceneSchema, EveryDocumentedKeyIsAcceptedByTheReferenceOrRefusedAsNotSupported) {
  std::set<std::string> refused;
  for (const TableSpec& spec : getSceneSchema().getTables()) {
    for (const KeySpec& k : spec.keys) {
      if (isSubTable(k.type)) continue;
      SCOPED_TRACE(label(spec, k.name));
      const Placed p = withKey(baseFor(spec, true), spec, k.name, k.example, "schema_key.toml");
      // A table the reference refuses as a whole, by its top-level key.
      const std::string top = spec.path.substr(0, spec.path.find_first_of(".["));
      const bool wholeTable = !spec.path.empty() && referenceUnsupported().count("." + top);
      try {
        flexmech_reference::readReferenceScene(p.document);
        EXPECT_FALSE(wholeTable) << "accepted a table the reference lists as unsupported";
      } catch (const SceneError& e) {
        if (wholeTable) {
          EXPECT_NE(std::string(e.what()).find("not supported by the reference formulation"), std::string::npos)
              << e.what();
          EXPECT_EQ(e.getKey(), top) << e.what();
          refused.insert("." + top);
          continue;
        }
        // Only as not supported, naming this very key.
        EXPECT_NE(std::string(e.what()).find("not supported by the reference formulation"), std::string::npos)
            << e.what();
        EXPECT_EQ(leaf(e.getKey()), k.name) << e.what();
        EXPECT_GT(e.getLine(), 0) << e.what();
        refused.insert(spec.path + "." + k.name);
      }
    }
  }
  // Exactly the keys the reference documents as unsupported (ReferenceScene.h).
  EXPECT_EQ(refused, referenceUnsupported());
  EXPECT_EQ(refused, (std::set<std::string>{"shafts[].modes",
                                            "shafts[].cutoff_hz",
                                            "shafts[].basis_elements",
                                            "shafts[].static_corrections",
                                            "shafts[].static_correction_hz",
                                            "mechanism.rod.modes",
                                            "mechanism.rod.cutoff_hz",
                                            "mechanism.rod.basis_elements",
                                            "mechanism.rod.static_corrections",
                                            "mechanism.rod.static_correction_hz",
                                            "mechanism.rod.out_of_plane_corrections",
                                            ".unbalances",
                                            ".gravity",
                                            ".drives",
                                            ".loads",
                                            ".static_loads",
                                            "run.initial_deflection",
                                            ".bodies",
                                            ".loops",
                                            ".couplings",
                                            "bearings[].housing"}));
}

TEST(SceneSchema, ReferenceExceptionsNameSchemaKeys) {
  for (const auto& e : flexmech_reference::getReferenceKeyExceptions()) {
    const auto variants = getSceneSchema().getVariants(e.table);
    EXPECT_TRUE(std::any_of(variants.begin(), variants.end(), [&](const TableSpec* t) { return t->findKey(e.key); }))
        << e.table << "." << e.key << " is not a key of the schema";
    EXPECT_FALSE(e.why.empty());
  }
}

TEST(SceneSchema, ReferenceRefusesTheModalRepresentation) {
  SceneDocument doc = SceneDocument::load(kExamples + "/paper_coupled.toml");
  doc.applyOverride("shafts[0].representation=\"modal\"");
  try {
    flexmech_reference::readReferenceScene(doc);
    FAIL() << "accepted a modal shaft";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.getKey(), "shafts[0].representation");
    EXPECT_NE(std::string(e.what()).find("not supported by the reference formulation"), std::string::npos) << e.what();
  }
}

// An unknown key in every table (every variant) is refused by `read`, naming the
// file, the line that holds the key, and the key.
void expectUnknownKeyRefused(bool reference, const std::function<void(const SceneDocument&)>& read) {
  int tables = 0;
  for (const TableSpec& spec : getSceneSchema().getTables()) {
    SCOPED_TRACE(label(spec, "no_such_key") + (reference ? " (reference)" : ""));
    toml::value root = baseFor(spec, reference);
    const auto found = tablesOf(root, spec);
    ASSERT_FALSE(found.empty());
    found.front()->as_table()["no_such_key"] = toml::value(1);
    std::ostringstream text;
    text << std::setprecision(17) << root;
    const SceneDocument doc = SceneDocument::parse(text.str(), "unknown_key.toml");
    try {
      read(doc);
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      ++tables;
      EXPECT_EQ(leaf(e.getKey()), "no_such_key") << e.what();
      EXPECT_NE(std::string(e.what()).find("unknown key (allowed here: "), std::string::npos) << e.what();
      EXPECT_EQ(e.getFile(), "unknown_key.toml");
      ASSERT_GT(e.getLine(), 0) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("unknown_key.toml:" + std::to_string(e.getLine()) + ": key '", 0), 0u)
          << e.what();
      std::istringstream lines(text.str());
      std::string line;
      for (int n = 0; n < e.getLine(); ++n) std::getline(lines, line);
      EXPECT_NE(line.find("no_such_key"), std::string::npos) << "line " << e.getLine() << ": " << line;
      // The message lists what the schema allows there.
      for (const KeySpec& k : spec.keys) EXPECT_NE(std::string(e.what()).find("'" + k.name + "'"), std::string::npos);
    }
  }
  EXPECT_EQ(tables, static_cast<int>(getSceneSchema().getTables().size()));
}

TEST(SceneSchema, UnknownKeyInEveryTableIsRefusedByTheSimbodyReader) {
  expectUnknownKeyRefused(false, [](const SceneDocument& doc) { SceneModel model(doc); });
}

TEST(SceneSchema, UnknownKeyInEveryTableIsRefusedByTheReference) {
  expectUnknownKeyRefused(true, [](const SceneDocument& doc) { flexmech_reference::readReferenceScene(doc); });
}

TEST(SceneSchema, UnknownKeyInAnUnusedSectionIsRefused) {
  // No body reads this section, so only the schema's walk over every table sees it.
  SceneDocument doc = SceneDocument::load(kExamples + "/paper_coupled.toml");
  const std::string text =
      doc.toToml() + "\n[sections.spare]\nshape = \"solid-circle\"\nradius = 0.01\nradius_mm = 10\n";
  const SceneDocument spare = SceneDocument::parse(text, "spare.toml");
  for (const auto& read : std::vector<std::function<void()>>{[&] { SceneModel model(spare); },
                                                             [&] { flexmech_reference::readReferenceScene(spare); }}) {
    try {
      read();
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.getKey(), "sections.spare.radius_mm") << e.what();
    }
  }
}

namespace {

// A value just outside `r` (below its minimum, else above its maximum), or none.
// Whole numbers step by one.
std::vector<double> outside(const flexmech::scene::Range& r, bool whole) {
  std::vector<double> out;
  const auto beyond = [whole](double bound, bool open, double direction) {
    if (open) return bound;
    return bound + direction * (whole ? 1 : std::max(1e-3 * std::abs(bound), 1e-20));
  };
  if (!std::isinf(r.min)) out.push_back(beyond(r.min, r.minOpen, -1));
  if (!std::isinf(r.max)) out.push_back(beyond(r.max, r.maxOpen, +1));
  return out;
}

std::string toToml(double x, KeyType type) {
  std::ostringstream s;
  if (type == KeyType::Integer) {
    s << static_cast<long long>(x);
  } else {
    s << std::setprecision(17) << x;
    if (s.str().find_first_of(".e") == std::string::npos) s << ".0";
  }
  return s.str();
}

}  // namespace

TEST(SceneSchema, EveryDocumentedRangeIsTheSimbodyReadersOwn) {
  // A value just outside the documented range is refused, naming the key: the
  // schema does not promise more than the reader accepts (and the range test above
  // shows the example inside it is accepted).
  int checked = 0;
  for (const TableSpec& spec : getSceneSchema().getTables()) {
    for (const KeySpec& k : spec.keys) {
      if (k.type != KeyType::Number && k.type != KeyType::Integer) continue;
      for (const double x : outside(k.range, k.type == KeyType::Integer)) {
        const std::string value = toToml(x, k.type);
        SCOPED_TRACE(label(spec, k.name) + " = " + value);
        toml::value root = baseFor(spec, false);
        toml::value& t = *tablesOf(root, spec).front();
        makeRoomFor(t, k.name);
        t.as_table()[k.name] = parseValue(value);
        const SceneDocument doc = documentOf(root, "out_of_range.toml");
        try {
          SceneModel model(doc);
          ADD_FAILURE() << "accepted";
        } catch (const SceneError& e) {
          EXPECT_EQ(leaf(e.getKey()), k.name) << e.what();
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 50);
}

namespace {

// Reading a choice key set to a value the schema does not allow is refused, naming
// the key and listing exactly the schema's choices.
void expectBadChoiceRefused(const TableSpec& spec, const KeySpec& k, bool reference,
                            const std::function<void(const SceneDocument&)>& read) {
  SCOPED_TRACE(label(spec, k.name) + " = \"bogus\"" + (reference ? " (reference)" : ""));
  toml::value root = baseFor(spec, reference);
  toml::value& t = *tablesOf(root, spec).front();
  t.as_table()[k.name] = toml::value("bogus");
  try {
    read(documentOf(root, "bad_choice.toml"));
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(leaf(e.getKey()), k.name) << e.what();
    std::string allowed;
    for (const std::string& c : k.choices) allowed += (allowed.empty() ? "'" : ", '") + c + "'";
    EXPECT_NE(std::string(e.what()).find("'bogus' is not allowed (allowed: " + allowed + ")"), std::string::npos)
        << e.what();
  }
}

}  // namespace

TEST(SceneSchema, EveryChoiceIsTheReadersOwn) {
  int checked = 0;
  for (const TableSpec& spec : getSceneSchema().getTables())
    for (const KeySpec& k : spec.keys)
      if (k.type == KeyType::Choice) {
        expectBadChoiceRefused(spec, k, false, [](const SceneDocument& doc) { SceneModel model(doc); });
        ++checked;
      }
  EXPECT_GT(checked, 20);
  // The reference reads these itself; a probe's kind and a section's shape select
  // the table's keys, so both readers refuse a bad one.
  const std::vector<std::pair<std::string, std::string>> read{
      {"shafts[]", "coordinates"},         {"shafts[]", "theory"}, {"shafts[]", "representation"},
      {"mechanism.rod", "representation"}, {"drive", "type"},      {"mechanism", "geometry"},
      {"sections.NAME", "shape"},          {"probes[]", "kind"}};
  for (const auto& [path, key] : read) {
    const TableSpec& spec = *getSceneSchema().getVariants(path).front();
    expectBadChoiceRefused(spec, *spec.findKey(key), true,
                           [](const SceneDocument& doc) { flexmech_reference::readReferenceScene(doc); });
  }
}

namespace {

// What a scene builds to, for comparing two: the run settings, the probes' names,
// the initial state, and the derivatives at that state with every coordinate and
// speed moved a little (at the undeformed steady state the elastic rates are zero
// whatever the inertia, stiffness or joint).
struct Built {
  flexmech::RunSettings run;
  std::vector<std::string> probes;
  std::vector<double> y, ydot;
};

Built build(const SceneDocument& doc) {
  SceneModel model(doc);
  Built b;
  b.run = model.getRunSettings();
  for (const auto& p : model.getProbes()) b.probes.push_back(p.name);
  SimTK::State s = model.getInitialState();
  for (int i = 0; i < s.getNY(); ++i) b.y.push_back(s.getY()[i]);
  for (int i = 0; i < s.getNQ(); ++i) s.updQ()[i] += 1e-6 * std::sin(i + 1.0);
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] += 1e-3 * std::cos(i + 1.0);
  model.getSystem().realize(s, SimTK::Stage::Acceleration);
  for (int i = 0; i < s.getNY(); ++i) b.ydot.push_back(s.getYDot()[i]);
  return b;
}

std::optional<toml::value> defaultAsToml(const KeySpec& k) {
  try {
    return parseValue(k.defaultValue);
  } catch (const std::exception&) {
    return std::nullopt;  // "required", "see meaning", ...
  }
}

}  // namespace

TEST(SceneSchema, EveryDocumentedDefaultIsTheSimbodyReadersOwn) {
  // The scene without the key and the scene with key = its documented default
  // build the same model (settings, probes, initial state and its derivatives).
  int compared = 0;
  for (const TableSpec& spec : getSceneSchema().getTables()) {
    for (const KeySpec& k : spec.keys) {
      if (isSubTable(k.type)) continue;
      const auto fallback = defaultAsToml(k);
      if (!fallback) continue;
      SCOPED_TRACE(label(spec, k.name) + " = " + k.defaultValue);
      toml::value without = baseFor(spec, false);
      tablesOf(without, spec).front()->as_table().erase(k.name);
      toml::value with = without;
      tablesOf(with, spec).front()->as_table()[k.name] = *fallback;
      Built a, b;
      try {
        a = build(documentOf(without, "without.toml"));
      } catch (const SceneError&) {
        continue;  // the key is needed here (representation of a modal body)
      }
      ASSERT_NO_THROW(b = build(documentOf(with, "with.toml")));
      EXPECT_EQ(a.run.duration, b.run.duration);
      EXPECT_EQ(a.run.outputInterval, b.run.outputInterval);
      EXPECT_EQ(a.run.cpuLimit, b.run.cpuLimit);
      EXPECT_EQ(a.run.integrator.type, b.run.integrator.type);
      EXPECT_EQ(a.run.integrator.accuracy, b.run.integrator.accuracy);
      EXPECT_EQ(a.run.integrator.constraintTolerance, b.run.integrator.constraintTolerance);
      EXPECT_EQ(a.run.integrator.fixedStep, b.run.integrator.fixedStep);
      EXPECT_EQ(a.run.integrator.maxStep, b.run.integrator.maxStep);
      EXPECT_EQ(a.run.integrator.orderLimit, b.run.integrator.orderLimit);
      EXPECT_EQ(a.probes, b.probes);
      ASSERT_EQ(a.y.size(), b.y.size());
      for (size_t i = 0; i < a.y.size(); ++i) {
        EXPECT_NEAR(a.y[i], b.y[i], 1e-12 * (1 + std::abs(a.y[i]))) << "y[" << i << "]";
        EXPECT_NEAR(a.ydot[i], b.ydot[i], 1e-9 * (1 + std::abs(a.ydot[i]))) << "ydot[" << i << "]";
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);
}

TEST(SceneSchema, Paper5IsASynonymOfLateralTorsionInBothReaders) {
  // The coupled scene names its shafts' coordinates "paper5"; with "lateral-torsion"
  // instead it builds the same model, to the last bit, and the reference reads both.
  std::ifstream in(kExamples + "/paper_coupled.toml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string old = text.str(), from = "coordinates = \"paper5\"", to = "coordinates = \"lateral-torsion\"";
  std::string renamed = old;
  int replaced = 0;
  for (size_t at = renamed.find(from); at != std::string::npos; at = renamed.find(from, at + to.size()), ++replaced)
    renamed.replace(at, from.size(), to);
  ASSERT_EQ(replaced, 2) << "the scene's two shafts name their coordinates \"paper5\"";
  const SceneDocument a = SceneDocument::parse(old, "paper5.toml");
  const SceneDocument b = SceneDocument::parse(renamed, "lateral_torsion.toml");
  const Built x = build(a), y = build(b);
  EXPECT_EQ(x.probes, y.probes);
  EXPECT_EQ(x.y, y.y);
  EXPECT_EQ(x.ydot, y.ydot);
  EXPECT_GT(x.y.size(), 100u);
  EXPECT_NO_THROW(flexmech_reference::readReferenceScene(a));
  EXPECT_NO_THROW(flexmech_reference::readReferenceScene(b));
  // And the schema documents the synonym next to the new name.
  const KeySpec* k = getSceneSchema().getVariants("shafts[]").front()->findKey("coordinates");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->defaultValue, "\"lateral-torsion\"");
  EXPECT_NE(k->meaning.find("\"paper5\" (the paper's five) is a synonym of \"lateral-torsion\""), std::string::npos);
}
