"""A sweep on a Dask LocalCluster of two worker processes equals the local sweep exactly."""

import pandas as pd
import pytest

import fullcar
import fullcar.dask

distributed = pytest.importorskip("dask.distributed")


def test_a_dask_sweep_equals_the_local_sweep():
    car = fullcar.Car(m_c=1200)
    speeds = [3.0 + 0.5 * k for k in range(40)]
    local = fullcar.sweep(car, "speed", speeds, contact="unilateral")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = fullcar.dask.sweep(client, car, "speed", speeds, chunk=7, contact="unilateral")
            params = fullcar.dask.sweep(client, car, "k_wz", [20000.0, 25000.0, 30000.0], chunk=2)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    pd.testing.assert_frame_equal(params, fullcar.sweep(car, "k_wz", [20000.0, 25000.0, 30000.0]), check_exact=True)


def test_chunks_are_checked():
    assert fullcar.dask.chunks([1.0, 2.0, 3.0], 2) == [[1.0, 2.0], [3.0]]
    with pytest.raises(ValueError, match="chunk=0"):
        fullcar.dask.chunks([1.0], 0)
