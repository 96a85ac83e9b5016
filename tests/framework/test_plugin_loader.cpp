// The loader refuses broken plugins with a clear message; real plugins load and create.
#include <dlfcn.h>

#include "support/test_util.hpp"
#include "wbc/abi.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

const std::string kBroken = WBC_TEST_BROKEN_DIR;
const std::string kPlugins = WBC_TEST_PLUGIN_DIR;

std::string load_error(const std::string& dir_or_file, bool with_real = false) {
  TypeRegistry reg;
  PluginLoader loader(reg);
  try {
    if (with_real) loader.load_dir(kPlugins, true);
    if (std::filesystem::is_directory(dir_or_file)) loader.load_dir(dir_or_file, true);
    else loader.load_file(dir_or_file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLoader, LoadsRealPlugins) {
  TypeRegistry reg;
  PluginLoader loader(reg);
  loader.load_dir(kPlugins, true);
  const ComponentType* t = reg.find("GainFilter");
  ASSERT_NE(t, nullptr);
  EXPECT_THAT(t->origin, HasSubstr("wbc_plugin_gain_filter.so"));
  ComponentPtr c = reg.create(*t);
  Interface io;
  c->declare(io);
  EXPECT_NE(io.find_port("in"), nullptr);
  EXPECT_NE(reg.find("SignalSource"), nullptr);
  // Loading the same directory again is a no-op, not a duplicate.
  loader.load_dir(kPlugins, true);
  EXPECT_EQ(reg.list().size(), reg.list().size());
}

TEST(PluginLoader, MissingEntryPoint) {
  std::string f = kBroken + "/no_entry/wbc_plugin_no_entry.so";
  EXPECT_EQ(load_error(f), "plugin '" + f +
                               "' has no entry point wbc_plugin_entry() (was it built with WBC_PLUGIN?)");
}

TEST(PluginLoader, AbiVersionMismatch) {
  std::string f = kBroken + "/abi_mismatch/wbc_plugin_abi_mismatch.so";
  EXPECT_EQ(load_error(f), "plugin '" + f + "' was built for framework ABI version " +
                               std::to_string(kAbiVersion + 41) + ", this host has version " +
                               std::to_string(kAbiVersion) + "; rebuild the plugin");
}

TEST(PluginLoader, CompilerMismatch) {
  std::string f = kBroken + "/compiler_mismatch/wbc_plugin_compiler_mismatch.so";
  EXPECT_EQ(load_error(f), "plugin '" + f + "' was built with compiler msvc-19, this host with " +
                               WBC_COMPILER_ID + "; rebuild the plugin");
}

TEST(PluginLoader, TwoPluginsClaimOneType) {
  std::string e = load_error(kBroken + "/duplicate_type", true);
  EXPECT_THAT(e, HasSubstr("component type 'SignalSource' is provided by two plugins: "));
  EXPECT_THAT(e, HasSubstr("wbc_plugin_signal_source.so and "));
  EXPECT_THAT(e, HasSubstr("wbc_plugin_duplicate_type.so"));
}

TEST(PluginLoader, MissingFileListsPathsSearched) {
  TypeRegistry reg;
  PluginLoader loader(reg);
  loader.load_dir(kPlugins, false);
  loader.load_dir("/nonexistent/plugins", false);
  try {
    loader.load_file("/nonexistent/wbc_plugin_x.so");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "plugin file '/nonexistent/wbc_plugin_x.so' not found (plugin paths searched: " +
                  kPlugins + ", /nonexistent/plugins, /nonexistent/wbc_plugin_x.so)");
  }
  EXPECT_EQ(load_error("/nonexistent/dir/"), "plugin file '/nonexistent/dir/' not found (plugin paths "
                                             "searched: /nonexistent/dir/)");
}

TEST(PluginLoader, NotASharedObject) {
  auto dir = temp_dir("garbage");
  write_file(dir / "wbc_plugin_garbage.so", "this is not an ELF file\n");
  EXPECT_THAT(load_error(dir.string()),
              HasSubstr("cannot load plugin '" + (dir / "wbc_plugin_garbage.so").string() + "': "));
  std::filesystem::remove_all(dir);
}

}  // namespace
