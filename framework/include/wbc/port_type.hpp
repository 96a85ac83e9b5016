#pragma once
// Type-erased description of a port's value type, so the framework can wire, delay and log ports
// it knows nothing about. Port types are identified by name (stable across plugins), not typeid.

#include <string>
#include <vector>

namespace wbc {

struct PortType {
  const char* name;
  void* (*create)();                        // a default-constructed value
  void (*destroy)(void*);
  void (*copy)(void* dst, const void* src);  // must not allocate once dst has src's shape
  // Logging (optional, may be null): column names for a value of this shape, and its columns.
  void (*columns)(const void* value, std::vector<std::string>& names);
  void (*write)(const void* value, double* out);
};

// Specialise for each port type, normally through WBC_PORT_TYPE. A type that can be logged also
// defines   static void columns(const T&, std::vector<std::string>&);
//           static void write(const T&, double* out);
template <class T>
struct PortTraits;

namespace detail {
template <class T>
concept Loggable = requires(const T& v, std::vector<std::string>& n, double* o) {
  PortTraits<T>::columns(v, n);
  PortTraits<T>::write(v, o);
};
}  // namespace detail

template <class T>
const PortType* port_type() {
  static const PortType type = [] {
    PortType t{};
    t.name = PortTraits<T>::name;
    t.create = []() -> void* { return new T(); };
    t.destroy = [](void* p) { delete static_cast<T*>(p); };
    t.copy = [](void* d, const void* s) { *static_cast<T*>(d) = *static_cast<const T*>(s); };
    if constexpr (detail::Loggable<T>) {
      t.columns = [](const void* v, std::vector<std::string>& n) {
        PortTraits<T>::columns(*static_cast<const T*>(v), n);
      };
      t.write = [](const void* v, double* o) { PortTraits<T>::write(*static_cast<const T*>(v), o); };
    }
    return t;
  }();
  return &type;
}

}  // namespace wbc

// Declares T as a port type named NAME; put it next to T, at global scope.
#define WBC_PORT_TYPE_NAME(T, NAME)                 \
  template <>                                       \
  struct wbc::PortTraits<T> {                       \
    static constexpr const char* name = NAME;       \
  }
