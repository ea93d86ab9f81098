// Plugins (runtime/plugin_loader.h) through the trellis program, as a user loads them: the example plugin
// (examples/plugin) from TRELLIS_PLUGINS and from a graph's plugins: list, its block beside built-in ones in a run,
// in `trellis blocks` and in the compiler's messages; and every way a plugin can be unusable, each a clear error
// naming the file, with the exit status of an invalid graph (2).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "tests/support/shell_command.h"

namespace {

namespace fs = std::filesystem;
using trellis::testing::read_text;
using trellis::testing::run_shell;
using trellis::testing::ShellResult;

const std::string kExamplePlugin = TRELLIS_EXAMPLE_PLUGIN;
const std::string kExampleGraph = "examples/plugin/deadband.yaml";

// `trellis ARGUMENTS` with TRELLIS_PLUGINS set to `plugins` (unset when empty).
ShellResult trellis(const std::string& arguments, const std::string& plugins = "") {
  const std::string environment = plugins.empty() ? "env -u TRELLIS_PLUGINS " : "env TRELLIS_PLUGINS='" + plugins + "' ";
  return run_shell(environment + TRELLIS_CLI + " " + arguments);
}

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "trellis_plugin_test_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// The example graph with `plugins:` and the block type given, written into `dir`.
fs::path graph_with(const fs::path& dir, const std::string& plugins_line, const std::string& type = "example.deadband") {
  std::string text = read_text(kExampleGraph);
  const std::string from = "type: example.deadband";
  text.replace(text.find(from), from.size(), "type: " + type);
  const fs::path graph = dir / "graph.yaml";
  write_file(graph, plugins_line + "\n" + text);
  return graph;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Plugins, BlocksListsAndDocumentsAPluginsType) {
  const ShellResult list = trellis("blocks", kExamplePlugin);
  EXPECT_EQ(list.status, 0) << list.output;
  EXPECT_TRUE(contains(list.output, "example.deadband")) << list.output;
  EXPECT_TRUE(contains(list.output, "math.gain")) << list.output;
  const ShellResult doc = trellis("blocks example.deadband", kExamplePlugin);
  EXPECT_EQ(doc.status, 0) << doc.output;
  EXPECT_TRUE(contains(doc.output, "width")) << doc.output;
  EXPECT_FALSE(contains(trellis("blocks").output, "example.deadband"));
}

// The example graph: a unit sine at 0.25 Hz for 8 s (two periods) through the plugin's dead zone of half width 0.25
// and a built-in gain of 2. The output peaks at 1 - 0.25 and is nonzero while |sin| > 0.25: a fraction
// 1 - 2 asin(0.25) / pi of the time.
TEST(Plugins, RunsTheExampleGraphWithThePluginsBlockAmongBuiltInOnes) {
  TempDir out;
  const ShellResult r = trellis("run " + kExampleGraph + " -q --no-plots -o " + out.path().string(), kExamplePlugin);
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node metrics = YAML::LoadFile((out.path() / "metrics.json").string());
  EXPECT_EQ(metrics["status"].as<std::string>(), "completed");
  EXPECT_NEAR(metrics["peak"].as<double>(), 0.75, 1e-9);
  EXPECT_NEAR(metrics["trough"].as<double>(), -0.75, 1e-9);
  EXPECT_NEAR(metrics["scaled_peak"].as<double>(), 1.5, 1e-9);
  const double outside = 8.0 * (1.0 - 2.0 * std::asin(0.25) / std::numbers::pi);
  EXPECT_NEAR(metrics["outside_dead_zone_s"].as<double>(), outside, 0.05);  // 0.05 s: a few 0.01 s samples
}

TEST(Plugins, AGraphNamesItsPluginsRelativeToItsFile) {
  TempDir dir;
  fs::create_directory(dir.path() / "lib");
  fs::copy_file(kExamplePlugin, dir.path() / "lib" / "libdeadband.so");
  const fs::path graph = graph_with(dir.path(), "plugins: [lib/libdeadband.so]");
  const fs::path out = dir.path() / "out";
  const ShellResult r = trellis("run " + graph.string() + " -q --no-plots -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  // The resolved graph names the plugin by its absolute path, so that it runs again from the output folder.
  const YAML::Node resolved = YAML::LoadFile((out / "graph.yaml").string());
  ASSERT_TRUE(resolved["plugins"].IsSequence());
  EXPECT_EQ(resolved["plugins"][0].as<std::string>(), (dir.path() / "lib" / "libdeadband.so").string());
  EXPECT_EQ(trellis("check " + (out / "graph.yaml").string()).status, 0);
}

TEST(Plugins, AnUnknownTypeIsMatchedAgainstThePluginsTypesToo) {
  TempDir dir;
  const fs::path graph = graph_with(dir.path(), "", "example.deadbnd");
  const ShellResult r = trellis("check " + graph.string(), kExamplePlugin);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "unknown block type 'example.deadbnd' (did you mean: example.deadband")) << r.output;
}

TEST(Plugins, AMissingPluginInAGraphIsAnErrorAtItsLine) {
  TempDir dir;
  const fs::path graph = graph_with(dir.path(), "plugins: [missing/libnothing.so]");
  const ShellResult r = trellis("check " + graph.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, graph.string() + ":1:11: error: plugin '" +
                                     (dir.path() / "missing" / "libnothing.so").string() + "' does not exist"))
      << r.output;
}

TEST(Plugins, PluginsMustBeAList) {
  TempDir dir;
  const fs::path graph = graph_with(dir.path(), "plugins: libdeadband.so");
  const ShellResult r = trellis("check " + graph.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, ":1:10: error: 'plugins' must be a list of plugin files")) << r.output;
}

TEST(Plugins, AMissingPluginInTheEnvironmentStopsEveryCommand) {
  const ShellResult r = trellis("blocks", kExamplePlugin + ":/nonexistent/libnothing.so");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "TRELLIS_PLUGINS: plugin '/nonexistent/libnothing.so' does not exist")) << r.output;
}

TEST(Plugins, AFileThatIsNotASharedLibraryCannotBeLoaded) {
  const std::string graph = fs::absolute(kExampleGraph).string();
  const ShellResult r = trellis("blocks", graph);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "TRELLIS_PLUGINS: cannot load plugin '" + graph + "'")) << r.output;
}

TEST(Plugins, ALibraryWithoutTheEntryPointsIsNotAPlugin) {
  const ShellResult r = trellis("blocks", TRELLIS_NO_ENTRY_PLUGIN);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "is not a trellis plugin: it has no trellis_plugin_interface_version")) << r.output;
  EXPECT_TRUE(contains(r.output, TRELLIS_NO_ENTRY_PLUGIN)) << r.output;
}

TEST(Plugins, APluginForAnotherInterfaceIsRefused) {
  const ShellResult r = trellis("blocks", TRELLIS_OTHER_INTERFACE_PLUGIN);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "was built for plugin interface 2, this trellis has interface 1")) << r.output;
}

TEST(Plugins, ABuiltInTypesNameIsRefusedEvenFromAStaticRegistration) {
  const ShellResult r = trellis("blocks", TRELLIS_BUILTIN_DUPLICATE_PLUGIN);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "registers block type 'math.gain', which is built into trellis")) << r.output;
}

TEST(Plugins, AnotherPluginsTypeNameIsRefusedNamingThatPlugin) {
  const ShellResult r = trellis("blocks", kExamplePlugin + ":" + TRELLIS_PLUGIN_DUPLICATE_PLUGIN);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "registers block type 'example.deadband', which plugin '" +
                                     fs::weakly_canonical(kExamplePlugin).string() + "' registered already"))
      << r.output;
}

TEST(Plugins, APluginNamedTwiceIsLoadedOnce) {
  TempDir dir;
  const fs::path graph = graph_with(dir.path(), "plugins: [" + kExamplePlugin + "]");
  const ShellResult r = trellis("check " + graph.string(), kExamplePlugin);
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
