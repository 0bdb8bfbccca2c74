#pragma once
// A fresh directory for one test's logs and files.
#include <string>

namespace arm::test {

std::string testDirectory(const std::string& name);

}  // namespace arm::test
