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
# Before any source is copied, so source changes reuse this layer.
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libeigen3-dev libopencv-dev libcpp-httplib-dev \
      nlohmann-json3-dev libcurl4-openssl-dev libssl-dev libhiredis-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# Only what the programs are built from: edits to docs, tests or deployment
# files reuse the compiled layer.
COPY CMakeLists.txt ./
COPY config config
COPY openapi/openapi.yaml openapi/
COPY core core
COPY clients clients
COPY server server
COPY tests/mock_model tests/mock_model
COPY data/sample data/sample
# Programs only (BUILD_TESTING=OFF): no test dependency can break the image.
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
      -DGRAFT_SAMPLE_DIR=/opt/graft/sample \
    && cmake --build /build -j"$(nproc)" --target graft-server mock-model-server

# The runtime packages: what graft-server links (tests/deploy checks this list
# against the binary's shared libraries).
FROM debian:12-slim AS runtime
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libcpp-httplib0.11 \
      libcurl4 libhiredis0.14 ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* \
    && groupadd --system --gid 10001 graft \
    && useradd --system --uid 10001 --gid 10001 --home-dir /opt/graft --no-create-home graft \
    && install -d -o 10001 -g 10001 /var/lib/graft/scenes
COPY --from=build /src/data/sample /opt/graft/sample
COPY --from=build /src/config/graft.json /etc/graft/graft.json
# Numeric, so a kubelet under runAsNonRoot can tell it is not root
# (deploy/k8s/deployment.yaml runs as the same uid and gid).
USER 10001:10001

# The project's mock model server, for trying the stack without a GPU.
FROM runtime AS mock-model
COPY --from=build /build/tests/mock_model/mock-model-server /usr/local/bin/
EXPOSE 8000
HEALTHCHECK --interval=5s --timeout=3s CMD curl -fsS http://127.0.0.1:8000/v1/models || exit 1
ENTRYPOINT ["mock-model-server", "--host", "0.0.0.0", "--port", "8000"]

# The default target: GraFT itself. Healthy only when the scenes are loaded.
FROM runtime AS graft
COPY --from=build /build/server/graft-server /usr/local/bin/
# Uploaded scenes go to a volume there (compose and Kubernetes mount one), so
# the root filesystem can be read-only.
ENV GRAFT__SERVER__PORT=8080 GRAFT__LIVE__DATA_DIR=/var/lib/graft/scenes
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s \
  CMD curl -fsS "http://127.0.0.1:${GRAFT__SERVER__PORT}/ready" || exit 1
ENTRYPOINT ["graft-server", "--config", "/etc/graft/graft.json", "--host", "0.0.0.0"]
