# A keyray render as a Kubernetes Indexed Job: pod N renders chunk N (JOB_COMPLETION_INDEX) of
# CHUNK_SIZE frames. Checked field by field by test_farm (Deploy.KubernetesIndexedJob); not run on a
# live cluster (docs/farm.md). backoffLimitPerIndex and podFailurePolicy's FailIndex need Kubernetes
# 1.29 or newer (beta, on by default, since 1.29).
apiVersion: batch/v1
kind: Job
metadata:
  name: keyray-flythrough
spec:
  completionMode: Indexed
  completions: 24          # chunks: ceil(frames / CHUNK_SIZE), here 240 frames in chunks of 10
  parallelism: 8
  backoffLimitPerIndex: 3  # a chunk is retried at most three times, independently of the others
  maxFailedIndexes: 5
  podFailurePolicy:
    rules:
      # A bad scene (65) or a missing input (66) fails the same way every time: do not retry
      - action: FailIndex
        onExitCodes:
          containerName: keyray
          operator: In
          values: [65, 66]
      # A node drained or a pod preempted: keyray stopped between tiles (143); retry without counting it
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never
      # keyray stops between tiles on SIGTERM within seconds; leave it time to write the frame it finishes
      terminationGracePeriodSeconds: 60
      containers:
        - name: keyray
          image: keyray:latest   # built from deploy/docker/Dockerfile
          args: ["render", "/project/scenes/flythrough.yaml", "-o", "/project/frames/frame_####.png",
                 "--chunk-from-env", "--chunk-size", "10", "--threads", "4", "--progress", "plain"]
          resources:
            requests: {cpu: "4", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: project, mountPath: /project}
      volumes:
        # The scene and the frames on shared storage (NFS or any ReadWriteMany volume): frames appear
        # only whole (a temporary file renamed in the same folder), so retried pods never see half files
        - name: project
          persistentVolumeClaim:
            claimName: keyray-project
