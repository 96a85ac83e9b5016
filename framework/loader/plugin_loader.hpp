#pragma once
// Finds and dlopen()s plugin files (wbc_plugin_*.so), checks their ABI stamp and collects their
// component types into a TypeRegistry. Plugins stay loaded for the life of the process.

#include <memory>
#include <string>
#include <vector>

#include "wbc/component.hpp"

namespace wbc {

struct ComponentType {
  std::string name;
  std::string doc;
  Component* (*create)() = nullptr;
  void (*destroy)(Component*) = nullptr;
  std::string origin;  // the plugin file, or "<builtin>"
  std::string build_type;
};

using ComponentPtr = std::unique_ptr<Component, void (*)(Component*)>;

class TypeRegistry {
 public:
  // Throws ConfigError when another origin already provides the name.
  void add(ComponentType type);
  const ComponentType* find(const std::string& name) const;
  std::vector<const ComponentType*> list() const;  // sorted by name
  ComponentPtr create(const ComponentType& type) const;

 private:
  std::vector<ComponentType> types_;
};

class PluginLoader {
 public:
  explicit PluginLoader(TypeRegistry& registry) : registry_(registry) {}

  // Loads every wbc_plugin_*.so in dir (sorted by name). A missing dir is an error when
  // `required`, else it is just recorded as searched.
  void load_dir(const std::string& dir, bool required);
  // Loads one plugin file; throws ConfigError when missing, not a plugin, or mismatched.
  void load_file(const std::string& path);
  const std::vector<std::string>& searched() const { return searched_; }
  std::string searched_text() const;  // "a, b, c"

  // The default plugin directory: <directory of the running executable>/../lib.
  static std::string default_dir();
  static constexpr const char* kFilePrefix = "wbc_plugin_";

 private:
  TypeRegistry& registry_;
  std::vector<std::string> searched_;
  std::vector<std::string> loaded_;  // canonical paths
};

}  // namespace wbc
