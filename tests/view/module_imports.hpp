#pragma once
// The modules a page's script imports, as a browser finds them: each `from "./name.js"` names the file /name.js
// beside it. Relative imports only: the page loads nothing from elsewhere.
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace arm::test {

inline std::vector<std::string> moduleImports(const std::string& script) {
  static const std::regex import_from(R"re((?:^|\n)\s*import\s[^;]*?from\s+"\./([^"]+)")re");
  std::vector<std::string> paths;
  for (auto it = std::sregex_iterator(script.begin(), script.end(), import_from); it != std::sregex_iterator(); ++it) {
    paths.push_back("/" + (*it)[1].str());
  }
  return paths;
}

// Every module the page loads, from /main.js on: fetch(path) gives a module's text, and checks how it came.
template <class Fetch>
std::set<std::string> modulesFromMain(Fetch&& fetch) {
  std::set<std::string> reached{"/main.js"};
  std::vector<std::string> pending{"/main.js"};
  while (!pending.empty()) {
    const std::string path = pending.back();
    pending.pop_back();
    for (const std::string& imported : moduleImports(fetch(path))) {
      if (reached.insert(imported).second) pending.push_back(imported);
    }
  }
  return reached;
}

}  // namespace arm::test
