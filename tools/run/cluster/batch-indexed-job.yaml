# A benchmark batch on Kubernetes: an Indexed Job whose pod i runs shard i+1 of SHARDS from the
# project's image (built from the Dockerfile) into a shared PersistentVolumeClaim, and a merge
# Job that waits for every shard's batch.json and writes <batch>/merged/report.md.
# See tools/run/cluster/README.md:
#   kubectl apply -f tools/run/cluster/batch-indexed-job.yaml
#   kubectl wait --for=condition=complete job/quadsag-batch-merge --timeout=6h
# Keep `completions`, `parallelism` and SHARDS equal (both Jobs); change BATCH for a new batch
# (and the Job names, or delete the old Jobs first).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: quadsag-shared
spec:
  accessModes: [ReadWriteMany]  # every pod writes its own shard folder
  resources:
    requests:
      storage: 50Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: quadsag-batch
spec:
  completionMode: Indexed  # each pod gets JOB_COMPLETION_INDEX = 0 .. completions-1
  completions: 10
  parallelism: 10
  backoffLimitPerIndex: 2  # a failed shard is retried on its own (Kubernetes >= 1.29)
  backoffLimit: 20
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/quadsag:latest  # docker build -t ... . (README)
          workingDir: /opt/quadsag
          command: ["bash", "-c"]
          args:
            - >-
              tools/sag batch --benchmark "$BENCHMARK" --count "$COUNT" --seed "$SEED"
              --jobs "$JOBS" --keep "$KEEP" --shard "$((JOB_COMPLETION_INDEX + 1))/$SHARDS"
              --out "/shared/$BATCH/shard-$((JOB_COMPLETION_INDEX + 1))"
          env:
            - {name: BENCHMARK, value: configs/benchmarks/sag.yaml}
            - {name: COUNT, value: "200"}
            - {name: SEED, value: "1"}
            - {name: SHARDS, value: "10"}  # = completions
            - {name: JOBS, value: "1"}     # runs at a time in the pod; a run keeps 2 cores busy
            - {name: KEEP, value: failed}
            - {name: BATCH, value: sag-200-seed1}
          resources:
            requests: {cpu: "2", memory: 3Gi}
            limits: {memory: 6Gi}
          volumeMounts:
            - {name: shared, mountPath: /shared}
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: quadsag-shared
---
apiVersion: batch/v1
kind: Job
metadata:
  name: quadsag-batch-merge
spec:
  backoffLimit: 2
  activeDeadlineSeconds: 43200  # gives up when the shards have not all finished in 12 h
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/quadsag:latest
          workingDir: /opt/quadsag
          command: ["bash", "-c"]
          args:
            - >-
              until [ "$(ls /shared/$BATCH/shard-*/batch.json 2>/dev/null | wc -l)" -ge "$SHARDS" ];
              do sleep 60; done;
              tools/sag batch --merge /shared/$BATCH/shard-* --out "/shared/$BATCH/merged"
          env:
            - {name: SHARDS, value: "10"}
            - {name: BATCH, value: sag-200-seed1}
          resources:
            requests: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: shared, mountPath: /shared}
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: quadsag-shared
