# kubectl apply -k deploy/k8s (after creating the graft-api-keys Secret):
# GraFT scaled on CPU. To scale on the model queue as well:
# kubectl apply -k deploy/k8s/queue-autoscaling
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - base
