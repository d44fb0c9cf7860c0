#include "scene_loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "sinter/coupling/dem_layer.hpp"
#include "sinter/coupling/dem_scene.hpp"
#include "sinter/coupling/registry.hpp"
#include "sinter/coupling/schema.hpp"

namespace sinter::app {
namespace {
using coupling::FileSchema;
using coupling::ParameterSpec;
using coupling::ParameterType;
using coupling::ParameterValues;
using coupling::TableSpec;
using coupling::Value;

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    out.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += (i ? "." : "") + parts[i];
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Validates one TOML document against one file schema.
class Validator {
public:
  Validator(const FileSchema& schema, const toml::table& doc, std::string file,
            const std::map<std::string, std::string>& overrides)
      : schema_(schema), doc_(doc), file_(std::move(file)), overrides_(overrides) {}

  ParameterValues run() {
    instantiate();
    walk(doc_, "");
    resolve();
    return std::move(values_);
  }
  // Specs of resolved keys that refer to material-file groups.
  const std::vector<std::pair<std::string, std::string>>& references() const { return references_; }

  [[noreturn]] void fail_at(const toml::node* node, const std::string& key, const std::string& what) const {
    throw InputError(fmt::format("{}: key '{}': {}", where(node, key), shown(key), what));
  }

  // A key as a message shows it: a hostile or corrupted one of megabytes is cut to its first 120 characters.
  static std::string shown(const std::string& key) {
    if (key.size() <= 200) return key;
    std::size_t cut = 120;
    while (cut > 0 && (static_cast<unsigned char>(key[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
    return fmt::format("{}... ({} characters)", key.substr(0, cut), key.size());
  }

  std::string where(const toml::node* node, const std::string& key) const {
    auto o = overrides_.find(key);
    if (o != overrides_.end()) return fmt::format("{} (from --set {})", file_, o->second);
    if (node && node->source().begin.line > 0)
      return fmt::format("{}:{}:{}", file_, node->source().begin.line, node->source().begin.column);
    return file_;
  }

private:
  struct Instance {
    std::string path;
    const TableSpec* spec;
  };

  const toml::node* node_at(const std::string& full) const {
    const toml::node* n = &doc_;
    for (const auto& part : split_key(full)) {
      const auto* t = n->as_table();
      if (!t) return nullptr;
      n = t->get(part);
      if (!n) return nullptr;
    }
    return n;
  }

  // Concrete table paths for a spec path with '*' segments.
  void expand(const std::vector<std::string>& parts, std::size_t i, const toml::table& t, const std::string& prefix,
              std::vector<std::string>& out) const {
    if (i == parts.size()) { out.push_back(prefix); return; }
    auto next = [&](const std::string& key, const toml::node& n) {
      const auto* sub = n.as_table();
      if (!sub) fail_at(&n, prefix.empty() ? key : prefix + "." + key, "expected a table");
      expand(parts, i + 1, *sub, prefix.empty() ? key : prefix + "." + key, out);
    };
    if (parts[i] == "*") {
      for (const auto& [k, n] : t) next(std::string(k.str()), n);
    } else if (const auto* n = t.get(parts[i])) {
      next(parts[i], *n);
    }
  }

  void instantiate() {
    for (const auto& spec : schema_.tables) {
      const auto parts = split_key(spec.path);
      const bool wildcard = std::find(parts.begin(), parts.end(), "*") != parts.end();
      if (!wildcard && !spec.optional) {
        add_instance(spec.path, spec);
        continue;
      }
      std::vector<std::string> found;
      expand(parts, 0, doc_, "", found);
      for (const auto& p : found) add_instance(p, spec);
    }
  }

  void add_instance(const std::string& path, const TableSpec& spec) {
    instances_.push_back({path, &spec});
    tables_.insert(path);
    auto declare = [&](const ParameterSpec& p) {
      const std::string full = path + "." + p.key;
      allowed_[full] = p;
      const auto parts = split_key(full);
      for (std::size_t n = 1; n < parts.size(); ++n) tables_.insert(join(parts, n));
    };
    for (const auto& p : spec.parameters) declare(p);
    if (!spec.model_registry.empty()) {
      const std::string key = path + ".model";
      std::vector<std::string> names;
      const auto models = coupling::registry_models(spec.model_registry);
      for (const auto& m : models) names.push_back(m.name);
      ParameterSpec model = coupling::text("model", spec.default_model.empty() ? std::nullopt
                                                                                : std::optional<std::string>(spec.default_model),
                                           "model name");
      model.one_of(names);
      declare(model);
      std::string chosen = spec.default_model;
      if (const auto* n = node_at(key)) {
        if (!n->is_string()) fail_at(n, key, "expected a string naming the model");
        chosen = n->as_string()->get();
      }
      if (chosen.empty()) fail_at(node_at(path), key, fmt::format("required: one of {}", fmt::join(names, ", ")));
      auto it = std::find_if(models.begin(), models.end(), [&](const auto& m) { return m.name == chosen; });
      if (it == models.end())
        fail_at(node_at(key), key, fmt::format("unknown model '{}', expected one of {}", chosen, fmt::join(names, ", ")));
      for (const auto& p : it->parameters) declare(p);
    }
    for (std::size_t n = 1; n < split_key(path).size(); ++n) tables_.insert(join(split_key(path), n));
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (const auto& [k, node] : t) {
      const std::string full = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (allowed_.count(full)) continue;  // a value; checked in resolve()
      if (node.is_table() && tables_.count(full)) {
        walk(*node.as_table(), full);
        continue;
      }
      fail_at(&node, full, unknown_message(full, node.is_table()));
    }
  }

  std::string unknown_message(const std::string& full, bool is_table) const {
    std::string best;
    std::size_t best_d = 4;
    auto consider = [&](const std::string& cand) {
      // The distance is at least the difference of the lengths: a candidate that far off is skipped unmeasured
      // (so a key of megabytes costs nothing here).
      const std::size_t gap = full.size() > cand.size() ? full.size() - cand.size() : cand.size() - full.size();
      if (gap >= best_d) return;
      const std::size_t d = edit_distance(full, cand);
      if (d < best_d) { best_d = d; best = cand; }
    };
    for (const auto& [key, spec] : allowed_) consider(key);
    for (const auto& tab : tables_) consider(tab);
    std::string msg = is_table ? "unknown table" : "unknown key";
    // Keys that were renamed: say what they became, since an edit-distance guess cannot.
    static const std::map<std::string, std::string> renamed = {
        {"cohesion_reduces_friction",
         "renamed 'tangential_reduce'; its default is now false, as LIGGGHTS 3.8.0's (the friction caps "
         "leave the cohesive pull out)"}};
    const auto leaf = full.substr(full.rfind('.') + 1);
    if (auto r = renamed.find(leaf); r != renamed.end()) return msg + ": " + r->second;
    if (!best.empty()) msg += fmt::format(" (did you mean '{}'?)", best);
    else msg += " (see docs/scenes.md for the keys this table accepts)";
    return msg;
  }

  static bool is_integral(double v) { return std::isfinite(v) && std::floor(v) == v; }

  Value convert(const ParameterSpec& spec, const toml::node& n, const std::string& key) const {
    switch (spec.type) {
      case ParameterType::Boolean:
        if (auto b = n.value_exact<bool>()) return *b;
        fail_at(&n, key, "expected a boolean (true or false)");
      case ParameterType::Integer:
        if (auto i = n.value_exact<std::int64_t>()) return *i;
        fail_at(&n, key, "expected an integer");
      case ParameterType::Number:
        if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
        if (n.is_floating_point()) return n.as_floating_point()->get();
        fail_at(&n, key, "expected a number");
      case ParameterType::String:
        if (auto s = n.value_exact<std::string>()) return *s;
        fail_at(&n, key, "expected a string");
      case ParameterType::RowList: {
        const auto* arr = n.as_array();
        if (!arr) fail_at(&n, key, fmt::format("expected a list of rows of {} numbers", spec.columns));
        coupling::Rows out;
        for (const auto& e : *arr) {
          const auto* row = e.as_array();
          if (!row || row->size() != spec.columns)
            fail_at(&e, key, fmt::format("expected each row as a list of {} numbers ({})", spec.columns, spec.doc));
          std::vector<double> r;
          for (const auto& x : *row) {
            if (!x.is_number()) fail_at(&x, key, "expected a number");
            r.push_back(*x.value<double>());
            if (!std::isfinite(r.back())) fail_at(&x, key, "expected a finite number");
          }
          out.push_back(std::move(r));
        }
        return out;
      }
      case ParameterType::NumberList: {
        const auto* arr = n.as_array();
        if (!arr) fail_at(&n, key, "expected a list of numbers");
        coupling::Numbers out;
        for (const auto& x : *arr) {
          if (!x.is_number() || !std::isfinite(*x.value<double>())) fail_at(&x, key, "expected a finite number");
          out.push_back(*x.value<double>());
        }
        return out;
      }
      case ParameterType::StringList: {
        const auto* arr = n.as_array();
        if (!arr) fail_at(&n, key, "expected a list of strings");
        coupling::Texts out;
        for (const auto& x : *arr) {
          if (!x.is_string()) fail_at(&x, key, "expected a string");
          out.push_back(x.as_string()->get());
        }
        return out;
      }
      case ParameterType::Curve: {
        if (n.is_number()) return coupling::Table2{{0.0, *n.value<double>()}};
        const auto* arr = n.as_array();
        // An empty list is a curve's "none" where the default is none (z_changes): the resolved scene writes it so.
        const bool empty_allowed = spec.default_value && std::holds_alternative<coupling::Table2>(*spec.default_value) &&
                                   std::get<coupling::Table2>(*spec.default_value).empty();
        if (!arr || (arr->empty() && !empty_allowed))
          fail_at(&n, key, "expected a number or a non-empty list of [x, y] pairs");
        coupling::Table2 t;
        for (const auto& e : *arr) {
          const auto* pair = e.as_array();
          if (!pair || pair->size() != 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number())
            fail_at(&e, key, "expected each curve point as [x, y] with two numbers");
          t.emplace_back(*(*pair)[0].value<double>(), *(*pair)[1].value<double>());
          if (t.size() > 1 && !(t.back().first > t[t.size() - 2].first))
            fail_at(&e, key, "curve points must have strictly increasing x");
        }
        return t;
      }
    }
    fail_at(&n, key, "unsupported type");
  }

  void check_range(const ParameterSpec& spec, const Value& v, const toml::node* n, const std::string& key) const {
    double x = 0.0;
    if (const auto* d = std::get_if<double>(&v)) x = *d;
    else if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
    else if (const auto* s = std::get_if<std::string>(&v)) {
      if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
        fail_at(n, key, fmt::format("'{}' is not allowed, expected one of {}", *s, fmt::join(spec.choices, ", ")));
      return;
    } else if (const auto* t = std::get_if<coupling::Table2>(&v)) {
      // The range applies to the curve's values (a conductivity is positive at every temperature).
      for (const auto& [px, py] : *t) {
        if (!std::isfinite(px) || !std::isfinite(py)) fail_at(n, key, "curve points must be finite");
        const bool lo = spec.min_exclusive ? !(py > spec.min) : !(py >= spec.min);
        const bool hi = spec.max_exclusive ? !(py < spec.max) : !(py <= spec.max);
        if (lo || hi)
          fail_at(n, key, fmt::format("{} is out of range, expected {} {}{}{}",
                                      n && n->is_number() ? fmt::format("value {}", py)
                                                          : fmt::format("curve value {} (at x = {})", py, px),
                                      lo ? (spec.min_exclusive ? ">" : ">=") : (spec.max_exclusive ? "<" : "<="),
                                      lo ? spec.min : spec.max, spec.unit.empty() || spec.unit == "-" ? "" : " ",
                                      spec.unit == "-" ? "" : spec.unit));
      }
      return;
    } else if (const auto* list = std::get_if<coupling::Numbers>(&v)) {
      if (list->size() < spec.min_items) fail_at(n, key, fmt::format("expected at least {} number(s)", spec.min_items));
      for (std::size_t k = 0; k < list->size(); ++k) {
        coupling::ParameterSpec one = spec;
        one.type = ParameterType::Number;
        const auto* item = n && n->as_array() ? n->as_array()->get(k) : n;
        check_range(one, (*list)[k], item, key);
      }
      return;
    } else if (const auto* names = std::get_if<coupling::Texts>(&v)) {
      if (names->size() < spec.min_items) fail_at(n, key, fmt::format("expected at least {} string(s)", spec.min_items));
      for (std::size_t k = 0; k < names->size(); ++k) {
        const auto* item = n && n->as_array() ? n->as_array()->get(k) : n;
        check_range(spec, (*names)[k], item, key);
      }
      return;
    } else {
      return;
    }
    const bool lo_bad = spec.min_exclusive ? !(x > spec.min) : !(x >= spec.min);
    const bool hi_bad = spec.max_exclusive ? !(x < spec.max) : !(x <= spec.max);
    if (!std::isfinite(x) || lo_bad || hi_bad) {
      std::string range;
      if (std::isfinite(spec.min)) range += fmt::format("{} {}", spec.min_exclusive ? ">" : ">=", spec.min);
      if (std::isfinite(spec.min) && std::isfinite(spec.max)) range += " and ";
      if (std::isfinite(spec.max)) range += fmt::format("{} {}", spec.max_exclusive ? "<" : "<=", spec.max);
      fail_at(n, key, fmt::format("value {} is out of range, expected {}{}", x, range.empty() ? "a finite value" : range,
                                  spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit));
    }
  }

  void resolve() {
    for (const auto& [full, spec] : allowed_) {
      const toml::node* n = node_at(full);
      Value v;
      if (n) {
        v = convert(spec, *n, full);
      } else if (spec.default_value) {
        v = *spec.default_value;
      } else {
        const auto parts = split_key(full);
        const toml::node* parent = nullptr;
        for (std::size_t k = parts.size() - 1; k > 0 && !parent; --k) parent = node_at(join(parts, k));
        throw InputError(fmt::format("{}: key '{}': required key is missing ({}{}; {})", where(parent, full), full,
                                     coupling::type_name(spec.type),
                                     spec.unit.empty() || spec.unit == "-" ? "" : ", " + spec.unit, spec.doc));
      }
      check_range(spec, v, n, full);
      if (!spec.reference.empty()) references_.emplace_back(full, spec.reference);
      values_.set(full, std::move(v));
    }
  }

  const FileSchema& schema_;
  const toml::table& doc_;
  std::string file_;
  const std::map<std::string, std::string>& overrides_;
  std::vector<Instance> instances_;
  std::map<std::string, ParameterSpec> allowed_;
  std::set<std::string> tables_;
  ParameterValues values_;
  std::vector<std::pair<std::string, std::string>> references_;
};

// A scene or materials file is a regular file of text; anything else (a directory, /dev/zero, a pipe) or a
// file far larger than any scene is refused before it is read.
constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;

// Deeper than any scene (a scene nests 5 levels): toml++ parses and destroys nested tables recursively, so a
// file nested tens of thousands of levels deep overflowed the stack (found by tests/fuzz).
constexpr int kMaxNesting = 64;

// Refuses text nested deeper than kMaxNesting: brackets and braces, or dotted keys (a header [a.b.c] or a key
// a.b.c = ...), outside strings and comments. Names the line.
void check_nesting(const std::string& text, const std::filesystem::path& path) {
  int depth = 0, dots = 0, line = 1;
  bool in_key = true;  // at the start of a line outside brackets: a key or a header comes first
  const auto refuse = [&] {
    throw InputError(fmt::format("{}:{}: nested more than {} levels deep (tables, arrays or dotted keys): not a "
                                 "scene", path.string(), line, kMaxNesting));
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') {
      ++line;
      if (depth == 0) { in_key = true; dots = 0; }
      continue;
    }
    if (ch == '#') {  // a comment runs to the end of the line
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (ch == '"' || ch == '\'') {  // a string, basic (with escapes) or literal, single- or triple-quoted
      const bool triple = text.compare(i, 3, std::string(3, ch)) == 0;
      i += triple ? 3 : 1;
      for (; i < text.size(); ++i) {
        if (text[i] == '\n') ++line;
        if (ch == '"' && text[i] == '\\') { ++i; continue; }
        if (text[i] == ch && (!triple || text.compare(i, 3, std::string(3, ch)) == 0)) {
          if (triple) i += 2;
          break;
        }
      }
      continue;
    }
    if (ch == '[' || ch == '{') { if (++depth > kMaxNesting) refuse(); }
    else if (ch == ']' || ch == '}') depth = std::max(0, depth - 1);
    else if (ch == '=') in_key = false;
    else if (ch == '.' && (in_key || depth > 0) && ++dots > kMaxNesting) refuse();
  }
}

toml::table parse_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError(fmt::format("{}: cannot open file (no such file)", path.string()));
  if (std::filesystem::is_directory(status))
    throw InputError(fmt::format("{}: is a directory, not a scene file (a .toml file)", path.string()));
  if (!std::filesystem::is_regular_file(status))
    throw InputError(fmt::format("{}: is not a regular file (a device or a pipe?); give a scene file (.toml)", path.string()));
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxSceneBytes)
    throw InputError(fmt::format("{}: {} bytes, more than a scene file's {} MiB: not a scene", path.string(), size,
                                 kMaxSceneBytes >> 20));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  check_nesting(ss.str(), path);
  try {
    return toml::parse(ss.str(), path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", path.string(), e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

void apply_override(toml::table& doc, const std::string& assignment, std::map<std::string, std::string>& record) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected key=value, e.g. thermal.lamp.power=300", assignment));
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  if (text.find_first_of("\n\r") != std::string::npos)
    throw InputError(fmt::format("--set {}: the value holds a line break; a --set sets one key to one value (give "
                                 "each key its own --set)", key));
  toml::table parsed;
  bool ok = true;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    ok = false;
  }
  const auto parts = split_key(key);
  if (parts.size() > static_cast<std::size_t>(kMaxNesting))
    throw InputError(fmt::format("--set {}...: a key of {} levels; scene keys have at most 5", key.substr(0, 40),
                                 parts.size()));
  toml::table* t = &doc;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) n = t->insert_or_assign(parts[i], toml::table{}).first->second.as_table();
    if (!n->is_table())
      throw InputError(fmt::format("--set {}: '{}' is a value, not a table", assignment, join(parts, i + 1)));
    t = n->as_table();
  }
  if (ok && parsed.get("v")) t->insert_or_assign(parts.back(), *parsed.get("v"));
  else t->insert_or_assign(parts.back(), text);  // a bare word is a string
  record[key] = assignment;
}

// Builds a TOML document with every resolved value, for scene.resolved.toml.
toml::table to_toml(const ParameterValues& values) {
  toml::table root;
  for (const auto& [key, value] : values.all()) {
    const auto parts = split_key(key);
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      toml::node* n = t->get(parts[i]);
      if (!n) n = t->insert_or_assign(parts[i], toml::table{}).first->second.as_table();
      t = n->as_table();
    }
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, coupling::Table2>) {
            toml::array arr;
            for (const auto& [a, b] : x) arr.push_back(toml::array{a, b});
            t->insert_or_assign(parts.back(), std::move(arr));
          } else if constexpr (std::is_same_v<T, coupling::Numbers> || std::is_same_v<T, coupling::Texts>) {
            toml::array arr;
            for (const auto& v : x) arr.push_back(v);
            t->insert_or_assign(parts.back(), std::move(arr));
          } else if constexpr (std::is_same_v<T, coupling::Rows>) {
            toml::array arr;
            for (const auto& row : x) {
              toml::array r;
              for (double v : row) r.push_back(v);
              arr.push_back(std::move(r));
            }
            t->insert_or_assign(parts.back(), std::move(arr));
          } else {
            t->insert_or_assign(parts.back(), x);
          }
        },
        value);
  }
  return root;
}

std::string fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) { h ^= c; h *= 1099511628211ULL; }
  return fmt::format("{:016x}", h);
}

// Hash of a file's bytes; "missing" when it cannot be read (the model that reads it reports that, naming the key).
std::string file_hash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "missing";
  std::uint64_t h = 1469598103934665603ULL;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize got = in.gcount();
    for (std::streamsize i = 0; i < got; ++i) { h ^= static_cast<unsigned char>(buf[i]); h *= 1099511628211ULL; }
  }
  if (in.bad()) return "missing";
  return fmt::format("{:016x}", h);
}

std::set<std::string> group_names(const ParameterValues& v, const std::string& group) {
  std::set<std::string> names;
  for (const auto& [key, value] : v.all())
    if (key.rfind(group + ".", 0) == 0) names.insert(split_key(key)[1]);
  return names;
}
}  // namespace

std::string scene_key_unit(const std::string& key) {
  const auto want = split_key(key);
  // A table's own keys may hold dots (the thermal models' "lamp.power"): match the table on the key's head
  // and the parameter on the rest.
  for (const auto& t : coupling::scene_schema().tables) {
    const auto have = split_key(t.path);
    if (have.size() >= want.size()) continue;
    bool same = true;
    for (std::size_t k = 0; k < have.size() && same; ++k) same = have[k] == "*" || have[k] == want[k];
    if (!same) continue;
    std::string name;
    for (std::size_t k = have.size(); k < want.size(); ++k) name += (name.empty() ? "" : ".") + want[k];
    for (const auto& p : t.parameters)
      if (p.key == name) return p.unit;
    if (!t.model_registry.empty())
      for (const auto& m : coupling::registry_models(t.model_registry))
        for (const auto& p : m.parameters)
          if (p.key == name) return p.unit;
  }
  return "";
}

coupling::DemScene build_dem_scene(const LoadedDemScene& scene) {
  try {
    return coupling::make_dem_scene(scene.values, scene.path.parent_path());
  } catch (const std::invalid_argument& e) {
    throw InputError(locate_scene_error(scene, e.what()));
  } catch (const std::runtime_error& e) {  // unreadable particle file, insertion that cannot succeed
    throw InputError(locate_scene_error(scene, e.what()));
  }
}

bool scene_has_table(const std::filesystem::path& path, const std::string& table) {
  const toml::table doc = parse_file(path);
  return doc[table].is_table();
}

bool is_dem_scene(const std::filesystem::path& path) { return scene_has_table(path, "granular"); }

LoadedDemScene load_dem_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  LoadedDemScene out;
  out.path = path;
  toml::table doc = parse_file(path);
  std::map<std::string, std::string> set_keys;
  for (const auto& o : overrides) apply_override(doc, o, set_keys);
  Validator check(coupling::dem_schema(), doc, path.string(), set_keys);
  out.values = check.run();
  out.set_keys = set_keys;
  // The resolved copy is read from the output directory on resume: make the particle file absolute.
  const auto& file = std::get<std::string>(*out.values.find("granular.particles_file"));
  if (!file.empty() && std::filesystem::path(file).is_relative())
    out.values.set("granular.particles_file", std::filesystem::absolute(path.parent_path() / file).lexically_normal().string());
  // And the STL walls' files, for the same reason.
  for (const auto& name : out.values.children("granular.walls")) {
    const std::string key = "granular.walls." + name + ".file";
    const auto* v = out.values.find(key);
    if (!v || !std::holds_alternative<std::string>(*v)) continue;
    const std::string stl = std::get<std::string>(*v);
    if (!stl.empty() && std::filesystem::path(stl).is_relative())
      out.values.set(key, std::filesystem::absolute(path.parent_path() / stl).lexically_normal().string());
  }
  std::ostringstream s;
  s << "# Resolved DEM scene: every key with its value, as run. Written by sinter.\n" << to_toml(out.values) << "\n";
  out.resolved_toml = s.str();
  out.hash = dem_scene_hash(out.resolved_toml, out.values);
  return out;
}

std::string dem_scene_hash(const std::string& resolved_toml, const coupling::ParameterValues& values) {
  // The hash also covers the bytes of the files the scene reads (its particle file, its STL walls), so a
  // resume refuses a run whose inputs were edited since it started.
  std::string hashed = resolved_toml;
  const auto& particles = std::get<std::string>(*values.find("granular.particles_file"));
  if (!particles.empty()) hashed += "\n# granular.particles_file " + file_hash(particles);
  for (const auto& name : values.children("granular.walls")) {
    const auto* v = values.find("granular.walls." + name + ".file");
    if (v && std::holds_alternative<std::string>(*v) && !std::get<std::string>(*v).empty())
      hashed += "\n# granular.walls." + name + ".file " + file_hash(std::get<std::string>(*v));
  }
  return fnv1a64(hashed);
}

std::string locate_scene_error(const LoadedDemScene& scene, const std::string& message) {
  const std::string file = scene.path.string();
  const auto colon = message.find(": ");
  const std::string key = colon == std::string::npos ? "" : message.substr(0, colon);
  if (key.empty() || key.find(' ') != std::string::npos || key.find('.') == std::string::npos) return file + ": " + message;
  if (const auto o = scene.set_keys.find(key); o != scene.set_keys.end())
    return fmt::format("{} (from --set {}): {}", file, o->second, message);
  // The deepest table or key of the path that the file spells (a defaulted key: its table).
  int line = 0, column = 0;
  try {
    const toml::table doc = parse_file(scene.path);
    const toml::node* n = &doc;
    for (const auto& part : split_key(key)) {
      const auto* t = n->as_table();
      if (!t || !(n = t->get(part))) break;
      if (n->source().begin.line > 0) {
        line = static_cast<int>(n->source().begin.line);
        column = static_cast<int>(n->source().begin.column);
      }
    }
  } catch (const InputError&) {
  }
  return line > 0 ? fmt::format("{}:{}:{}: {}", file, line, column, message) : file + ": " + message;
}

coupling::ParameterValues load_library_scene(const std::filesystem::path& path) {
  toml::table doc = parse_file(path);
  const std::map<std::string, std::string> no_overrides;  // the validator keeps a reference
  Validator check(coupling::library_schema(), doc, path.string(), no_overrides);
  coupling::ParameterValues values = check.run();
  const auto& dem = std::get<std::string>(*values.find("library.dem_scene"));
  if (std::filesystem::path(dem).is_relative())
    values.set("library.dem_scene", std::filesystem::absolute(path.parent_path() / dem).lexically_normal().string());
  return values;
}

namespace {
// The files a DEM scene names in turn (granular.particles_file, the STL walls' files), hashed like the scene.
// A DEM scene that does not load is left to the deposition model, which reports it naming file and key.
void add_dem_scene_files(const std::string& dem_path, std::vector<InputFile>& files) {
  LoadedDemScene dem;
  try {
    dem = load_dem_scene(dem_path);
  } catch (const InputError&) {
    return;
  }
  const std::string of = " of deposition.scene";
  const auto& particles = std::get<std::string>(*dem.values.find("granular.particles_file"));
  if (!particles.empty()) files.push_back({"granular.particles_file" + of, particles, file_hash(particles)});
  for (const auto& wall : dem.values.children("granular.walls")) {
    const std::string prefix = "granular.walls." + wall;
    const auto* model = dem.values.find(prefix + ".model");
    const auto* file = dem.values.find(prefix + ".file");
    if (!model || !file || std::get<std::string>(*model) != "stl") continue;
    std::filesystem::path f = std::get<std::string>(*file);
    if (f.is_relative()) f = std::filesystem::absolute(std::filesystem::path(dem_path).parent_path() / f).lexically_normal();
    files.push_back({prefix + ".file" + of, f.string(), file_hash(f)});
  }
}
}  // namespace

LoadedScene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  LoadedScene out;
  out.path = path;
  toml::table doc = parse_file(path);
  std::map<std::string, std::string> set_keys;
  for (const auto& o : overrides) apply_override(doc, o, set_keys);
  Validator scene_check(coupling::scene_schema(), doc, path.string(), set_keys);
  out.scene = scene_check.run();
  // Files the deposition models read, relative to the scene file (as granular.particles_file is to a DEM scene):
  // absolute in the resolved scene, so scene.resolved.toml and a resumed run find them from any directory.
  for (const auto& key : coupling::deposition_file_keys()) {
    const auto* v = out.scene.find(key);
    if (!v) continue;
    std::string name = std::get<std::string>(*v);
    if (name.empty()) continue;
    if (std::filesystem::path(name).is_relative()) {
      name = std::filesystem::absolute(path.parent_path() / name).lexically_normal().string();
      out.scene.set(key, name);
    }
    out.input_files.push_back({key, name, file_hash(name)});
    if (key == "deposition.scene") add_dem_scene_files(name, out.input_files);
  }
  // The fv3d lamp's irradiance raster likewise: its bytes set the heat input.
  if (const auto* v = out.scene.find("thermal.lamp.csv"); v && std::holds_alternative<std::string>(*v)) {
    std::string name = std::get<std::string>(*v);
    if (!name.empty()) {
      if (std::filesystem::path(name).is_relative()) {
        name = std::filesystem::absolute(path.parent_path() / name).lexically_normal().string();
        out.scene.set("thermal.lamp.csv", name);
      }
      out.input_files.push_back({"thermal.lamp.csv", name, file_hash(name)});
    }
  }

  const auto& mat_name = std::get<std::string>(*out.scene.find("scene.materials"));
  out.materials_path = std::filesystem::path(mat_name).is_absolute() ? std::filesystem::path(mat_name)
                                                                       : path.parent_path() / mat_name;
  const toml::table mdoc = parse_file(out.materials_path);
  const std::map<std::string, std::string> none;
  Validator mat_check(coupling::materials_schema(), mdoc, out.materials_path.string(), none);
  out.materials = mat_check.run();

  auto check_refs = [&](const Validator& v, const ParameterValues& values, const toml::table& d) {
    for (const auto& [key, group] : v.references()) {
      const auto& name = std::get<std::string>(*values.find(key));
      const auto names = group_names(out.materials, group);
      if (!names.count(name)) {
        const toml::node* n = toml::node_view<const toml::node>(d.at_path(key)).node();
        v.fail_at(n, key,
                  fmt::format("'{}' is not defined in {} (expected one of [{}.*]: {})", name,
                              out.materials_path.string(), group, fmt::join(names, ", ")));
      }
    }
  };
  check_refs(scene_check, out.scene, doc);
  check_refs(mat_check, out.materials, mdoc);

  // The resolved copy names the resolved materials file written beside it.
  coupling::ParameterValues resolved = out.scene;
  resolved.set("scene.materials", std::string("materials.resolved.toml"));
  std::ostringstream s1, s2;
  s1 << "# Resolved scene: every key with its value, as run. Written by sinter.\n" << to_toml(resolved) << "\n";
  s2 << "# Resolved materials, as run. Written by sinter.\n" << to_toml(out.materials) << "\n";
  out.resolved_scene_toml = s1.str();
  out.resolved_materials_toml = s2.str();
  // Hash what determines the computation: the values, not the file names.
  coupling::ParameterValues hashed = out.scene;
  hashed.set("scene.materials", std::string());
  std::ostringstream h;
  h << to_toml(hashed) << "\n" << to_toml(out.materials);
  // And the bytes of the files the deposition reads (a scene without them keeps the hash it had).
  for (const auto& f : out.input_files) h << "\n# " << f.key << " " << f.path << " " << f.hash;
  out.hash = fnv1a64(h.str());
  return out;
}

}  // namespace sinter::app
