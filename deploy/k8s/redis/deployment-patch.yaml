# The Redis password for every replica (live.redis_password_env). With the
# store, any replica takes any write: the live scenes are the store's, and
# each pod's emptyDir only stages the versions it serves.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: graft-server
spec:
  template:
    spec:
      containers:
        - name: graft-server
          env:
            - name: GRAFT_REDIS_PASSWORD
              valueFrom:
                secretKeyRef: {name: graft-redis, key: password}
