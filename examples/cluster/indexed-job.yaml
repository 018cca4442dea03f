# One share of the 64x64-tile world per completion index; the shares land on a shared volume
# (the claim `landform-tiles`), to be merged and verified there (README.md).
apiVersion: batch/v1
kind: Job
metadata:
  name: landform-tiles
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: tiles
          image: landform:latest
          command: ["sh", "-c"]
          args:
            - landform tiles --range 0..64,0..64 --erosion
              --part "${JOB_COMPLETION_INDEX}/16" --out "/data/world.part${JOB_COMPLETION_INDEX}"
          resources:
            requests: { cpu: "16", memory: 16Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: landform-tiles }
