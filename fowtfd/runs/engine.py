"""A study's many plant runs on the campaign's engine: ``fowtfd study paper`` and
``fowtfd study turbulence`` run their Monte Carlo parts here, as ``fowtfd campaign`` runs tasks.

:class:`Engine` is where the runs go:

* ``workers = 1`` (and no scheduler): this process, one run after the other, no dask (nothing to
  start, nothing to ship);
* ``workers = N``: a dask ``LocalCluster`` of N worker processes on 127.0.0.1
  (:func:`.cluster.connect`, as ``fowtfd campaign run --workers N``);
* ``scheduler = "tcp://HOST:PORT"``: an existing dask cluster (``dask scheduler`` /
  ``dask worker``, dask-jobqueue); it must answer within ``connect_timeout`` seconds.

:meth:`Engine.map` runs ``fn(plant, spec, *shared)`` for every spec and yields the results in the
order of the specs.  ``plant`` is the calling process's plant of the engine's
:class:`PlantSpec`, built on first use and kept (:func:`.plants.plant_for`: the campaign tasks'
per-worker cache; the compiled C comes from fowtfd's disk cache).  ``shared`` objects (observers,
the study's settings) go through :meth:`Engine.share`: on a cluster one dask future each, shipped
to a worker once and kept in its memory while the engine holds it, as a campaign's calibration is.
The specs are submitted when :meth:`~Engine.map` is called, at most ``window`` (default
``4 x workers + 8``, the campaign's) at a time, so the client can do other work (design the
observer) while the workers run, and a long Monte Carlo is held neither in the client nor on the
workers.

Every run is seeded by its spec, so results do not depend on the number of workers or on where a
run ran: ``workers = 1`` and ``workers = 2`` give bit-identical results (tested).  A run that
raises raises in the study; a worker killed mid-run has its run rerun by dask.

The worker processes are started with ``spawn`` (dask's default), so a script that calls a study
with ``jobs > 1`` needs the ``if __name__ == "__main__":`` guard of ``multiprocessing``.
"""

from __future__ import annotations

import os
import uuid
from collections import deque
from dataclasses import dataclass, field

from .cluster import connect
from .plants import config_hash, plant_for

__all__ = ["PlantSpec", "Engine", "default_workers", "MIN_RUNS_FOR_CLUSTER"]

#: below this many runs a study runs in its own process unless told otherwise (``--jobs``):
#: starting a LocalCluster's workers (spawn, imports, each one's plant: ~2.5 s of CPU per
#: worker, measured) costs more than spreading a few 1-2 s runs saves.  Measured on the
#: (shared, busy) 2-core machine, ``fowtfd study paper`` (7 runs): 20.5-25.5 s in-process
#: against 34-37 s on 2 workers (docs/campaign.md)
MIN_RUNS_FOR_CLUSTER = 16


def default_workers(runs: int) -> int:
    """The studies' default ``--jobs``: 1 (this process) for fewer than
    :data:`MIN_RUNS_FOR_CLUSTER` runs, else one worker per core (at most one per run)."""
    if runs < MIN_RUNS_FOR_CLUSTER:
        return 1
    return max(1, min(os.cpu_count() or 1, runs))


@dataclass(frozen=True)
class PlantSpec:
    """The plant the runs use: a configuration, the mooring model and the plant class's keyword
    arguments (sorted ``(name, value)`` pairs, e.g. MoorDyn's ``segments``)."""

    config: object = field(repr=False)
    config_hash: str
    mooring: str = "quasi-static"
    options: tuple = ()

    @classmethod
    def of(cls, config, mooring: str = "quasi-static", **options) -> "PlantSpec":
        return cls(config, config_hash(config), mooring, tuple(sorted(options.items())))

    def plant(self):
        """This process's plant (:func:`.plants.plant_for`)."""
        return plant_for(self.config, self.config_hash, self.mooring, self.options)


def _call(fn, pspec: PlantSpec, spec, *shared):
    """What a worker runs: ``fn`` with this worker's plant."""
    return fn(pspec.plant(), spec, *shared)


class Engine:
    """Where a study's runs go (module docstring); a context manager that closes its cluster.

    ``workers``: 1 for this process; ``None`` (one per core) or N for a LocalCluster; ``None``
    with ``scheduler``.  ``local_plant``: the plant to use in this process (``workers = 1``), if
    the caller has built it already (else :meth:`PlantSpec.plant`)."""

    def __init__(self, plant: PlantSpec, *, workers: int | None = None,
                 scheduler: str | None = None, connect_timeout: float = 10.0,
                 local_plant=None, window: int | None = None):
        self.pspec, self.client, self.cluster = plant, None, None
        self._local = local_plant
        self._window = window
        self._session = uuid.uuid4().hex[:8]
        self._shared: list = []
        if scheduler is None and workers == 1:
            self.where = "in this process"
            return
        self.client, self.cluster = connect(scheduler, workers, connect_timeout,
                                            workers_flag="--jobs")
        n = len(self.client.nthreads())
        self.where = (f"{n} dask worker{'s' * (n != 1)}" if scheduler is None
                      else f"{n} dask workers of {scheduler}")

    @property
    def workers(self) -> int:
        return 1 if self.client is None else len(self.client.nthreads())

    def share(self, obj):
        """``obj`` for :meth:`map`'s ``shared``: itself in this process, a dask future on a
        cluster (shipped once to each worker that needs it, kept while the engine is open)."""
        if self.client is None:
            return obj
        fut = self.client.scatter([obj], hash=False)[0]
        self._shared.append(fut)
        return fut

    def map(self, fn, specs, *shared):
        """``fn(plant, spec, *shared)`` for each of ``specs``, yielded in their order.
        ``fn`` must be importable by the workers (a module-level function)."""
        specs = list(specs)
        if self.client is None:
            plant = self._local if self._local is not None else self.pspec.plant()
            return (fn(plant, s, *shared) for s in specs)
        return _Ordered(self, fn, specs, shared)

    def close(self) -> None:
        if self.client is not None:
            for f in self._shared:
                f.release()
            self._shared.clear()
            self.client.close()
            if self.cluster is not None:
                self.cluster.close()
            self.client = self.cluster = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class _Ordered:
    """The results of :meth:`Engine.map` on a cluster, in the specs' order; at most ``window``
    runs submitted and not yet yielded (their results wait on the workers, not here)."""

    def __init__(self, engine: Engine, fn, specs: list, shared: tuple):
        self.e, self.fn, self.shared = engine, fn, shared
        self.todo = deque(enumerate(specs))
        self.futures: deque = deque()
        self.window = engine._window or 4 * engine.workers + 8
        self.tag = f"fowtfd-run-{getattr(fn, '__name__', 'fn')}-{uuid.uuid4().hex[:6]}"
        self._fill()

    def _fill(self) -> None:
        c = self.e.client
        while self.todo and len(self.futures) < self.window:
            i, spec = self.todo.popleft()
            # earlier specs first: the client consumes them in order
            self.futures.append(c.submit(_call, self.fn, self.e.pspec, spec, *self.shared,
                                         key=f"{self.tag}-{i}", priority=-i, pure=False))

    def __iter__(self):
        return self

    def __next__(self):
        if not self.futures:
            raise StopIteration
        f = self.futures.popleft()
        try:
            return f.result()
        finally:
            f.release()
            self._fill()
