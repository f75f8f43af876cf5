# Voluntary disruptions (node drains, upgrades) keep at least one replica
# serving; the HPA keeps two or more.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: graft-server
  labels: {app.kubernetes.io/name: graft-server}
spec:
  minAvailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: graft-server}
