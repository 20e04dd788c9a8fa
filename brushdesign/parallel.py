"""Run independent chunks of work in this process or on a Dask cluster.

``map_chunks(function, chunks)`` returns ``[function(c) for c in chunks]`` in
order.  By default the chunks run here, one after the other; with ``workers``
they run on a :class:`dask.distributed.LocalCluster` of that many single-threaded
workers, with ``scheduler`` (``tcp://HOST:PORT``) on an existing cluster.  The
callers cut the work into the same chunks whichever way it runs, and every
chunk is deterministic, so the results are identical.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from brushdesign.errors import BrushDesignError, InputError


def map_chunks(
    function: Callable,
    chunks: Sequence,
    workers: int | None = None,
    scheduler: str | None = None,
    processes: bool = True,
) -> list:
    """``[function(chunk) for chunk in chunks]``, here or on Dask (see the module notes).

    Parameters
    ----------
    function : callable   importable at module level (it is sent to the workers)
    chunks : sequence
    workers : int, optional      size of a local cluster started for this call
    scheduler : str, optional    address of a running scheduler
    processes : bool             local cluster workers as processes (False: threads)
    """
    if workers is not None and scheduler is not None:
        raise InputError("--workers and --scheduler: give one of them")
    if workers is None and scheduler is None:
        return [function(chunk) for chunk in chunks]
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    from dask.distributed import Client, LocalCluster

    cluster = None
    try:
        if scheduler is not None:
            client = Client(scheduler, timeout=10)
        else:
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None
            )
            client = Client(cluster)
    except OSError as exc:
        raise InputError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
    try:
        futures = client.map(function, list(chunks), pure=False)
        return client.gather(futures)
    except OSError as exc:
        raise BrushDesignError(f"the Dask cluster failed: {exc}") from None
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
