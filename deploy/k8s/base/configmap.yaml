# Settings as GRAFT__SECTION__KEY variables: the image's config/graft.json
# holds every default, so only what differs is listed here. The image sets
# GRAFT__LIVE__DATA_DIR=/var/lib/graft/scenes, where the pod mounts an
# emptyDir: live scenes last as long as the pod.
apiVersion: v1
kind: ConfigMap
metadata:
  name: graft-settings
  labels: {app.kubernetes.io/name: graft-server}
data:
  GRAFT__MODEL__BASE_URL: "http://vllm.default.svc.cluster.local:8000/v1"
  GRAFT__MODEL__MODEL: "Qwen/Qwen2.5-VL-7B-Instruct"
  GRAFT__MODEL__TIMEOUT_S: "60"
  GRAFT__SERVER__ACCESS_LOG: "true"
