#include "sinter/coupling/parameters.hpp"

#include <algorithm>
#include <stdexcept>

namespace sinter::coupling {

const char* type_name(ParameterType t) {
  switch (t) {
    case ParameterType::Boolean: return "boolean";
    case ParameterType::Integer: return "integer";
    case ParameterType::Number: return "number";
    case ParameterType::String: return "string";
    case ParameterType::Curve: return "curve";
    case ParameterType::RowList: return "rows";
    case ParameterType::NumberList: return "number list";
    case ParameterType::StringList: return "string list";
  }
  return "?";
}

ParameterSpec number(std::string key, std::optional<double> def, std::string unit, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::Number;
  if (def) s.default_value = *def;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

ParameterSpec integer(std::string key, std::optional<std::int64_t> def, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::Integer;
  if (def) s.default_value = *def;
  s.unit = "-";
  s.doc = std::move(doc);
  return s;
}

ParameterSpec text(std::string key, std::optional<std::string> def, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::String;
  if (def) s.default_value = *def;
  s.unit = "-";
  s.doc = std::move(doc);
  return s;
}

ParameterSpec boolean(std::string key, std::optional<bool> def, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::Boolean;
  if (def) s.default_value = *def;
  s.unit = "-";
  s.doc = std::move(doc);
  return s;
}

ParameterSpec curve(std::string key, std::optional<Table2> def, std::string unit, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::Curve;
  if (def) s.default_value = *def;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

std::vector<std::string> ParameterValues::children(const std::string& group) const {
  std::vector<std::string> out;
  const std::string prefix = group + ".";
  for (const auto& [key, value] : values_) {
    if (key.rfind(prefix, 0) != 0) continue;
    const std::string rest = key.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

ParameterSpec rows(std::string key, std::size_t columns, std::string unit, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::RowList;
  s.default_value = Rows{};
  s.columns = columns;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

ParameterSpec number_list(std::string key, std::optional<Numbers> def, std::string unit, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::NumberList;
  if (def) s.default_value = *def;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

ParameterSpec text_list(std::string key, std::optional<Texts> def, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::StringList;
  if (def) s.default_value = *def;
  s.unit = "-";
  s.doc = std::move(doc);
  return s;
}

const Value* ParameterValues::find(const std::string& full_key) const {
  auto it = values_.find(full_key);
  return it == values_.end() ? nullptr : &it->second;
}

ParameterView::ParameterView(const ParameterValues& values, std::string prefix)
    : values_(&values), prefix_(std::move(prefix)) {}

const Value& ParameterView::get(const std::string& key) const {
  const std::string full = prefix_.empty() ? key : prefix_ + "." + key;
  const Value* v = values_->find(full);
  if (!v) throw std::logic_error("parameter '" + full + "' was not declared in the schema");
  return *v;
}

bool ParameterView::has(const std::string& key) const {
  return values_->find(prefix_.empty() ? key : prefix_ + "." + key) != nullptr;
}

ParameterView ParameterView::sub(const std::string& key) const {
  return ParameterView(*values_, prefix_.empty() ? key : prefix_ + "." + key);
}

double ParameterView::number(const std::string& key) const {
  const Value& v = get(key);
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a number");
}

std::int64_t ParameterView::integer(const std::string& key) const {
  const Value& v = get(key);
  if (auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not an integer");
}

const std::string& ParameterView::text(const std::string& key) const {
  const Value& v = get(key);
  if (auto* s = std::get_if<std::string>(&v)) return *s;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a string");
}

bool ParameterView::boolean(const std::string& key) const {
  const Value& v = get(key);
  if (auto* b = std::get_if<bool>(&v)) return *b;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a boolean");
}

const Rows& ParameterView::rows(const std::string& key) const {
  const Value& v = get(key);
  if (auto* t = std::get_if<Rows>(&v)) return *t;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a list of rows");
}

const Numbers& ParameterView::number_list(const std::string& key) const {
  const Value& v = get(key);
  if (auto* t = std::get_if<Numbers>(&v)) return *t;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a list of numbers");
}

const Texts& ParameterView::text_list(const std::string& key) const {
  const Value& v = get(key);
  if (auto* t = std::get_if<Texts>(&v)) return *t;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a list of strings");
}

const Table2& ParameterView::curve(const std::string& key) const {
  const Value& v = get(key);
  if (auto* t = std::get_if<Table2>(&v)) return *t;
  throw std::logic_error("parameter '" + prefix_ + "." + key + "' is not a curve");
}

}  // namespace sinter::coupling
