# Live scenes shared through Redis (live.store redis): every graft replica
# commits its scene writes there and serves the others', and a restart of
# graft loses none. Add this file to the stack:
#
#   docker compose -f docker/compose.yaml -f docker/compose.redis.yaml --profile cpu --profile redis up
#
# Redis answers only on the compose network (no published port, so no
# password); its data is fsynced to the append-only file on the redis-data
# volume before each write is acknowledged. Scale graft with
# `--scale graft=3` (or graft-cpu) once its published port is dropped or made a range.
services:
  redis:
    profiles: ["redis"]
    build:
      context: ..
      dockerfile: docker/redis.Dockerfile
    restart: unless-stopped
    volumes: ["redis-data:/data"]
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 5

  graft: &shared-store
    environment:
      GRAFT__LIVE__STORE: redis
      GRAFT__LIVE__REDIS_URL: redis://redis:6379/0
      # Redis holds a value of at most 512 MiB.
      GRAFT__LIVE__MAX_SCENE_BYTES: "536870912"
    depends_on:
      redis: {condition: service_healthy}

  # The mock-model stack's GraFT (profile cpu) shares the same store.
  graft-cpu: *shared-store

volumes:
  redis-data: {}
