# One Redis with its data on a PersistentVolumeClaim: every acknowledged
# scene write is fsynced to the append-only file before Redis answers
# (appendfsync always), so a restart of the pod loses none.
apiVersion: v1
kind: Service
metadata:
  name: graft-redis
  labels: {app.kubernetes.io/name: graft-redis}
spec:
  selector: {app.kubernetes.io/name: graft-redis}
  ports:
    - {name: redis, port: 6379, targetPort: redis}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: graft-redis
  labels: {app.kubernetes.io/name: graft-redis}
spec:
  serviceName: graft-redis
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: graft-redis}
  template:
    metadata:
      labels: {app.kubernetes.io/name: graft-redis}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 999, fsGroup: 999}
      containers:
        - name: redis
          image: redis:7.0.15-bookworm
          # The password comes from the Secret through the environment, never a file in the image.
          command: ["sh", "-c", "exec redis-server --dir /data --appendonly yes --appendfsync always --save '' --requirepass \"$REDIS_PASSWORD\""]
          env:
            - name: REDIS_PASSWORD
              valueFrom:
                secretKeyRef: {name: graft-redis, key: password}
          ports:
            - {name: redis, containerPort: 6379}
          readinessProbe:
            exec:
              command: ["sh", "-c", "REDISCLI_AUTH=\"$REDIS_PASSWORD\" redis-cli ping | grep -q PONG"]
            periodSeconds: 5
          volumeMounts:
            - {name: data, mountPath: /data}
          # A scene is stored as its upload body and appended frames:
          # memory grows with the scenes kept (bench/README.md).
          resources:
            requests: {cpu: 100m, memory: 256Mi}
            limits: {memory: 2Gi}
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 8Gi}
