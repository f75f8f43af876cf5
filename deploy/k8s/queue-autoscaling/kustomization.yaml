# Scales on the model queue as well as on CPU, for traffic bound by the model:
#   kubectl apply -k deploy/k8s/queue-autoscaling
# Needs Prometheus scraping the pods (the annotations below; /metrics wants
# one of the API keys as a bearer token, so the scrape job sends one) and the
# Prometheus adapter serving graft_model_calls_queued as a Pods metric (the
# rule in prometheus-adapter-rules.yaml, added to the adapter's rules).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../base
patches:
  - target: {kind: Deployment, name: graft-server}
    patch: |-
      - op: add
        path: /spec/template/metadata/annotations
        value:
          prometheus.io/scrape: "true"
          prometheus.io/port: "8080"
          prometheus.io/path: /metrics
  # The HPA takes the larger of the CPU and the queue proposals. A queue that
  # stays above 8 calls per pod means every model place is busy.
  - target: {kind: HorizontalPodAutoscaler, name: graft-server}
    patch: |-
      - op: add
        path: /spec/metrics/-
        value:
          type: Pods
          pods:
            metric: {name: graft_model_calls_queued}
            target: {type: AverageValue, averageValue: "8"}
