"""A sweep on a Dask LocalCluster of two worker processes equals the local sweep exactly."""

import numpy as np
import pandas as pd
import pytest

import fullcar
import fullcar.dask

distributed = pytest.importorskip("dask.distributed")


def test_a_dask_sweep_equals_the_local_sweep():
    car = fullcar.Car(m_c=1200)
    d = np.linspace(0.0, 400.0, 40001)
    measured = fullcar.roads.measured(d, 0.01 * np.sin(d), 0.01 * np.cos(d))
    speeds = [3.0 + 0.5 * k for k in range(40)]
    local = fullcar.sweep(car, "speed", speeds, contact="unilateral")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = fullcar.dask.sweep(client, car, "speed", speeds, chunk=7, contact="unilateral")
            params = fullcar.dask.sweep(client, car, "k_wz", [20000.0, 25000.0, 30000.0], chunk=2)
            # A measured road goes to the workers once (scattered), not inside every chunk.
            on_measured = fullcar.dask.sweep(client, car, "speed", speeds[:6], chunk=2, road=measured, threads=2)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    pd.testing.assert_frame_equal(on_measured, fullcar.sweep(car, "speed", speeds[:6], road=measured), check_exact=True)
    pd.testing.assert_frame_equal(params, fullcar.sweep(car, "k_wz", [20000.0, 25000.0, 30000.0]), check_exact=True)


def test_chunks_are_checked():
    assert fullcar.dask.chunks([1.0, 2.0, 3.0], 2) == [[1.0, 2.0], [3.0]]
    with pytest.raises(ValueError, match="chunk=0"):
        fullcar.dask.chunks([1.0], 0)


class _Recorder:
    """A stand-in for a Dask client that runs each task at once and records what it was sent."""

    def __init__(self):
        self.scattered, self.submitted = [], []

    def scatter(self, value, broadcast=False):
        self.scattered.append((value, broadcast))
        return value

    def submit(self, function, *args, pure=True):
        self.submitted.append(args)
        return function(*args)

    def gather(self, results):
        return results


def test_values_are_checked_before_dispatch_and_the_road_scattered_once():
    car = fullcar.Car()
    client = _Recorder()
    with pytest.raises(ValueError, match="m_c"):
        fullcar.dask.sweep(client, car, "m_c", [1000.0, -5.0])
    with pytest.raises(ValueError, match="threads"):
        fullcar.dask.sweep(client, car, "speed", [10.0], threads=0)
    assert client.submitted == [] and client.scattered == [], "nothing sent for a bad sweep"
    road = fullcar.roads.bump(height=0.05)
    df = fullcar.dask.sweep(client, car, "speed", [5.0, 10.0, 15.0], chunk=1, road=road, outputs="peaks")
    assert client.scattered == [(road, True)] and len(client.submitted) == 3
    local = fullcar.sweep(car, "speed", [5.0, 10.0, 15.0], road=road, outputs="peaks", threads=1)
    pd.testing.assert_frame_equal(df, local, check_exact=True)


def test_a_worker_of_another_version_refuses_the_chunk():
    with pytest.raises(RuntimeError, match="version"):
        fullcar.dask._run_chunk(fullcar.Car(), "speed", [10.0], {}, None, "0.0.0-elsewhere")
