// What arm-view serves: the page at /, and each ES module of its script as text/javascript (a browser refuses a
// module of another type, as the server sends nosniff). A path that is not compiled in is refused.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "asset.hpp"
#include "embedded_assets.hpp"
#include "module_imports.hpp"

namespace arm::view {
namespace {

constexpr std::string_view kJavaScript = "text/javascript; charset=utf-8";

const Asset* served(std::string_view path) { return findAsset(embeddedAssets(), path); }

bool isModule(const Asset& asset) { return asset.path.ends_with(".js"); }

TEST(ViewAssets, ThePageIsAtTheRootAndStartsItsScriptAsAModule) {
  const Asset* page = served("/");
  ASSERT_NE(page, nullptr);
  EXPECT_EQ(page->content_type, "text/html; charset=utf-8");
  EXPECT_NE(page->body.find(R"(<script type="module" src="main.js"></script>)"), std::string_view::npos);
  const Asset* styles = served("/view.css");
  ASSERT_NE(styles, nullptr);
  EXPECT_EQ(styles->content_type, "text/css; charset=utf-8");
}

TEST(ViewAssets, EachModuleIsServedAsJavaScript) {
  for (const char* name : {"/main.js", "/socket.js", "/requests.js", "/input.js", "/panel.js", "/canvas.js",
                           "/charts.js", "/history.js", "/stale.js", "/format.js", "/dom.js"}) {
    const Asset* module = served(name);
    ASSERT_NE(module, nullptr) << name << " is not served";
    EXPECT_EQ(module->content_type, kJavaScript) << name;
    EXPECT_FALSE(module->body.empty()) << name;
  }
  for (const Asset& asset : embeddedAssets()) {
    if (isModule(asset)) {
      EXPECT_EQ(asset.content_type, kJavaScript) << asset.path;
    }
  }
}

// From main.js, as the browser loads them: every import is served, and every module served is imported.
TEST(ViewAssets, EveryImportIsServedAndEveryModuleIsImported) {
  const std::set<std::string> reached = test::modulesFromMain([](const std::string& path) {
    const Asset* module = served(path);
    EXPECT_NE(module, nullptr) << path << " is imported but not served";
    if (module == nullptr) return std::string();
    EXPECT_EQ(module->content_type, kJavaScript) << path;
    return std::string(module->body);
  });
  std::set<std::string> modules;
  for (const Asset& asset : embeddedAssets()) {
    if (isModule(asset)) modules.emplace(asset.path);
  }
  EXPECT_EQ(reached, modules);
  EXPECT_GE(modules.size(), 6U);  // main, socket, panel, canvas, charts, input at least
}

// The modules share nothing but what main.js passes them: only main.js touches the page's global object.
TEST(ViewAssets, OnlyMainPutsAnythingOnTheGlobalObject) {
  for (const Asset& asset : embeddedAssets()) {
    if (!isModule(asset) || asset.path == "/main.js") continue;
    EXPECT_EQ(asset.body.find("window."), std::string_view::npos) << asset.path;
    EXPECT_EQ(asset.body.find("globalThis"), std::string_view::npos) << asset.path;
  }
}

TEST(ViewAssets, APathThatIsNotCompiledInIsRefused) {
  for (const char* path : {"/view.js", "/no-such-module.js", "/main.js/", "/assets/main.js", "main.js", "/MAIN.JS",
                           "/./main.js", "/../main.js", "/index.html", "", "/main"}) {
    EXPECT_EQ(served(path), nullptr) << path;
  }
}

}  // namespace
}  // namespace arm::view
