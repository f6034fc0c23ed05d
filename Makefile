# swarmpilot: `make run` and `make test` work on a fresh Debian 12 machine; both install what is
# missing first (through sudo when not root) and are no-ops for packages already there.
SHELL := /bin/bash
.DEFAULT_GOAL := help

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS ?= $(shell nproc)
ARGS ?=

# Needed to build and run the server.
RUN_PACKAGES := cmake ninja-build g++ make git libboost1.81-dev libeigen3-dev nlohmann-json3-dev \
                libsqlite3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
# Needed by the tests on top: the reference fuzzy engine, the browser, the fuzzers' compiler.
TEST_PACKAGES := libfuzzylite-dev chromium clang libclang-rt-14-dev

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

.PHONY: help deps test-deps build-release build-dev run test bench format clean

help:
	@echo "make run    install what is missing, build (release), serve the console on 127.0.0.1:8080"
	@echo "make test   install what is missing, build (dev: ASan+UBSan), run every test with ctest"
	@echo "make bench  build (release) and run the benchmarks"
	@echo "make format clang-format every C++ file"

deps:
	$(call install_missing,$(RUN_PACKAGES))
	@command -v node >/dev/null && command -v npm >/dev/null || { \
	  echo "make: installing Node.js"; \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq nodejs npm; }
	$(call npm_ci,web,uplot,the console)

test-deps: deps
	$(call install_missing,$(TEST_PACKAGES))
	$(call npm_ci,tests/browser,playwright-core,the browser tests)

build-release: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

build-dev: test-deps
	cmake --preset dev
	cmake --build --preset dev -j $(JOBS)

run: build-release
	./build/release/server/swarmpilot serve --db swarmpilot.db $(ARGS)

test: build-dev
	ctest --preset dev -j $(JOBS)

bench: build-release test-deps
	@for b in build/release/tests/bench/*_bench; do echo "== $$b"; $$b; done
	@echo "== tests/browser/render_bench.mjs"
	SWARMPILOT_BIN=build/release/server/swarmpilot SWARM_ARTIFACTS=build/release/artifacts \
	  node tests/browser/render_bench.mjs

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
