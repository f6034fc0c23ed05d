cmake_minimum_required(VERSION 3.25)
project(swarmpilot VERSION 0.1.0 LANGUAGES CXX)

option(SWARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWARM_WERROR "Treat compiler warnings as errors" OFF)
option(SWARM_BUILD_TESTS "Build the tests and benchmarks (needs tests/packages.txt: GTest, Google Benchmark, fuzzylite, ...)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Determinism (ARCHITECTURE.md section 2): no fused multiply-add contraction, never -ffast-math.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)
if(SWARM_WERROR)
  add_compile_options(-Werror)
endif()
if(SWARM_SANITIZE)
  # Without UBSan's vptr check: to validate an object's vtable it opens a pipe, so in a server
  # that has run out of descriptors (what the accept-loop test makes happen) every check that
  # misses its small cache reports a false "invalid vptr" and aborts. AddressSanitizer still
  # catches the use-after-free that the check would otherwise find.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# Debian's ccache when it is installed (tests/packages.txt brings it; `make run` works without it):
# a fresh clone, or the setup check's copy of the tree, reuses what an earlier build of the same
# sources compiled. Paths are hashed relative to the source tree so that clones in different
# folders share entries; the cache stays outside every tree (ccache's default, ~/.cache/ccache).
option(SWARM_CCACHE "Compile through ccache when it is installed" ON)
find_program(CCACHE_PROGRAM ccache)
if(SWARM_CCACHE AND CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=true ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Boost 1.81 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(sim)
add_subdirectory(proto)
add_subdirectory(db)
add_subdirectory(server)

if(SWARM_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  find_package(benchmark CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
