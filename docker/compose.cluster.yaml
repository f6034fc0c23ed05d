# A cluster on one Docker host: NATS, one node that simulates and records, two edges that serve
# browsers. README "Running on several machines" explains the parts.
#   SWARMPILOT_NATS_TOKEN=$(openssl rand -hex 16) docker compose -f docker/compose.cluster.yaml up --build
# Consoles: http://127.0.0.1:8081/ and http://127.0.0.1:8082/ (the edges), http://127.0.0.1:8080/
# (the node itself). Not exercised here: the development machines have no Docker engine.
x-swarmpilot: &swarmpilot
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: swarmpilot:latest
  restart: unless-stopped
  depends_on: [nats]

services:
  nats:
    image: nats:2.9
    restart: unless-stopped
    # Clients must present the token; it comes from the environment, never from a command line
    # of swarmpilot's.
    command: ["--auth", "${SWARMPILOT_NATS_TOKEN:?set SWARMPILOT_NATS_TOKEN}"]

  node:
    <<: *swarmpilot
    environment:
      SWARMPILOT_NATS_TOKEN: ${SWARMPILOT_NATS_TOKEN}
      # Set a fixed operator token here, or read the generated one from `docker compose logs node`.
      SWARMPILOT_OPERATOR_TOKEN: ${SWARMPILOT_OPERATOR_TOKEN:-}
    # Appended to the image's `swarmpilot serve --host 0.0.0.0 --port 8080 --db ...`.
    command: ["--nats", "nats://nats:4222", "--node-name", "node-1"]
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - swarmpilot-data:/var/lib/swarmpilot

  edge-1:
    <<: *swarmpilot
    environment:
      SWARMPILOT_NATS_TOKEN: ${SWARMPILOT_NATS_TOKEN}
    entrypoint: ["swarmpilot", "edge", "--host", "0.0.0.0", "--port", "8080",
                 "--nats", "nats://nats:4222", "--edge-name", "edge-1"]
    ports:
      - "127.0.0.1:8081:8080"

  edge-2:
    <<: *swarmpilot
    environment:
      SWARMPILOT_NATS_TOKEN: ${SWARMPILOT_NATS_TOKEN}
    entrypoint: ["swarmpilot", "edge", "--host", "0.0.0.0", "--port", "8080",
                 "--nats", "nats://nats:4222", "--edge-name", "edge-2"]
    ports:
      - "127.0.0.1:8082:8080"

volumes:
  swarmpilot-data:
