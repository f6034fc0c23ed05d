# docker compose -f docker/compose.yaml up --build
# Not exercised here: the development machines have no Docker engine (see README).
services:
  swarmpilot:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: swarmpilot:latest
    restart: unless-stopped
    environment:
      # Set a fixed operator token here, or read the generated one from `docker compose logs`.
      SWARMPILOT_OPERATOR_TOKEN: ${SWARMPILOT_OPERATOR_TOKEN:-}
    ports:
      # Loopback only by default; change to "8080:8080" to expose it on the network.
      - "127.0.0.1:8080:8080"
    volumes:
      - swarmpilot-data:/var/lib/swarmpilot

volumes:
  swarmpilot-data:
