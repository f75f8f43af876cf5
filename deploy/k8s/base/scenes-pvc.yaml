# The scene files every replica loads at start (graft.scene/1 folders with
# their frames, or VSI-Bench meta files). ReadOnlyMany: replicas only read it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: graft-scenes
  labels: {app.kubernetes.io/name: graft-server}
spec:
  accessModes: [ReadOnlyMany]
  resources:
    requests: {storage: 10Gi}
