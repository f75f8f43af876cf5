# Tool, BEV and frame traffic is CPU-bound: scale on CPU. For model-bound
# traffic, deploy/k8s/queue-autoscaling adds the model queue (the /metrics gauge
# graft_model_calls_queued as a Pods metric through the Prometheus adapter).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: graft-server
  labels: {app.kubernetes.io/name: graft-server}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: graft-server}
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
