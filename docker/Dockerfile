# GraFT server on Debian 12. Build from the repository root:
#   docker build -f docker/Dockerfile -t graft-server .
# Run next to a model server (see compose.yaml), e.g.:
#   docker run --rm -p 127.0.0.1:8080:8080 -e GRAFT_API_KEYS=change-me \
#     -e GRAFT__MODEL__BASE_URL=http://host.docker.internal:8000/v1 graft-server
# Every setting can be given as GRAFT__SECTION__KEY; no config file is needed.
# It listens on 0.0.0.0, where the server refuses to start without inbound API
# keys: GRAFT_API_KEYS (comma-separated) or GRAFT__SERVER__API_KEYS_FILE (a
# mounted file, one key per line); GRAFT__SERVER__ALLOW_UNAUTHENTICATED=true
# only when a proxy in front authenticates.
FROM debian:12-slim AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libeigen3-dev libopencv-dev libcpp-httplib-dev \
      nlohmann-json3-dev libcurl4-openssl-dev libssl-dev libgtest-dev libgmock-dev libhiredis-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DGRAFT_SAMPLE_DIR=/opt/graft/sample \
    && cmake --build /build -j"$(nproc)" --target graft-server graft mock-model-server

# The runtime packages: what graft-server links (tests/deploy checks this list
# against the binary's shared libraries).
FROM debian:12-slim AS runtime
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libcpp-httplib0.11 \
      libcurl4 libhiredis0.14 ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* && useradd --system --home /opt/graft graft
COPY --from=build /src/data/sample /opt/graft/sample
COPY --from=build /src/config/graft.json /etc/graft/graft.json
USER graft

# The project's mock model server, for trying the stack without a GPU.
FROM runtime AS mock-model
COPY --from=build /build/tests/mock_model/mock-model-server /usr/local/bin/
EXPOSE 8000
HEALTHCHECK --interval=5s --timeout=3s CMD curl -fsS http://127.0.0.1:8000/v1/models || exit 1
ENTRYPOINT ["mock-model-server", "--host", "0.0.0.0", "--port", "8000"]

# The default target: GraFT itself. Healthy only when the scenes are loaded.
FROM runtime AS graft
COPY --from=build /build/server/graft-server /build/clients/cli/graft /usr/local/bin/
ENV GRAFT__SERVER__PORT=8080
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s \
  CMD curl -fsS "http://127.0.0.1:${GRAFT__SERVER__PORT}/ready" || exit 1
ENTRYPOINT ["graft-server", "--config", "/etc/graft/graft.json", "--host", "0.0.0.0"]
