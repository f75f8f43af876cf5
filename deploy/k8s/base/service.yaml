apiVersion: v1
kind: Service
metadata:
  name: graft-server
  labels: {app.kubernetes.io/name: graft-server}
spec:
  selector: {app.kubernetes.io/name: graft-server}
  ports:
    - {name: http, port: 8080, targetPort: http}
