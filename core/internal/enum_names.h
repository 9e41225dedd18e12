#ifndef LRFCAL_CORE_INTERNAL_ENUM_NAMES_H_
#define LRFCAL_CORE_INTERNAL_ENUM_NAMES_H_

#include <cstddef>
#include <string>

namespace lrfcal {
namespace internal {

// One table per enum of the values users name (on the command line, in a
// network config, in a report): each value and its name, in the order the
// names are listed in messages. The name of a value, the value of a name and
// the list an error shows all come from it, so they cannot disagree.
template <typename E>
struct NamedValue {
  E value;
  const char* name;
};

// The name of 'value' in 'table'; "?" for a value the table lacks.
template <typename E, size_t N>
const char* NameIn(const NamedValue<E> (&table)[N], E value) {
  for (const NamedValue<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// The value named 'text' in 'table' into '*value'; false, '*value'
// untouched, for a name the table lacks.
template <typename E, size_t N>
bool ValueIn(const NamedValue<E> (&table)[N], const std::string& text,
             E* value) {
  for (const NamedValue<E>& entry : table) {
    if (text == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// The table's names as a message lists them: "a, b, c".
template <typename E, size_t N>
std::string NamesIn(const NamedValue<E> (&table)[N]) {
  std::string names;
  for (const NamedValue<E>& entry : table) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_ENUM_NAMES_H_
