"""Sweeps on a Dask cluster: the values are split into chunks, each chunk's sweep (the batched
kernel, all of a worker's cores) runs on a worker, and the results come back as the same
DataFrame as :func:`fullcar.sweep`, in the order of the values.

    from dask.distributed import Client, LocalCluster
    import fullcar, fullcar.dask

    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        df = fullcar.dask.sweep(client, fullcar.Car(), "speed", speeds, chunk=64)

The same code runs on any cluster a ``Client`` reaches: on Slurm, for instance, with
``dask_jobqueue.SLURMCluster(cores=..., memory=...)`` and ``cluster.scale(jobs=...)`` in place
of the ``LocalCluster``. Workers need fullcar installed (``pip install ./python``).
"""

from __future__ import annotations

from typing import Any, Iterable, List

__all__ = ["sweep", "chunks"]


def chunks(values: List[float], chunk: int) -> List[List[float]]:
    """``values`` in consecutive pieces of at most ``chunk``."""
    import numbers

    if isinstance(chunk, bool) or not isinstance(chunk, numbers.Integral) or chunk < 1:
        raise ValueError(f"chunk={chunk!r} is not allowed: a whole number of values, 1 or more")
    chunk = int(chunk)
    return [values[i : i + chunk] for i in range(0, len(values), chunk)]


def _run_chunk(car, name, values, options):
    # Runs on a worker: the local sweep of one chunk.
    import fullcar

    return fullcar.sweep(car, name, values, **options)


def sweep(client: Any, car, name: str, values: Iterable[float], chunk: int = 64, **options):
    """The sweep of :func:`fullcar.sweep` (same ``options``), its values run in chunks of
    ``chunk`` on the workers of the Dask ``client``; returns the same DataFrame, in order."""
    import pandas as pd

    values = [float(v) for v in values]
    if not values:
        raise ValueError("values is empty: a sweep needs at least one value")
    pieces = chunks(values, chunk)
    futures = [client.submit(_run_chunk, car, name, piece, options, pure=False) for piece in pieces]
    frames = client.gather(futures)
    return pd.concat(frames, ignore_index=True)
