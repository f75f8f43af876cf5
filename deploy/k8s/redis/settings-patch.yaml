# Every replica commits to and follows the one store.
apiVersion: v1
kind: ConfigMap
metadata:
  name: graft-settings
data:
  GRAFT__LIVE__STORE: "redis"
  GRAFT__LIVE__REDIS_URL: "redis://graft-redis:6379/0"
  GRAFT__LIVE__REDIS_PASSWORD_ENV: "GRAFT_REDIS_PASSWORD"
  # Redis holds a value of at most 512 MiB.
  GRAFT__LIVE__MAX_SCENE_BYTES: "536870912"
