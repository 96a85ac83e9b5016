"""Where sweep runs go: one run on a worker (run.py), the local pool or a Dask cluster and the
append-only results (runner.py). tools/sweep.py defines the sweeps; cluster_local.sh starts a
scheduler and workers on this machine."""
