#pragma once
// A scene key's choices as one table: each name with what it selects. The schema's one_of list and the
// reading of the value come from the same table, so a choice cannot be accepted by one and fall through the
// other: an unknown name is an error naming the key and the choices, never a default.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace sinter::coupling {

template <class T>
class Choices {
public:
  struct Entry {
    const char* name;
    T value;
  };
  Choices(std::initializer_list<Entry> entries) : entries_(entries) {}

  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (const auto& e : entries_) v.emplace_back(e.name);
    return v;
  }
  // The value `name` selects; `key` names the scene key for the error.
  const T& at(const std::string& key, const std::string& name) const {
    for (const auto& e : entries_)
      if (name == e.name) return e.value;
    std::string list;
    for (const auto& e : entries_) list += (list.empty() ? "" : ", ") + std::string(e.name);
    throw std::invalid_argument(key + ": unknown choice '" + name + "', expected one of " + list);
  }

private:
  std::vector<Entry> entries_;
};

}  // namespace sinter::coupling
