#include "flexmech/scene/SceneReader.h"

#include "../element/Checks.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace flexmech::scene {
namespace {

std::string formatNumber(double v) { return detail::formatValue(v); }

std::string typeName(const toml::value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return "a boolean";
    case toml::value_t::integer: return "an integer";
    case toml::value_t::floating: return "a number";
    case toml::value_t::string: return "a string";
    case toml::value_t::array: return "an array";
    case toml::value_t::table: return "a table";
    default: return "a date or time";
  }
}

std::string joinQuoted(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", '" : "'") + items[i] + "'";
  return out;
}

// Splits "a.b[2].c" into {"a", "b", "[2]", "c"}.
std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string current;
  for (size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (!current.empty()) parts.push_back(current);
      current.clear();
    } else if (c == '[') {
      if (!current.empty()) parts.push_back(current);
      const size_t close = path.find(']', i);
      if (close == std::string::npos) throw std::invalid_argument("missing ']'");
      parts.push_back(path.substr(i, close - i + 1));
      current.clear();
      i = close;
    } else {
      current += c;
    }
  }
  if (!current.empty()) parts.push_back(current);
  return parts;
}

// toml11 parses arrays and inline tables recursively, one stack frame chain per
// level, so tens of thousands of '[' overflow the stack before it can report
// anything. This scan counts the nesting (outside strings and comments) and
// refuses the text before toml11 sees it; it also bounds dotted keys (a.b.c...),
// which build one table per part, and the entries of one array or inline table
// (toml11's time grows with the square of their number: 1e5 take minutes).
void checkNesting(const std::string& text, const std::string& name) {
  int depth = 0, line = 1;
  std::vector<long> entries;  // commas seen in each open array or inline table
  auto tooDeep = [&](const std::string& what) {
    return SceneError(
        name, line, "",
        what + " nest deeper than " + std::to_string(kMaxNesting) + " levels (the limit; a scene needs at most 4)");
  };
  size_t i = 0;
  // Skips a string starting at i (i at its first quote); counts its newlines.
  auto skipString = [&] {
    const char q = text[i];
    const bool multi = text.compare(i, 3, std::string(3, q)) == 0;
    i += multi ? 3 : 1;
    for (; i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        if (!multi) return;  // unterminated: toml11 reports it
      }
      if (q == '"' && text[i] == '\\') {
        ++i;
        if (i < text.size() && text[i] == '\n') ++line;
        continue;
      }
      if (text[i] == q && (!multi || text.compare(i, 3, std::string(3, q)) == 0)) {
        i += multi ? 2 : 0;
        return;
      }
    }
  };
  int dots = 0;  // dots in the current run of bare-key characters
  for (; i < text.size(); ++i) {
    const char c = text[i];
    const bool bare = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ' ';
    if (!bare) dots = 0;
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      skipString();
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) throw tooDeep("arrays and inline tables");
      entries.push_back(0);
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
      if (!entries.empty()) entries.pop_back();
    } else if (c == ',' && !entries.empty() && ++entries.back() >= kMaxArrayEntries) {
      throw SceneError(name, line, "",
                       "an array or inline table with more than " + std::to_string(kMaxArrayEntries) +
                           " entries (the limit; a shaft has at most 1001 stations)");
    } else if (c == '.' && ++dots > kMaxNesting) {
      throw tooDeep("dotted keys");
    }
  }
}

// The literal text of a value as written (for numbers the parser may have clamped).
std::string literalOf(const toml::value& v) {
  const toml::source_location loc = v.location();
  const std::string& line = loc.line_str();
  if (loc.column() < 1 || loc.column() - 1 >= line.size()) return "";
  std::string token = line.substr(loc.column() - 1, loc.region());
  token.erase(std::remove(token.begin(), token.end(), '_'), token.end());  // 1_000 is TOML for 1000
  return token;
}

// Why a number cannot be used as written ("" when it can): toml11 clamps integers
// beyond 64 bits to +-(2^63 - 1) and floats beyond a double's range to +-1.8e308
// (or 0 below it) without a word, so the clamped values are caught here.
std::string numberProblem(const toml::value& v) {
  if (v.is_integer()) {
    const auto x = v.as_integer();
    if (x == std::numeric_limits<std::int64_t>::max() || x == std::numeric_limits<std::int64_t>::min())
      return "the integer " + literalOf(v) + " is out of range (allowed: |n| < 2^63 = 9223372036854775808)";
    return "";
  }
  if (!v.is_floating()) return "";
  const double x = v.as_floating();
  if (!std::isfinite(x)) return "must be a finite number (got " + literalOf(v) + ")";
  const std::string token = literalOf(v);
  errno = 0;
  char* end = nullptr;
  const double again = std::strtod(token.c_str(), &end);
  const bool overflow = std::abs(x) == std::numeric_limits<double>::max() && std::abs(again) == HUGE_VAL;
  if (overflow || (errno == ERANGE && again == 0 && x == 0))
    return "the number " + token + " is out of the range of a double (allowed: 2.3e-308 <= |x| <= 1.8e308, or 0)";
  return "";
}

// Refuses the numbers toml11 read wrongly (numberProblem) and trees nested deeper
// than kMaxNesting (dotted keys the text scan did not count), naming the key.
void checkValues(const toml::value& v, const std::string& path, const std::string& file, int depth) {
  auto fail = [&](const std::string& problem) {
    const auto loc = v.location();
    const bool here = loc.file_name() == file;
    throw SceneError(file, here ? static_cast<int>(loc.line()) : 0, path, problem, here ? "" : loc.file_name());
  };
  if (depth > kMaxNesting) fail("nested deeper than " + std::to_string(kMaxNesting) + " levels (the limit)");
  if (v.is_table()) {
    for (const auto& [key, value] : v.as_table())
      checkValues(value, path.empty() ? key : path + "." + key, file, depth + 1);
  } else if (v.is_array()) {
    const auto& array = v.as_array();
    for (size_t i = 0; i < array.size(); ++i)
      checkValues(array[i], path + "[" + std::to_string(i) + "]", file, depth + 1);
  } else if (const std::string problem = numberProblem(v); !problem.empty()) {
    fail(problem);
  }
}

}  // namespace

SceneError::SceneError(std::string file, int line, std::string key, const std::string& problem, std::string source)
    : std::runtime_error(
          file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
          (key.empty() ? std::string() : "key '" + key + "'") +
          (source.empty() ? std::string() : (key.empty() ? "" : " ") + std::string("(from ") + source + ")") +
          (key.empty() && source.empty() ? "" : ": ") + problem),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      source_(std::move(source)),
      problem_(problem) {}

SceneTable::SceneTable(std::shared_ptr<const toml::value> owner, const toml::value& table, std::string path,
                       std::string file)
    : owner_(std::move(owner)), table_(&table), path_(std::move(path)), file_(std::move(file)) {}

int SceneTable::lineOf(const toml::value& v) const {
  const auto loc = v.location();
  return loc.file_name() == file_ ? static_cast<int>(loc.line()) : 0;
}

// Values from overrides are parsed under the override's own name (applyOverride).
std::string SceneTable::sourceOf(const toml::value& v) const {
  const std::string name = v.location().file_name();
  return name == file_ || name.rfind("--", 0) != 0 ? "" : name;
}

int SceneTable::getLine() const { return lineOf(*table_); }

std::string SceneTable::keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

SceneError SceneTable::makeError(const std::string& key, const std::string& problem) const {
  if (!has(key)) return SceneError(file_, getLine(), keyPath(key), problem);
  const toml::value& v = table_->as_table().at(key);
  return SceneError(file_, lineOf(v), keyPath(key), problem, sourceOf(v));
}

bool SceneTable::has(const std::string& key) const { return table_->is_table() && table_->as_table().count(key) > 0; }

const toml::value& SceneTable::require(const std::string& key) const {
  if (!has(key))
    throw SceneError(file_, getLine(), keyPath(key),
                     "missing" + (path_.empty() ? std::string() : " in table '" + path_ + "'"));
  return table_->as_table().at(key);
}

double SceneTable::getNumber(const std::string& key) const {
  const toml::value& v = require(key);
  double x = 0;
  if (v.is_floating())
    x = v.as_floating();
  else if (v.is_integer())
    x = static_cast<double>(v.as_integer());
  else
    throw makeError(key, "must be a number (got " + typeName(v) + ")");
  if (!std::isfinite(x)) throw makeError(key, "must be finite (got " + formatNumber(x) + ")");
  return x;
}

double SceneTable::getNumber(const std::string& key, double fallback) const {
  return has(key) ? getNumber(key) : fallback;
}

double SceneTable::getPositive(const std::string& key) const {
  const double x = getNumber(key);
  if (!(x > 0)) throw makeError(key, "must be positive (got " + formatNumber(x) + ")");
  return x;
}

double SceneTable::getPositive(const std::string& key, double fallback) const {
  return has(key) ? getPositive(key) : fallback;
}

double SceneTable::getNonNegative(const std::string& key) const {
  const double x = getNumber(key);
  if (x < 0) throw makeError(key, "must be zero or positive (got " + formatNumber(x) + ")");
  return x;
}

double SceneTable::getNonNegative(const std::string& key, double fallback) const {
  return has(key) ? getNonNegative(key) : fallback;
}

int SceneTable::getInteger(const std::string& key, int minimum) const {
  const toml::value& v = require(key);
  if (!v.is_integer()) throw makeError(key, "must be a whole number (got " + typeName(v) + ")");
  const auto x = v.as_integer();
  if (x < minimum || x > 1000000000)
    throw makeError(
        key, "must be a whole number of at least " + std::to_string(minimum) + " (got " + std::to_string(x) + ")");
  return static_cast<int>(x);
}

int SceneTable::getInteger(const std::string& key, int minimum, int fallback) const {
  return has(key) ? getInteger(key, minimum) : fallback;
}

bool SceneTable::getBool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const toml::value& v = require(key);
  if (!v.is_boolean()) throw makeError(key, "must be true or false (got " + typeName(v) + ")");
  return v.as_boolean();
}

std::string SceneTable::getString(const std::string& key) const {
  const toml::value& v = require(key);
  if (!v.is_string()) throw makeError(key, "must be a string (got " + typeName(v) + ")");
  return v.as_string().str;
}

std::string SceneTable::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? getString(key) : fallback;
}

std::string SceneTable::getChoice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string s = getString(key);
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
    throw makeError(key, "'" + s + "' is not allowed (allowed: " + joinQuoted(allowed) + ")");
  return s;
}

std::string SceneTable::getChoice(const std::string& key, const std::vector<std::string>& allowed,
                                  const std::string& fallback) const {
  return has(key) ? getChoice(key, allowed) : fallback;
}

std::vector<double> SceneTable::getNumbers(const std::string& key) const {
  const toml::value& v = require(key);
  if (!v.is_array()) throw makeError(key, "must be an array of numbers (got " + typeName(v) + ")");
  std::vector<double> out;
  for (const toml::value& e : v.as_array()) {
    if (e.is_floating())
      out.push_back(e.as_floating());
    else if (e.is_integer())
      out.push_back(static_cast<double>(e.as_integer()));
    else
      throw makeError(key, "entry " + std::to_string(out.size()) + " must be a number (got " + typeName(e) + ")");
    if (!std::isfinite(out.back())) throw makeError(key, "entry " + std::to_string(out.size() - 1) + " is not finite");
  }
  return out;
}

SceneTable SceneTable::getTable(const std::string& key) const {
  const toml::value& v = require(key);
  if (!v.is_table()) throw makeError(key, "must be a table (got " + typeName(v) + ")");
  return SceneTable(owner_, v, keyPath(key), file_);
}

std::optional<SceneTable> SceneTable::findTable(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return getTable(key);
}

std::vector<SceneTable> SceneTable::getTableArray(const std::string& key) const {
  std::vector<SceneTable> out;
  if (!has(key)) return out;
  const toml::value& v = require(key);
  if (!v.is_array()) throw makeError(key, "must be an array of tables [[" + key + "]] (got " + typeName(v) + ")");
  const auto& array = v.as_array();
  for (size_t i = 0; i < array.size(); ++i) {
    if (!array[i].is_table())
      throw makeError(key, "entry " + std::to_string(i) + " must be a table (got " + typeName(array[i]) + ")");
    out.emplace_back(owner_, array[i], keyPath(key) + "[" + std::to_string(i) + "]", file_);
  }
  return out;
}

void SceneTable::requireOnly(const std::vector<std::string>& allowed) const {
  if (!table_->is_table()) return;
  std::vector<std::string> unknown;
  for (const auto& [key, value] : table_->as_table())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) unknown.push_back(key);
  if (unknown.empty()) return;
  std::sort(unknown.begin(), unknown.end());  // deterministic message (the table is unordered)
  throw makeError(unknown.front(), "unknown key (allowed here: " + joinQuoted(allowed) + ")");
}

SceneDocument::SceneDocument(const SceneDocument& other)
    : root_(std::make_shared<toml::value>(*other.root_)), file_(other.file_), overrides_(other.overrides_) {}

SceneDocument& SceneDocument::operator=(const SceneDocument& other) {
  if (this != &other) *this = SceneDocument(other);
  return *this;
}

SceneDocument SceneDocument::load(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path, 0, "", "is a directory, not a scene file (give a .toml scene or a record.json)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, "", "cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > kMaxSceneBytes)
    throw SceneError(path, 0, "",
                     "is " + std::to_string(text.str().size()) + " bytes; a scene may have at most " +
                         std::to_string(kMaxSceneBytes) + " (the shipped ones have about 4000)");
  return parse(text.str(), path);
}

SceneDocument SceneDocument::parse(const std::string& text, const std::string& name) {
  SceneDocument doc;
  doc.file_ = name;
  checkNesting(text, name);
  std::istringstream in(text);
  try {
    doc.root_ = std::make_shared<toml::value>(toml::parse(in, name));
  } catch (const toml::syntax_error& e) {
    // toml11's message spans several lines with a caret; keep its first problem line.
    std::string what = e.what();
    const size_t brk = what.find('\n');
    const std::string first = what.substr(0, brk);
    throw SceneError(name, static_cast<int>(e.location().line()), "",
                     "not valid TOML: " + (first.rfind("[error] ", 0) == 0 ? first.substr(8) : first));
  }
  checkValues(*doc.root_, "", name, 0);
  return doc;
}

void SceneDocument::applyOverride(const std::string& assignment, const std::string& option) {
  // Messages quote the override, shortened: it may be a value of any length.
  const std::string where =
      option + " '" + (assignment.size() > 120 ? assignment.substr(0, 100) + "..." : assignment) + "'";
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("command line", 0, "", where + ": expected path=value, e.g. bearing.k=1e7");
  const std::string path = assignment.substr(0, eq);
  toml::value value;
  // Parsed under the option's own name: SceneTable::sourceOf then names it in
  // any later message about this value.
  const std::string origin = option + " " + (assignment.size() > 120 ? assignment.substr(0, 100) + "..." : assignment);
  try {
    checkNesting("v = " + assignment.substr(eq + 1), origin);
    std::istringstream in("v = " + assignment.substr(eq + 1));
    value = toml::find(toml::parse(in, origin), "v");
    checkValues(value, path, "", 0);
  } catch (const SceneError& e) {
    throw SceneError("command line", 0, path, where + ": " + e.getProblem());
  } catch (const std::exception&) {
    throw SceneError("command line", 0, path,
                     where +
                         ": the value is not a TOML value (number, \"string\", "
                         "true/false or [array])");
  }
  std::vector<std::string> parts;
  try {
    parts = splitPath(path);
  } catch (const std::exception& e) {
    throw SceneError("command line", 0, path, where + ": " + e.what());
  }
  toml::value* node = root_.get();
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (part.front() == '[') {
      size_t index = 0;
      try {
        index = std::stoul(part.substr(1, part.size() - 2));
      } catch (const std::exception&) {
        throw SceneError("command line", 0, path, where + ": '" + part + "' is not an array index");
      }
      if (!node->is_array() || index >= node->as_array().size())
        throw SceneError("command line", 0, path, where + ": '" + walked + "' has no entry " + part);
      node = &node->as_array()[index];
      walked += part;
    } else {
      if (!node->is_table()) throw SceneError("command line", 0, path, where + ": '" + walked + "' is not a table");
      auto& table = node->as_table();
      if (!table.count(part)) {
        if (!last)
          throw SceneError("command line", 0, path,
                           where + ": the scene has no table '" + (walked.empty() ? part : walked + "." + part) + "'");
        table[part] = value;  // a new key in an existing table; its requireOnly checks it
        overrides_.push_back(assignment);
        return;
      }
      node = &table.at(part);
      walked += (walked.empty() ? "" : ".") + part;
    }
    if (last) {
      if (node->is_table() || (node->is_array() && !value.is_array()))
        throw SceneError(
            "command line", 0, path,
            where + ": '" + walked + "' is a " + (node->is_table() ? "table" : "array") + ", not a single value");
      *node = value;
    }
  }
  overrides_.push_back(assignment);
}

const toml::value* SceneDocument::findValue(const std::string& path) const {
  std::vector<std::string> parts;
  try {
    parts = splitPath(path);
  } catch (const std::exception&) {
    return nullptr;
  }
  const toml::value* node = root_.get();
  for (const std::string& part : parts) {
    if (part.front() == '[') {
      const std::string digits = part.substr(1, part.size() - 2);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        return nullptr;
      const size_t index = std::stoul(digits);
      if (!node->is_array() || index >= node->as_array().size()) return nullptr;
      node = &node->as_array()[index];
    } else {
      if (!node->is_table() || !node->as_table().count(part)) return nullptr;
      node = &node->as_table().at(part);
    }
  }
  return node;
}

std::string SceneDocument::toToml() const {
  std::ostringstream out;
  out << std::setprecision(17) << *root_;
  return out.str();
}

}  // namespace flexmech::scene
