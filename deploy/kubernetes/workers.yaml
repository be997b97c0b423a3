# opof-rs workers as a Kubernetes Deployment: long-lived pull consumers, scaled with
# `kubectl scale deployment opof-workers --replicas=N`. A pod that is evicted or
# killed loses nothing: its calls are delivered again after their lease. On SIGTERM a
# worker takes no new call and finishes the ones it runs (terminationGracePeriodSeconds
# covers the longest call).
#
# The image holds opof-host and the plugin libraries the runs use (built with
# cargo build --release, or installed with opof-host plugin install), at the versions
# the runs pin: a worker refuses calls for versions it does not have.
apiVersion: v1
kind: Secret
metadata:
  name: opof-broker
type: Opaque
stringData:
  # The password of user "worker" in deploy/nats/opof.conf.
  worker-password: change-me
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: opof-workers
  labels:
    app: opof-workers
spec:
  replicas: 4
  selector:
    matchLabels:
      app: opof-workers
  template:
    metadata:
      labels:
        app: opof-workers
    spec:
      terminationGracePeriodSeconds: 300
      containers:
        - name: worker
          image: registry.example.org/opof-rs:0.1.0
          command: ["opof-host", "--quiet", "worker"]
          args:
            - --broker=nats://nats.opof.svc:4222
            - --user=worker
            - --slots=4
          env:
            - name: OPOF_BROKER_PASSWORD
              valueFrom:
                secretKeyRef:
                  name: opof-broker
                  key: worker-password
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
            limits:
              cpu: "4"
              memory: 8Gi
