// Scene parsing, --set overrides and the typed, range-checked SceneReader (docs/scenes.md).
#include "sim/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vibrobed::sim {

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace {

// splits "a.b[2].c" into the toml++ path and the parent path / leaf name
void splitKey(const std::string& key, std::string& parent, std::string& leaf) {
  const size_t dot = key.rfind('.');
  if (dot == std::string::npos) { parent.clear(); leaf = key; }
  else { parent = key.substr(0, dot); leaf = key.substr(dot + 1); }
}

const char* typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "number";
    case toml::node_type::boolean: return "boolean";
    default: return "date/time";
  }
}

void collectKeys(const toml::node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (const toml::table* t = n.as_table()) {
    for (const auto& [k, v] : *t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (v.is_table() || (v.is_array() && v.as_array()->is_array_of_tables())) collectKeys(v, key, out);
      else out.push_back(key);
    }
  } else if (const toml::array* a = n.as_array()) {
    for (size_t i = 0; i < a->size(); ++i) collectKeys(*a->get(i), prefix + "[" + std::to_string(i) + "]", out);
  }
}

// edit distance (insertions, deletions, substitutions), for the "did you mean" of unknown keys
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// the key the scene reader asked for that `key` most likely misspells: the nearest by edit distance
// (at most 2, or 3 for keys of 16 characters or more), else one with the same name in another
// table ("vibration.friction" for "contact.friction"); empty when none is near
std::string nearestKey(const std::string& key, const std::set<std::string>& known) {
  std::string best, parent, leaf;
  splitKey(key, parent, leaf);
  size_t bestDistance = key.size() >= 16 ? 3 : 2;
  for (const std::string& k : known) {
    const size_t d = editDistance(key, k);
    if (d <= bestDistance && (best.empty() || d < bestDistance)) best = k, bestDistance = d;
  }
  if (!best.empty()) return best;
  for (const std::string& k : known) {
    std::string kParent, kLeaf;
    splitKey(k, kParent, kLeaf);
    if (kLeaf == leaf) return k;
  }
  return "";
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (loOpen ? !(v > lo) : !(v >= lo)) return false;
  if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::str() const {
  std::string s = loOpen ? "(" : "[";
  s += lo <= -1e299 ? "-inf" : formatNumber(lo);
  s += ", ";
  s += hi >= 1e299 ? "inf" : formatNumber(hi);
  s += hiOpen || hi >= 1e299 ? ")" : "]";
  if (!unit.empty()) s += " " + unit;
  return s;
}

Scene parseScene(const std::string& text, const std::string& path) {
  Scene scene;
  scene.path = path;
  try {
    scene.root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw SceneError(path, "(syntax)", static_cast<int>(e.source().begin.line), "TOML syntax",
                     std::string(e.description()));
  }
  return scene;
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "(file)", 0, "", "cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseScene(buffer.str(), path);
}

void applyOverride(Scene& scene, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set", assignment, 0, "key=value", "an override must have the form key=value");
  const std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // bare word: a string
  }
  std::string parent, leaf;
  splitKey(key, parent, leaf);
  if (leaf.empty() || leaf.find('[') != std::string::npos)
    throw SceneError("--set", key, 0, "a dotted key", "cannot set this key");
  toml::table* table = &scene.root;
  if (!parent.empty()) {
    toml::node* p = scene.root.at_path(parent).node();
    if (!p) {
      // create the missing tables along a plain dotted path
      std::stringstream ss(parent);
      std::string part;
      while (std::getline(ss, part, '.')) {
        if (part.find('[') != std::string::npos)
          throw SceneError("--set", key, 0, "an existing array element", "no such element");
        auto [it, inserted] = table->insert(part, toml::table{});
        table = it->second.as_table();
        if (!table) throw SceneError("--set", key, 0, "a table", "'" + part + "' is not a table");
      }
    } else {
      table = p->as_table();
      if (!table) throw SceneError("--set", key, 0, "a table", "'" + parent + "' is not a table");
    }
  }
  table->insert_or_assign(leaf, *parsed.get("v"));
  scene.overridden.insert(key);
}

const toml::node* SceneReader::node(const std::string& key) const {
  return scene_.root.at_path(key).node();
}

bool SceneReader::has(const std::string& key) const { return node(key) != nullptr; }

SceneError SceneReader::error(const std::string& key, const std::string& allowed, const std::string& message) const {
  if (scene_.overridden.count(key)) return SceneError("--set", key, 0, allowed, message);
  const toml::node* n = node(key);
  int line = n ? static_cast<int>(n->source().begin.line) : 0;
  if (!n) {
    // point at the enclosing table when the key itself is missing
    std::string parent, leaf;
    splitKey(key, parent, leaf);
    if (const toml::node* p = parent.empty() ? nullptr : node(parent)) line = static_cast<int>(p->source().begin.line);
  }
  return SceneError(scene_.path, key, line, allowed, message);
}

double SceneReader::number(const std::string& key, double fallback, const Range& range) {
  used_.insert(key);
  const toml::node* n = node(key);
  double v = fallback;
  if (n) {
    if (auto d = n->value_exact<double>()) v = *d;
    else if (auto i = n->value_exact<int64_t>()) v = static_cast<double>(*i);
    else throw error(key, range.str(), std::string("expected a number, got a ") + typeName(*n));
  }
  if (!range.contains(v)) throw error(key, range.str(), "value " + formatNumber(v) + " is out of range");
  return v;
}

int SceneReader::integer(const std::string& key, int fallback, const Range& range) {
  used_.insert(key);
  const toml::node* n = node(key);
  int64_t v = fallback;
  if (n) {
    if (auto i = n->value_exact<int64_t>()) v = *i;
    else throw error(key, range.str(), std::string("expected an integer, got a ") + typeName(*n));
  }
  if (!range.contains(static_cast<double>(v)))
    throw error(key, range.str(), "value " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

bool SceneReader::boolean(const std::string& key, bool fallback) {
  used_.insert(key);
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (auto b = n->value_exact<bool>()) return *b;
  throw error(key, "true | false", std::string("expected a boolean, got a ") + typeName(*n));
}

std::string SceneReader::text(const std::string& key, const std::string& fallback) {
  used_.insert(key);
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (auto s = n->value_exact<std::string>()) return *s;
  throw error(key, "a string", std::string("expected a string, got a ") + typeName(*n));
}

std::string SceneReader::choice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& allowed) {
  const std::string v = text(key, fallback);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + ("\"" + a + "\"");
  for (const auto& a : allowed)
    if (a == v) return v;
  throw error(key, list, "unknown value \"" + v + "\"");
}

std::vector<double> SceneReader::numbers(const std::string& key, const std::vector<double>& fallback, size_t count,
                                         const Range& range) {
  used_.insert(key);
  const toml::node* n = node(key);
  if (!n) return fallback;
  const std::string allowed = std::to_string(count) + " numbers in " + range.str();
  const toml::array* a = n->as_array();
  if (!a) throw error(key, allowed, std::string("expected an array, got a ") + typeName(*n));
  if (count && a->size() != count) throw error(key, allowed, "expected " + std::to_string(count) + " values, got " + std::to_string(a->size()));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    double v;
    if (auto d = e.value_exact<double>()) v = *d;
    else if (auto i = e.value_exact<int64_t>()) v = static_cast<double>(*i);
    else throw error(key, allowed, std::string("expected numbers, got a ") + typeName(e));
    if (!range.contains(v)) throw error(key, allowed, "value " + formatNumber(v) + " is out of range");
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> SceneReader::texts(const std::string& key, const std::vector<std::string>& allowed) {
  used_.insert(key);
  const toml::node* n = node(key);
  if (!n) return {};
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + ("\"" + a + "\"");
  const toml::array* a = n->as_array();
  if (!a) throw error(key, "an array of " + list, std::string("expected an array, got a ") + typeName(*n));
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    auto s = e.value_exact<std::string>();
    if (!s) throw error(key, "an array of " + list, "expected strings");
    bool ok = allowed.empty();
    for (const auto& x : allowed) ok = ok || x == *s;
    if (!ok) throw error(key, list, "unknown value \"" + *s + "\"");
    out.push_back(*s);
  }
  return out;
}

size_t SceneReader::arraySize(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return 0;
  if (const toml::array* a = n->as_array()) return a->size();
  throw error(key, "an array", std::string("expected an array, got a ") + typeName(*n));
}

void SceneReader::checkAllKeysUsed() const {
  std::vector<std::string> keys;
  collectKeys(scene_.root, "", keys);
  for (const auto& k : keys)
    if (!used_.count(k)) {
      const std::string near = nearestKey(k, used_);
      throw error(k, "see docs/scenes.md", near.empty() ? "unknown key" : "unknown key; did you mean '" + near + "'?");
    }
}

}  // namespace vibrobed::sim
