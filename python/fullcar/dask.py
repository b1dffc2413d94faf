"""Sweeps on a Dask cluster: the values are split into chunks, each chunk's sweep (the batched
kernel, all of a worker's cores) runs on a worker, and the results come back as the same
DataFrame as :func:`fullcar.sweep`, in the order of the values.

    from dask.distributed import Client, LocalCluster
    import fullcar, fullcar.dask

    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        df = fullcar.dask.sweep(client, fullcar.Car(), "speed", speeds, chunk=64)

The same code runs on any cluster a ``Client`` reaches: on Slurm, for instance, with
``dask_jobqueue.SLURMCluster(cores=..., memory=...)`` and ``cluster.scale(jobs=...)`` in place
of the ``LocalCluster``. Workers need fullcar installed (``pip install ./python``), of the
client's version (a chunk on a worker of another version raises ``RuntimeError``).

Before anything is sent, every value and setting is checked here, as :func:`fullcar.sweep`
checks them. A road is scattered to the workers once, not pickled into every chunk (a
measured profile may be large). Each chunk runs on ``threads`` threads, by default 1: the
Dask workers' threads and processes are the parallelism (with one worker process per node of
``n`` cores and ``threads_per_worker=1``, pass ``threads=n``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable, List

if TYPE_CHECKING:
    import pandas

    import fullcar

__all__ = ["sweep", "chunks"]


def chunks(values: List[float], chunk: int) -> List[List[float]]:
    """``values`` in consecutive pieces of at most ``chunk``."""
    from fullcar import _count

    chunk = _count("chunk", chunk)
    return [values[i : i + chunk] for i in range(0, len(values), chunk)]


def _run_chunk(car, name, values, options, road, version):
    # Runs on a worker: the local sweep of one chunk, by the client's version of fullcar.
    import fullcar

    if fullcar.__version__ != version:
        raise RuntimeError(
            f"this Dask worker has fullcar {fullcar.__version__}, the client {version}: "
            "install the same version on every worker"
        )
    return fullcar.sweep(car, name, values, road=road, **options)


def sweep(
    client: Any,
    car: "fullcar.Car",
    name: str,
    values: Iterable[float],
    chunk: int = 64,
    threads: int = 1,
    **options: Any,
) -> "pandas.DataFrame":
    """The sweep of :func:`fullcar.sweep`, its values run in chunks on a Dask cluster.

    Parameters
    ----------
    client : distributed.Client
        The cluster's client.
    car, name, values
        As for :func:`fullcar.sweep`: the car, what is swept and its values.
    chunk : int
        The most values one task runs (default 64): one batched sweep each.
    threads : int
        Threads of each task's sweep (default 1: the workers are the parallelism).
    **options
        Any other keyword of :func:`fullcar.sweep` (``speed``, ``road``, ``outputs``, …); a
        road is scattered to the workers once.

    Returns
    -------
    pandas.DataFrame
        The same frame as ``fullcar.sweep(car, name, values, **options)``, in the order of
        the values.

    Raises
    ------
    ValueError, TypeError
        A bad value or setting, found on the client before any task is sent.
    RuntimeError
        A worker runs another version of fullcar than the client.
    """
    import pandas as pd

    import fullcar

    values = list(values)
    if not values:
        raise ValueError("values is empty: a sweep needs at least one value")
    pieces = chunks(values, chunk)
    options = dict(options, threads=threads)
    road = options.pop("road", None)
    # Checked here before anything is sent: a bad value fails at once, with no task started.
    fullcar.sweep(car, name, values, road=road, _check=True, **options)
    if road is not None:
        road = client.scatter(road, broadcast=True)
    futures = [
        client.submit(_run_chunk, car, name, piece, options, road, fullcar.__version__, pure=False)
        for piece in pieces
    ]
    frames = client.gather(futures)
    return pd.concat(frames, ignore_index=True)
