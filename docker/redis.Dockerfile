# Debian 12's redis-server, the shared scene store of docker/compose.redis.yaml
# (built like the GraFT image: Debian's package, no other registry).
FROM debian:12-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends redis-server \
    && rm -rf /var/lib/apt/lists/* && mkdir -p /data && chown redis:redis /data
USER redis
EXPOSE 6379
# Every acknowledged scene write is fsynced to the append-only file before
# Redis answers (appendfsync always), so a restart of this container loses none.
ENTRYPOINT ["redis-server", "--bind", "0.0.0.0", "--protected-mode", "no", "--dir", "/data", \
            "--appendonly", "yes", "--appendfsync", "always", "--save", ""]
