#pragma once
// The one C entry point a plugin exports, and the macro that writes it:
//
//   WBC_PLUGIN("my_plugin", WBC_COMPONENT("MyFilter", my_ns::MyFilter, "What MyFilter is for"))
//
// The first argument of WBC_COMPONENT is the type name graphs use in <component type="...">.

#include <cstdint>

#include "wbc/abi.hpp"
#include "wbc/component.hpp"

extern "C" {
struct wbc_component_type {
  const char* name;
  const char* doc;
  wbc::Component* (*create)();
  void (*destroy)(wbc::Component*);
};

struct wbc_plugin_info {
  std::uint32_t abi_version;
  const char* compiler;
  const char* build_type;
  const char* plugin_name;
  std::uint32_t n_types;
  const wbc_component_type* types;
};

typedef const wbc_plugin_info* (*wbc_plugin_entry_fn)();
}

#define WBC_PLUGIN_ENTRY_SYMBOL "wbc_plugin_entry"

#define WBC_COMPONENT(NAME, T, DOC)                                  \
  wbc_component_type {                                               \
    NAME, DOC, []() -> wbc::Component* { return new T(); },            \
        [](wbc::Component* c) { delete c; }                          \
  }

#define WBC_PLUGIN(NAME, ...)                                                              \
  extern "C" __attribute__((visibility("default"))) const wbc_plugin_info* wbc_plugin_entry() { \
    static const wbc_component_type types[] = {__VA_ARGS__};                               \
    static const wbc_plugin_info info = {wbc::kAbiVersion, WBC_COMPILER_ID, WBC_BUILD_TYPE, \
                                         NAME, sizeof(types) / sizeof(types[0]), types};   \
    return &info;                                                                          \
  }
