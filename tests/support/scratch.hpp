#pragma once
// Where tests put the files they make: one folder per test process, under the temporary
// directory, removed with everything in it when the process exits, also after failed tests
// (a crash or SIGKILL of the test process itself leaves it). Servers that a test starts write
// their databases here too, so nothing a test makes outlives it.
#include <filesystem>
#include <string>

namespace testing_support {

// This process's scratch folder, /tmp/swarmpilot-test-XXXXXX, made on first use.
const std::filesystem::path& scratch_dir();

// A path inside it that no other call returns: "<tag>-<n><suffix>". Nothing is created there.
std::filesystem::path scratch_path(const std::string& tag, const std::string& suffix = "");

}  // namespace testing_support
