# swarmpilot server image. Build from the repository root:
#   docker build -f docker/Dockerfile -t swarmpilot .
# Not exercised here: the development machines have no Docker engine (see README).

FROM debian:bookworm AS build
# The same package lists as `make run` (docker/packages-*.txt), so the two cannot drift.
COPY docker/packages-server.txt docker/packages-console.txt /tmp/
RUN apt-get update \
 && grep -hv '^\s*\(#\|$\)' /tmp/packages-server.txt /tmp/packages-console.txt \
    | DEBIAN_FRONTEND=noninteractive xargs apt-get install -y --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt CMakePresets.json ./
COPY sim sim
COPY proto proto
COPY db db
COPY server server
COPY web web
# The console's npm packages (uPlot), exactly as locked.
RUN npm ci --prefix web --omit=dev --no-audit --no-fund
# The build context has no .git: pass the commit, e.g. --build-arg SWARM_BUILD_REVISION=$(git
# rev-parse --short=12 HEAD), or the build id says "unknown".
ARG SWARM_BUILD_REVISION=
# The `release` preset builds the swarmpilot executable alone, as `make run` does.
RUN cmake --preset release && cmake --build --preset release

FROM debian:bookworm-slim AS run
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    libsqlite3-0 libssl3 libzstd1 zlib1g libnats3.4 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --home-dir /var/lib/swarmpilot --create-home swarmpilot
COPY --from=build /src/build/release/server/swarmpilot /usr/local/bin/swarmpilot
COPY --from=build /src/web /usr/share/swarmpilot/web
COPY --from=build /src/sim/scenarios /usr/share/swarmpilot/scenarios
ENV SWARMPILOT_WEB=/usr/share/swarmpilot/web \
    SWARMPILOT_SCENARIOS=/usr/share/swarmpilot/scenarios
USER swarmpilot
WORKDIR /var/lib/swarmpilot
VOLUME /var/lib/swarmpilot
EXPOSE 8080
# Inside a container the server must listen on all interfaces to be reachable through the
# published port; publish it on loopback (as compose.yaml does) unless you mean otherwise.
ENTRYPOINT ["swarmpilot", "serve", "--host", "0.0.0.0", "--port", "8080", \
            "--db", "/var/lib/swarmpilot/swarmpilot.db"]
