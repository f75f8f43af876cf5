# Optional: live scenes shared by every replica through one Redis
# (live.store redis), so scale-out and pod restarts lose no scene write.
# A component: add it to a kustomization of your own beside deploy/k8s/base, e.g.
#   resources: [../base]
#   components: [../redis]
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
