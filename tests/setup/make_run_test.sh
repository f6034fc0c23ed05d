#!/usr/bin/env bash
# The newcomer's first command, checked on every test run: `make run` in a copy of this tree, with
# every test-only package out of sight, must install nothing from tests/packages.txt, build the
# swarmpilot executable alone and serve the console. Then the build id must follow a commit and
# an edit without a new configure step.
#
# Out of sight means: find_package() of GTest, GMock and benchmark is disabled (a REQUIRED one
# fails the configure), pkg-config sees no package at all (fuzzylite), and the PATH has no clang,
# chromium or llvm tool. Usage: make_run_test.sh SOURCE_DIR
set -euo pipefail
set -m # background jobs get a process group of their own, so the server can be stopped whole

src=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
scratch=$(mktemp -d /tmp/swarmpilot-setup-XXXXXX)
tree=$scratch/tree
make_pid=
cleanup() {
  if [ -n "$make_pid" ]; then
    kill -INT -- "-$make_pid" 2>/dev/null || true
    wait "$make_pid" 2>/dev/null || true
  fi
  rm -rf "$scratch"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [ -f "$scratch/make-run.log" ] && tail -n 40 "$scratch/make-run.log" >&2
  exit 1
}
step() { echo "== $*"; }

step "copying the tree (tracked and untracked, not ignored) into a fresh git repository"
mkdir -p "$tree"
(cd "$src" && git ls-files -z -co --exclude-standard |
  tar --null -T - --ignore-failed-read -cf - 2>/dev/null) | tar -xf - -C "$tree"
# The console's npm packages as installed (an unchanged lock file keeps `make run` from npm ci).
[ -d "$src/web/node_modules" ] && cp -a "$src/web/node_modules" "$tree/web/"
git_in_tree() { git -C "$tree" -c user.name=setup-check -c user.email=setup@localhost "$@"; }
git_in_tree init -q
git_in_tree add -A
git_in_tree commit -qm "snapshot for the setup check"

step "hiding the test-only packages"
mkdir -p "$scratch/no-pkgconfig" "$scratch/bin"
export PKG_CONFIG_LIBDIR=$scratch/no-pkgconfig
unset PKG_CONFIG_PATH
for dir in /usr/local/bin /usr/bin; do
  for tool in "$dir"/*; do
    name=${tool##*/}
    case $name in clang* | chromium* | llvm* | *playwright*) continue ;; esac
    [ -e "$scratch/bin/$name" ] || ln -s "$tool" "$scratch/bin/$name"
  done
done
export PATH=$scratch/bin
hide="-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_GMock=ON"
hide+=" -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON"
! command -v clang++ >/dev/null || fail "clang++ is still on the PATH"

step "make -n run names no test package"
plan=$(make -C "$tree" -n run)
# The list beside this script, so that a tree without one (an older main) is judged too.
test_packages=$here/../packages.txt
for package in $(grep -v '^\s*\(#\|$\)' "$test_packages"); do
  ! grep -qw -- "$package" <<<"$plan" || fail "make run would install the test package $package"
done
! grep -q 'tests/browser' <<<"$plan" || fail "make run would install the browser tests' npm packages"

step "the Dockerfile installs from the same package lists"
for list in packages-server.txt packages-console.txt; do
  grep -q "COPY .*docker/$list" "$tree/docker/Dockerfile" || fail "docker/Dockerfile does not use $list"
done
grep -q 'cmake --preset release' "$tree/docker/Dockerfile" || fail "docker/Dockerfile: not the release preset"

step "make run (release build of the server alone, then serve)"
started=$SECONDS
make -C "$tree" run CMAKE_ARGS="$hide" ARGS="--port 0" \
  >"$scratch/make-run.log" 2>&1 &
make_pid=$!
until grep -q '^operator: http://' "$scratch/make-run.log"; do
  kill -0 "$make_pid" 2>/dev/null || fail "make run ended before serving"
  [ $((SECONDS - started)) -lt 1500 ] || fail "make run did not serve within 1500 s"
  sleep 2
done
echo "served after $((SECONDS - started)) s"
console=$(sed -n 's/^console: \(http:[^ ]*\).*/\1/p' "$scratch/make-run.log")
[ -n "$console" ] || fail "no console URL in the banner"
grep -q '^operator: http://.*?token=' "$scratch/make-run.log" || fail "no operator URL with a token"
# Read whole before matching: `curl | grep -q` fails under pipefail when grep stops reading.
page=$(curl -sf "$console") || fail "GET $console"
grep -q '<title>swarmpilot console</title>' <<<"$page" || fail "the console page"
[ "$(curl -sf "${console}healthz")" = ok ] || fail "/healthz"
curl -sf "${console}node_modules/uplot/dist/uPlot.min.css" >/dev/null || fail "uPlot not served"
kill -INT -- "-$make_pid"
wait "$make_pid" || true
make_pid=

step "only the server was configured and built"
build=$tree/build/release
[ -x "$build/server/swarmpilot" ] || fail "no swarmpilot executable"
[ ! -e "$build/tests" ] || fail "the release build configured the tests"
# A package that was looked up leaves its variables in the cache (FUZZYLITE_FOUND, GTest_DIR).
! grep -q '^\(FUZZYLITE_\|GTest_DIR\|GMock_DIR\|benchmark_DIR\)' "$build/CMakeCache.txt" ||
  fail "the release configure looked up a test package"
[ ! -e "$tree/tests/browser/node_modules" ] || fail "make run installed the browser tests' npm packages"

step "the build id follows the commit without a new configure"
build_id() { "$build/server/swarmpilot" --version; }
expect_id() {
  local id
  id=$(build_id)
  [[ $id == *"-$1-Release" ]] || fail "build id '$id', expected one with '$1'"
  echo "build id $id"
}
expect_id "$(git_in_tree rev-parse --short=12 HEAD)"
git_in_tree commit -q --allow-empty -m "a later commit"
cmake --build "$build" >/dev/null
expect_id "$(git_in_tree rev-parse --short=12 HEAD)"
echo "an edit" >>"$tree/README.md"
cmake --build "$build" >/dev/null
expect_id "$(git_in_tree rev-parse --short=12 HEAD)-dirty"
echo "1 passed, 0 failed"
