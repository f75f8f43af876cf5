# Optional: live scenes shared by every replica through one Redis
# (live.store redis), so scale-out and pod restarts lose no scene write.
# A component: list it beside the manifests of deploy/k8s in your own
# kustomization, e.g.
#   resources: [deploy/k8s/configmap.yaml, deploy/k8s/deployment.yaml, ...]
#   components: [deploy/k8s/redis]
# and create the password first:
#   kubectl create secret generic graft-redis --from-literal=password=CHANGE-ME
# For a managed Redis instead, drop redis.yaml from `resources` and set
# GRAFT__LIVE__REDIS_URL in settings-patch.yaml to its endpoint.
apiVersion: kustomize.config.k8s.io/v1alpha1
kind: Component
resources:
  - redis.yaml
patches:
  - path: settings-patch.yaml
  - path: deployment-patch.yaml
