#include "loader/plugin_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "wbc/error.hpp"
#include "wbc/plugin.hpp"

namespace fs = std::filesystem;

namespace wbc {

void TypeRegistry::add(ComponentType type) {
  if (const ComponentType* other = find(type.name))
    throw ConfigError("component type '" + type.name + "' is provided by two plugins: " +
                      other->origin + " and " + type.origin);
  types_.push_back(std::move(type));
}

const ComponentType* TypeRegistry::find(const std::string& name) const {
  for (const auto& t : types_)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<const ComponentType*> TypeRegistry::list() const {
  std::vector<const ComponentType*> out;
  for (const auto& t : types_) out.push_back(&t);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->name < b->name; });
  return out;
}

ComponentPtr TypeRegistry::create(const ComponentType& type) const {
  Component* c = type.create();
  if (!c) throw RunError("component type '" + type.name + "' factory returned null");
  return ComponentPtr(c, type.destroy);
}

std::string PluginLoader::default_dir() {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "lib";
  buf[n] = 0;
  return (fs::path(buf).parent_path().parent_path() / "lib").lexically_normal().string();
}

std::string PluginLoader::searched_text() const {
  std::string s;
  for (const auto& p : searched_) s += (s.empty() ? "" : ", ") + p;
  return s.empty() ? "(none)" : s;
}

void PluginLoader::load_dir(const std::string& dir, bool required) {
  searched_.push_back(dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (required) throw ConfigError("plugin directory '" + dir + "' does not exist");
    return;
  }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string name = e.path().filename().string();
    if (name.rfind(kFilePrefix, 0) == 0 && e.path().extension() == ".so") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_file(f);
}

void PluginLoader::load_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    searched_.push_back(path);
    throw ConfigError("plugin file '" + path + "' not found (plugin paths searched: " +
                      searched_text() + ")");
  }
  std::string canon = fs::canonical(path, ec).string();
  if (std::find(loaded_.begin(), loaded_.end(), canon) != loaded_.end()) return;
  void* handle = dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) throw ConfigError("cannot load plugin '" + path + "': " + dlerror());
  auto entry = reinterpret_cast<wbc_plugin_entry_fn>(dlsym(handle, WBC_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    dlclose(handle);
    throw ConfigError("plugin '" + path + "' has no entry point " WBC_PLUGIN_ENTRY_SYMBOL
                      "() (was it built with WBC_PLUGIN?)");
  }
  const wbc_plugin_info* info = entry();
  if (!info) throw ConfigError("plugin '" + path + "': entry point returned null");
  if (info->abi_version != kAbiVersion)
    throw ConfigError("plugin '" + path + "' was built for framework ABI version " +
                      std::to_string(info->abi_version) + ", this host has version " +
                      std::to_string(kAbiVersion) + "; rebuild the plugin");
  if (std::string(info->compiler) != WBC_COMPILER_ID)
    throw ConfigError("plugin '" + path + "' was built with compiler " + info->compiler +
                      ", this host with " WBC_COMPILER_ID "; rebuild the plugin");
  // A build-type difference (Debug plugin in a Release host) is ABI-compatible with libstdc++,
  // so it is allowed; --list shows each plugin's build type.
  loaded_.push_back(canon);
  for (std::uint32_t i = 0; i < info->n_types; ++i) {
    const wbc_component_type& t = info->types[i];
    if (!t.name || !t.create || !t.destroy)
      throw ConfigError("plugin '" + path + "': component type #" + std::to_string(i) +
                        " is incomplete");
    registry_.add({t.name, t.doc ? t.doc : "", t.create, t.destroy,
                   canon, info->build_type ? info->build_type : "?"});
  }
}

}  // namespace wbc
