# The Prometheus adapter rule that serves the gauge graft_model_calls_queued
# (GET /metrics) to the HPA as a Pods metric. Add it to the adapter's
# configuration (its config.yaml, or the Helm chart's rules.custom).
rules:
  - seriesQuery: 'graft_model_calls_queued{namespace!="",pod!=""}'
    resources:
      overrides:
        namespace: {resource: namespace}
        pod: {resource: pod}
    name:
      matches: "^graft_model_calls_queued$"
      as: "graft_model_calls_queued"
    metricsQuery: 'avg(<<.Series>>{<<.LabelMatchers>>}) by (<<.GroupBy>>)'
