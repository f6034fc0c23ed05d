# swarmpilot: `make run` and `make test` work on a fresh Debian 12 machine; both install what is
# missing first (through sudo when not root) and are no-ops for packages already there.
#   make run    needs only docker/packages-server.txt (+ Node.js for the console's uPlot) and builds
#               only the swarmpilot executable (preset `release`, no tests);
#   make test   adds tests/packages.txt and the browser tests' npm packages (preset `dev`);
#   make bench  the same packages, preset `bench` (release flags, with the benchmarks), then the
#               browser render benchmark and an hour's soak run (SOAK_MINUTES=N shortens it).
SHELL := /bin/bash
.DEFAULT_GOAL := help

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS ?= $(shell nproc)
ARGS ?=
# Extra arguments for every `cmake --preset` configure step (the setup check hides packages so).
CMAKE_ARGS ?=

package_list = $(shell grep -v '^\s*\(\#\|$$\)' $(1))
SERVER_PACKAGES := $(call package_list,docker/packages-server.txt)
CONSOLE_PACKAGES := $(call package_list,docker/packages-console.txt)
TEST_PACKAGES := $(call package_list,tests/packages.txt)

define install_missing
	@missing=$$(for p in $(1); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "make: installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
endef

# npm ci in folder $(1) when package $(2) is missing or the lock file is newer than the install.
define npm_ci
	@if [ ! -d $(1)/node_modules/$(2) ] || \
	    [ $(1)/package-lock.json -nt $(1)/node_modules/.package-lock.json ]; then \
	  echo "make: installing npm packages for $(3) (from $(1)/package-lock.json)"; \
	  npm ci --prefix $(1) --no-audit --no-fund; \
	fi
endef

.PHONY: help deps test-deps build-release build-dev build-bench run test bench format clean

help:
	@echo "make run    install what the server needs, build it (release), serve the console on 127.0.0.1:8080"
	@echo "make test   install what the tests need too, build (dev: ASan+UBSan), run every test with ctest"
	@echo "make bench  build (bench: release flags with benchmarks) and run the benchmarks"
	@echo "make format clang-format every C++ file"

deps:
	$(call install_missing,$(SERVER_PACKAGES))
	@command -v node >/dev/null && command -v npm >/dev/null || { \
	  echo "make: installing Node.js"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $(CONSOLE_PACKAGES); }
	$(call npm_ci,web,uplot,the console)

test-deps: deps
	$(call install_missing,$(TEST_PACKAGES))
	$(call npm_ci,tests/browser,playwright-core,the browser tests)

build-release: deps
	cmake --preset release $(CMAKE_ARGS)
	cmake --build --preset release -j $(JOBS)

build-dev: test-deps
	cmake --preset dev $(CMAKE_ARGS)
	cmake --build --preset dev -j $(JOBS)

build-bench: test-deps
	cmake --preset bench $(CMAKE_ARGS)
	cmake --build --preset bench -j $(JOBS)

run: build-release
	./build/release/server/swarmpilot serve --db swarmpilot.db $(ARGS)

test: build-dev
	ctest --preset dev -j $(JOBS)

bench: build-bench
	@for b in build/bench/tests/bench/*_bench; do echo "== $$b"; $$b; done
	@echo "== tests/browser/render_bench.mjs"
	SWARMPILOT_BIN=build/bench/server/swarmpilot SWARM_ARTIFACTS=build/bench/artifacts \
	  node tests/browser/render_bench.mjs
	@echo "== tests/load/soak.py ($${SOAK_MINUTES:-60} minutes; SOAK_MINUTES=N for less)"
	SWARMPILOT_BIN=build/bench/server/swarmpilot \
	  /usr/bin/python3 tests/load/soak.py --minutes $${SOAK_MINUTES:-60} --out build/bench/soak-report

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
