# GraFT replicas: scenes are immutable once loaded and requests share no
# state, so any replica answers any request and replicas scale freely. Every
# replica loads the same scene volume at start (read-only). The replica count
# is the HorizontalPodAutoscaler's (hpa.yaml): none is set here, so an apply
# never resets it.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: graft-server
  labels: {app.kubernetes.io/name: graft-server}
spec:
  selector:
    matchLabels: {app.kubernetes.io/name: graft-server}
  template:
    metadata:
      labels: {app.kubernetes.io/name: graft-server}
    spec:
      # The image's numeric user (docker/Dockerfile: USER 10001:10001); fsGroup
      # makes the volumes writable by it.
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      # On SIGTERM the server lets answers in flight finish; the kubelet kills
      # it after this long. It covers the preStop pause plus the server's drain
      # (server.drain_grace_s + server.drain_timeout_s, 5 + 60 s by default;
      # model.timeout_s where the server has no drain settings) plus a margin.
      terminationGracePeriodSeconds: 75
      containers:
        - name: graft-server
          image: graft-server:0.1.0
          args: ["--scenes", "/opt/graft/sample", "/scenes"]
          ports:
            - {name: http, containerPort: 8080}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          # Endpoints are removed while this pauses, so no new request reaches
          # a pod that has begun to stop.
          lifecycle:
            preStop:
              exec: {command: ["sleep", "5"]}
          env:
            - {name: GRAFT__SERVER__PORT, value: "8080"}
            - name: GRAFT_MODEL_API_KEY
              valueFrom:
                secretKeyRef: {name: graft-model-key, key: api-key, optional: true}
            # Inbound API keys, comma-separated (server.api_keys_env). Required:
            # the image listens on 0.0.0.0 and refuses to start without keys.
            #   kubectl create secret generic graft-api-keys --from-literal=keys=KEY1,KEY2
            - name: GRAFT_API_KEYS
              valueFrom:
                secretKeyRef: {name: graft-api-keys, key: keys}
            # Admin keys for scene writes and reload (server.admin_keys_env);
            # without the Secret, writes are refused (403). Live scenes are
            # shared by every pod with the component deploy/k8s/redis (else
            # each pod holds its own).
            #   kubectl create secret generic graft-admin-keys --from-literal=keys=ADMIN1
            - name: GRAFT_ADMIN_KEYS
              valueFrom:
                secretKeyRef: {name: graft-admin-keys, key: keys, optional: true}
          envFrom:
            - configMapRef: {name: graft-settings}
          volumeMounts:
            - {name: scenes, mountPath: /scenes, readOnly: true}
            - {name: live-scenes, mountPath: /var/lib/graft/scenes}
          # Ready only when the scenes are loaded; alive as soon as it listens.
          # Probes need no key, and any Host (the pod's address) is accepted
          # on them.
          readinessProbe:
            httpGet: {path: /ready, port: http}
            periodSeconds: 5
            failureThreshold: 3
          livenessProbe:
            httpGet: {path: /health, port: http}
            periodSeconds: 10
            failureThreshold: 3
          startupProbe:
            httpGet: {path: /health, port: http}
            periodSeconds: 2
            failureThreshold: 30
          # Measured (docs/DEPLOYMENT.md): 52 MB RSS with the sample scene,
          # 56 MB with it and all 288 VSI-Bench scenes. Tool calls are
          # CPU-bound and short; model calls wait on the network. The limit
          # holds one scene upload in memory (server.admin_body_limit_bytes,
          # 1 GiB) with 512 MiB beside it.
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {memory: 1536Mi}
      volumes:
        - name: scenes
          persistentVolumeClaim: {claimName: graft-scenes, readOnly: true}
        # Uploaded scenes (live.data_dir); their bytes count against
        # live.max_scene_bytes (2 GiB) per scene.
        - name: live-scenes
          emptyDir: {sizeLimit: 4Gi}
