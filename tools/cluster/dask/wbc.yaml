# Dask settings for clusters that run wbc sweeps: tasks are single-threaded wbc_host processes of
# seconds to minutes, so the scheduler and workers need no fine-grained housekeeping. Dask's
# defaults (a 10 ms statistical profiler in every worker, a 20 ms event-loop tick monitor, 100 ms
# memory monitors) cost about 11 % of a core per 2-worker cluster while idle, taken from the runs.
# tools/cluster/cluster_local.sh uses this file (DASK_CONFIG=tools/cluster/dask); on other
# machines put it in ~/.config/dask/ or point DASK_CONFIG at this directory before starting
# dask-scheduler and dask-worker.
distributed:
  scheduler:
    # A worker takes a run only when its thread is free (Dask's default 1.1 queues a second run on
    # a busy worker, which can wait there while another worker idles).
    worker-saturation: 1.0
    work-stealing-interval: 1s
  worker:
    profile:
      enabled: false
    memory:
      monitor-interval: 1s
  admin:
    tick:
      interval: 1s
    system-monitor:
      interval: 2s
