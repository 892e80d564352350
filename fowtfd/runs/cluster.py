"""A dask.distributed client: of an existing scheduler, or of a new ``LocalCluster`` on the
loopback interface (what ``fowtfd campaign run --workers N`` and the studies' ``--jobs N`` start).
"""

from __future__ import annotations

import logging
import os

from ..errors import InputError

__all__ = ["connect"]


def connect(scheduler: str | None = None, workers: int | None = None,
            connect_timeout: float = 10.0, workers_flag: str = "--workers"):
    """``(client, cluster)``: a client of ``scheduler``, or of a new ``LocalCluster``
    (``cluster`` is then to be closed by the caller; ``None`` for an existing scheduler).
    ``workers_flag``: the option an error names for ``workers`` (``--jobs`` for the studies)."""
    try:        # lazy: start-up time (distributed takes about a second to import)
        import dask  # lazy: start-up time (dask takes about a second to import)
        # lazy: start-up time (distributed takes about a second to import)
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError(workers_flag if scheduler is None else "--scheduler",
                         scheduler or workers, "1 (in this process): dask.distributed is not "
                         "installed (pip install 'dask[distributed]')") from None
    if scheduler is not None:
        if workers is not None:
            raise InputError(workers_flag, workers, "not with --scheduler (the cluster's workers "
                             "are started by dask worker or dask-jobqueue)")
        if not (isinstance(connect_timeout, (int, float)) and connect_timeout > 0):
            raise InputError("--connect-timeout", connect_timeout, "a positive number of seconds")
        try:
            return Client(scheduler, timeout=connect_timeout, set_as_default=False), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError("--scheduler", scheduler, "the address of a running dask scheduler "
                             f"(tcp://HOST:PORT) that answers within {connect_timeout:g} s",
                             f"{type(exc).__name__}: {exc}") from None
    n = (os.cpu_count() or 1) if workers is None else workers
    if not (isinstance(n, int) and 1 <= n <= 1024):
        raise InputError(workers_flag, workers, "an integer in [1, 1024]")
    # on the loopback interface only, the HTTP server (and dashboard) on a free port; without
    # dask's MALLOC_TRIM_THRESHOLD_=65536 in the workers: a fixed trim threshold switches off
    # glibc's adaptive mmap threshold, every large numpy array is then mapped and unmapped, and
    # a plant run takes twice its CPU time (measured: 2.2 s against 1.1 s); and without the
    # workers' statistical profiler (a stack sample every 10 ms, the dashboard's "Profile"):
    # it took 20 % of a plant run's CPU (1.8 s against 1.5 s on a busy machine)
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                          "distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address="127.0.0.1:0",
                               silence_logs=logging.ERROR)
    try:
        return Client(cluster, set_as_default=False), cluster
    except BaseException:
        cluster.close()
        raise
