#pragma once
// The id of the build that this executable is, stored with every recorded session and printed
// by `swarmpilot --version`: "VERSION-COMMIT-BUILD_TYPE", with "-dirty" after the commit when the
// work tree had changes (tracked or untracked) at build time, and "unknown" for the commit
// outside a git checkout unless SWARM_BUILD_REVISION was set. A replay is bit-exact only on the
// same build, so this is taken at every build (server/build_id.cmake), never at configure time.
#include <string_view>

namespace server {

std::string_view build_id();

}  // namespace server
