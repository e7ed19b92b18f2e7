#include "app/scenario/scenario_loader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "app/scenario/toml_depth_guard.hpp"
#include "engine/param_schema.hpp"
#include "render/data_dir.hpp"

namespace magchain {

namespace {

std::string join_lines(const std::vector<std::string>& m) {
  std::string s;
  for (std::size_t i = 0; i < m.size(); ++i) s += (i ? "\n" : "") + m[i];
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Every key spec: the physics table, then the [render] table.
std::vector<const ParamSpec*> all_specs() {
  std::vector<const ParamSpec*> v;
  for (const auto& s : param_schema()) v.push_back(&s);
  for (const auto& k : render_schema()) v.push_back(&k.spec);
  return v;
}

const ParamSpec* find_any(std::string_view key) {
  if (const ParamSpec* s = find_param(key)) return s;
  if (const RenderKey* k = find_render_key(key)) return &k->spec;
  return nullptr;
}

std::string suggestion(const std::string& key) {
  const ParamSpec* best = nullptr;
  std::size_t best_d = 4;
  for (const ParamSpec* s : all_specs()) {
    const std::size_t d = edit_distance(key, s->key);
    if (d < best_d) {
      best_d = d;
      best = s;
    }
  }
  return best ? " (did you mean '" + best->key + "'?)" : "";
}

bool is_table_prefix(const std::string& path) {
  for (const ParamSpec* s : all_specs())
    if (s->key.size() > path.size() && s->key.compare(0, path.size(), path) == 0 &&
        s->key[path.size()] == '.')
      return true;
  return false;
}

// out = the value of a TOML value node, as a T, when there is one (the node is of that type).
template <class T, class Value>
bool take(const Value* v, ParamValue& out) {
  if (!v) return false;
  out = static_cast<T>(v->get());
  return true;
}

// Converts a TOML node to the value kind a key expects; "" on success.
std::string convert(const toml::node& node, ParamKind kind, ParamValue& out) {
  switch (kind) {
    case ParamKind::Bool:
      return take<bool>(node.as_boolean(), out) ? "" : "expected a boolean (true or false)";
    case ParamKind::Int:
      return take<std::int64_t>(node.as_integer(), out) ? "" : "expected an integer";
    case ParamKind::Real:
      return take<double>(node.as_floating_point(), out) || take<double>(node.as_integer(), out)
                 ? ""
                 : "expected a number";
    case ParamKind::String:
      return take<std::string>(node.as_string(), out) ? "" : "expected a string";
    case ParamKind::Vec3List: {
      const auto* arr = node.as_array();
      if (!arr) return "expected a list of [x, y, z]";
      Vec3s list;
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const auto* p = (*arr)[i].as_array();
        if (!p || p->size() != 3) return "entry " + std::to_string(i) + " is not [x, y, z]";
        Vec3 v;
        for (std::size_t k = 0; k < 3; ++k) {
          const auto& c = (*p)[k];
          if (auto f = c.as_floating_point())
            v[static_cast<Eigen::Index>(k)] = f->get();
          else if (auto n = c.as_integer())
            v[static_cast<Eigen::Index>(k)] = static_cast<double>(n->get());
          else
            return "entry " + std::to_string(i) + " has a non-number coordinate";
        }
        list.push_back(v);
      }
      out = list;
      return "";
    }
  }
  return "unsupported kind";
}

// A value in the form the document holds it (the inverse of convert).
std::unique_ptr<toml::node> to_toml(const ParamValue& value) {
  struct Visit {
    std::unique_ptr<toml::node> operator()(bool v) const {
      return std::make_unique<toml::value<bool>>(v);
    }
    std::unique_ptr<toml::node> operator()(std::int64_t v) const {
      return std::make_unique<toml::value<std::int64_t>>(v);
    }
    std::unique_ptr<toml::node> operator()(double v) const {
      return std::make_unique<toml::value<double>>(v);
    }
    std::unique_ptr<toml::node> operator()(const std::string& v) const {
      return std::make_unique<toml::value<std::string>>(v);
    }
    std::unique_ptr<toml::node> operator()(const Vec3s& list) const {
      auto arr = std::make_unique<toml::array>();
      for (const Vec3& p : list) arr->push_back(toml::array{p.x(), p.y(), p.z()});
      return arr;
    }
  };
  return std::visit(Visit{}, value);
}

class Loader {
 public:
  explicit Loader(std::string source) : source_(std::move(source)) {}

  std::string where(const toml::node& node, const std::string& key) const {
    if (overridden_.count(key)) return "--set " + key;
    const auto& b = node.source().begin;
    std::ostringstream os;
    os << source_ << ":" << b.line << ":" << b.column << ": " << key;
    return os.str();
  }
  std::string where(const std::string& key) const {
    if (const toml::node* n = find(key)) return where(*n, key);
    return source_ + ": " + key;
  }

  const toml::node* find(const std::string& key) const {
    auto view = root_.at_path(key);
    return view.node();
  }

  void apply_override(const std::string& kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      errors_.push_back("--set " + kv + ": expected key=value");
      return;
    }
    const std::string key = override_key(kv);
    std::string value = kv.substr(eq + 1);
    const ParamSpec* spec = find_any(key);
    if (!spec) {
      errors_.push_back("--set " + key + ": unknown key" + suggestion(key));
      return;
    }
    toml::table snippet;
    try {
      const std::string doc = "v = " + value;
      if (!toml_depth_problem(doc, "--set").empty()) {
        errors_.push_back("--set " + key + ": " + toml_depth_problem(value, "the value"));
        return;
      }
      snippet = toml::parse(std::string_view(doc), std::string_view("--set"));
    } catch (const toml::parse_error&) {
      snippet = toml::table{{"v", value}};  // bare words are strings: --set fluid.model=stokes
    }
    // Checked here as well as after all overrides, since a later override of the same
    // key (the run options' render.* keys come after the user's --set) would hide it.
    ParamValue checked;
    std::string why = convert(*snippet["v"].node(), spec->kind, checked);
    if (why.empty()) why = check_value(*spec, checked);
    if (!why.empty()) {
      errors_.push_back("--set " + key + ": " + why);
      return;
    }
    if (!set_leaf(key, *snippet["v"].node())) return;
    overridden_.insert(key);
    // An override of one key of an exclusive group replaces the others.
    for (const auto& g : exclusive_groups())
      if (std::find(g.keys.begin(), g.keys.end(), key) != g.keys.end())
        for (const auto& other : g.keys)
          if (other != key && !overridden_.count(other)) erase(other);
  }

  // Sets the leaf `key` of the document, creating the tables on its path; false (and
  // an error) when a part of the path is a value, not a table.
  bool set_leaf(const std::string& key, const toml::node& value) {
    toml::table* t = &root_;
    std::string rest = key;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      const std::string part = rest.substr(0, dot);
      rest = rest.substr(dot + 1);
      auto* sub = (*t)[part].as_table();
      if (!sub && (*t)[part].node()) {
        const std::string path = key.substr(0, key.size() - rest.size() - 1);
        errors_.push_back(where(*(*t)[part].node(), path) + ": expected a table of keys");
        return false;
      }
      if (!sub) {
        t->insert_or_assign(part, toml::table{});
        sub = (*t)[part].as_table();
      }
      t = sub;
    }
    t->insert_or_assign(rest, value);
    return true;
  }

  // Writes `key = value` into the document and records it among the defaulted keys.
  void pin(Scenario& sc, const std::string& key, const ParamValue& value) {
    set_leaf(key, *to_toml(value));
    sc.defaulted.push_back(key + " = " + format_value(value));
  }

  // Writes every key the scenario did not give into the document, with the value it
  // took (the default of this build), so that the effective text pins the whole
  // parameter set: a stream or checkpoint resumed by a later build whose defaults
  // differ runs on as it started. The keys of the exclusive groups are left as given
  // (each group is required, so one of its keys is always there), and so are the
  // units.* keys of a scenario without them: giving any of them asks for the outputs in
  // SI units.
  void complete(Scenario& sc) {
    std::set<std::string> skip;
    for (const auto& g : exclusive_groups()) skip.insert(g.keys.begin(), g.keys.end());
    for (const auto& s : param_schema()) {
      if (given_.count(s.key) || skip.count(s.key)) continue;
      if (s.key.rfind("units.", 0) == 0 && !sc.params.units.given) continue;
      pin(sc, s.key, s.get(sc.params));
    }
    for (const auto& k : render_schema())
      if (!given_.count(k.spec.key)) pin(sc, k.spec.key, k.get(sc.render));
  }

  // Keys whose value 0 stands for a default derived from other keys take that value, so
  // that the effective text pins the number (a later build may derive it otherwise).
  void resolve_derived(Scenario& sc) {
    auto& cut = sc.params.lubrication.sph_cutoff;
    if (cut > 0) return;
    cut = effective_sph_cutoff(sc.params);
    if (given_.count("lubrication.sph_cutoff"))
      set_leaf("lubrication.sph_cutoff", toml::value<double>(cut));
  }

  // The text is walked twice (as written, then with the overrides): a message of the
  // first walk that the second repeats is kept once, where it first came.
  void drop_repeated_errors() {
    std::set<std::string> seen;
    std::vector<std::string> kept;
    for (auto& e : errors_)
      if (seen.insert(e).second) kept.push_back(std::move(e));
    errors_ = std::move(kept);
  }

  void erase(const std::string& key) {
    const auto dot = key.rfind('.');
    toml::table* t = &root_;
    if (dot != std::string::npos) t = root_.at_path(key.substr(0, dot)).as_table();
    if (t) t->erase(dot == std::string::npos ? key : key.substr(dot + 1));
  }

  void walk(const toml::table& table, const std::string& prefix, Scenario& sc) {
    for (auto&& [k, node] : table) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (k.str().find('.') != std::string_view::npos) {
        // "fluid.viscosity" = 1 is one key with a dot in TOML, not a nested key.
        errors_.push_back(where(node, key) + ": unknown key (a quoted key may not contain '.')");
        continue;
      }
      present_.insert(key);
      const ParamSpec* spec = find_param(key);
      const RenderKey* rkey = spec ? nullptr : find_render_key(key);
      if (rkey) spec = &rkey->spec;
      if (spec) {
        ParamValue value;
        std::string why = convert(node, spec->kind, value);
        if (why.empty()) why = check_value(*spec, value);
        if (!why.empty()) {
          errors_.push_back(where(node, key) + ": " + why);
          continue;
        }
        if (rkey)
          rkey->set(sc.render, value);
        else
          spec->set(sc.params, value);
        given_.insert(key);
      } else if (node.is_table() && is_table_prefix(key)) {
        walk(*node.as_table(), key, sc);
      } else if (is_table_prefix(key)) {
        errors_.push_back(where(node, key) + ": expected a table of keys");
      } else {
        errors_.push_back(where(node, key) + ": unknown key" + suggestion(key));
      }
    }
  }

  Scenario run(std::string_view text, const std::vector<std::string>& overrides) {
    if (std::string why = toml_depth_problem(text, source_); !why.empty())
      throw ScenarioError({why});
    try {
      root_ = toml::parse(text, std::string_view(source_));
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      std::ostringstream os;
      os << source_ << ":" << b.line << ":" << b.column
         << ": TOML syntax error: " << e.description();
      throw ScenarioError({os.str()});
    }
    // Every value of the text is checked as it stands there, before the overrides
    // replace some: a bad value in the file is refused (naming its line) even when an
    // option or --set gives the key another value.
    {
      Scenario as_written;
      walk(root_, "", as_written);
      present_.clear();
      given_.clear();
    }
    for (const auto& kv : overrides) apply_override(kv);
    Scenario sc;
    sc.source = source_;
    walk(root_, "", sc);
    drop_repeated_errors();
    for (const auto& g : exclusive_groups()) {
      std::vector<std::string> present;
      for (const auto& k : g.keys)
        if (present_.count(k)) present.push_back(k);
      if (present.size() > 1)
        errors_.push_back(where(present[1]) + ": give only one of " + present[0] + " and " +
                          present[1]);
      if (present.empty() && g.required)
        errors_.push_back(source_ + ": give one of " + g.keys[0] + " or " + g.keys[1]);
    }
    if (errors_.empty()) {
      for (const auto& e : validate(sc.params)) errors_.push_back(where(e.key) + ": " + e.message);
      for (const auto& e : validate(sc.render)) errors_.push_back(where(e.key) + ": " + e.message);
    }
    if (!errors_.empty()) throw ScenarioError(errors_);
    resolve_derived(sc);
    complete(sc);
    std::ostringstream os;
    os << root_;
    sc.effective = os.str();
    return sc;
  }

 private:
  std::string source_;
  toml::table root_;
  std::set<std::string> overridden_, given_, present_;
  std::vector<std::string> errors_;
};

}  // namespace

ScenarioError::ScenarioError(std::vector<std::string> messages)
    : std::runtime_error(join_lines(messages)), messages_(std::move(messages)) {}

std::string resolve_scenario_path(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(name)) return name;
  // The scenario library: share/magchain/scenarios beside the executable's folder
  // (render/data_dir.hpp), installed with the program.
  const std::string library = data_path("scenarios");
  if (name.find('/') == std::string::npos) {
    for (const std::string& candidate : {library + "/" + name, library + "/" + name + ".toml"})
      if (fs::is_regular_file(candidate)) return candidate;
  }
  throw ScenarioError({name + ": no such scenario file (nor in " + library + ")"});
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in)
    throw ScenarioError({path + ": cannot open the scenario file"});
  std::stringstream ss;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxScenarioBytes)
    throw ScenarioError({path + ": " + std::to_string(bytes) +
                         " bytes, more than a scenario may have (" +
                         std::to_string(kMaxScenarioBytes) + ")"});
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path, overrides);
}

Scenario parse_scenario(std::string_view text, std::string_view source,
                        const std::vector<std::string>& overrides) {
  return Loader(std::string(source)).run(text, overrides);
}

Scenario default_scenario(const std::vector<std::string>& overrides) {
  // The defaults, plus a field and run length so the set is complete.
  return parse_scenario("[field]\nomega_ratio = 1.0\n[time]\nrotations = 1.0\n", "(defaults)",
                        overrides);
}

std::string override_key(const std::string& kv) {
  std::string key = kv.substr(0, kv.find('='));
  key.erase(key.find_last_not_of(" \t") + 1);
  key.erase(0, key.find_first_not_of(" \t"));
  return key;
}

std::string param_error_message(const std::string& source,
                                const std::vector<std::string>& overrides,
                                const ParamException& e) {
  for (const auto& kv : overrides)
    if (override_key(kv) == e.key()) return "--set " + std::string(e.what());
  return source + ": " + e.what();
}

}  // namespace magchain
