# GraFT server on Debian 12. Build from the repository root:
#   docker build -f docker/Dockerfile -t graft-server .
# Run next to a model server (see compose.yaml):
#   docker run --rm -p 8080:8080 graft-server
FROM debian:12-slim AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libeigen3-dev libopencv-dev libcpp-httplib-dev \
      nlohmann-json3-dev libcurl4-openssl-dev libgtest-dev libgmock-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRAFT_SAMPLE_DIR=/opt/graft/sample \
    && cmake --build build -j"$(nproc)" --target graft-server graft

FROM debian:12-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libcpp-httplib0.11 \
      libcurl4 ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* && useradd --system --home /opt/graft graft
COPY --from=build /src/build/server/graft-server /src/build/clients/cli/graft /usr/local/bin/
COPY --from=build /src/data/sample /opt/graft/sample
COPY --from=build /src/config/graft.json /etc/graft/graft.json
# Listen on all interfaces inside the container; scenes mount at /scenes.
RUN sed -i 's/"host": "127.0.0.1"/"host": "0.0.0.0"/' /etc/graft/graft.json
USER graft
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s CMD curl -fsS http://127.0.0.1:8080/health || exit 1
ENTRYPOINT ["graft-server", "--config", "/etc/graft/graft.json"]
