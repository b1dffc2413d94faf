"""The run against scipy: `simulate` of the 20 m/s paper run equals `scipy.signal.lsim` on
`car.state_space()` with the same input (linear between samples, as the exact method holds it),
from rest. Both are exact for that input; they differ by rounding in their exponentials, 1e-9
of each signal's peak allowed."""

import numpy as np
import scipy.signal

import fullcar


def test_simulate_equals_lsim_on_the_state_space():
    car = fullcar.Car()
    run = fullcar.simulate(car, speed=20.0, duration=6.25, dt=1e-3)
    ss = car.state_space()
    A, B, C, D = ss
    system = scipy.signal.StateSpace(A, B, C, D)
    _, y, _ = scipy.signal.lsim(system, U=run.r, T=run.t, interp=True)
    for k, name in enumerate(ss.outputs):
        if name.endswith("_ddot"):
            ours = run.q_ddot[name[: -len("_ddot")]]
        elif name.endswith("_dot"):
            ours = run.q_dot[name[: -len("_dot")]]
        else:
            ours = run.q[name]
        peak = max(np.abs(ours).max(), 1e-30)
        assert np.abs(ours - y[:, k]).max() <= 1e-9 * peak, name


def test_the_state_space_is_the_equations_of_motion():
    # A = [0 I; −M⁻¹K −M⁻¹C], B = [0; M⁻¹F] from the exported M, C, K, F.
    ss = fullcar.Car(m_c=800).state_space()
    m_inv = np.diag(1.0 / np.diag(ss.M))
    n = len(ss.coordinates)
    np.testing.assert_allclose(ss.A[n:, :n], -m_inv @ ss.K, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ss.A[n:, n:], -m_inv @ ss.C_q, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ss.B[n:], m_inv @ ss.F, rtol=1e-12, atol=1e-12)
    assert ss.inputs == ["r_1", "r_2", "r_3", "r_4"]


def test_frf_is_the_state_space_transfer_function():
    # H(s) = C (sI − A)⁻¹ B + D at s = 2πif, row r_dz_ddot, column wheel 1.
    car = fullcar.Car()
    ss = car.state_space()
    freqs = [0.5, 1.0, 3.0, 10.0]
    names = ["r_dz_ddot", "theta_cx", "r_w3z_dot"]
    ours = fullcar.frf(car, names, ["r_1", "r_2", "r_3", "r_4"], freqs)
    assert ours.response.shape == (3, 4, 4) and list(ours.frequencies) == freqs
    in_rad = fullcar.frf(car, names, ["r_1", "r_2", "r_3", "r_4"], 2 * np.pi * np.array(freqs), hz=False)
    np.testing.assert_array_equal(in_rad.response, ours.response)
    np.testing.assert_allclose(in_rad.omega, ours.omega, rtol=1e-15)
    for i, name in enumerate(names):
        k = ss.outputs.index(name)
        for wheel in range(4):
            for f, h in zip(freqs, ours.response[i, wheel]):
                s = 2j * np.pi * f
                direct = ss.C[k] @ np.linalg.solve(s * np.eye(len(ss.A)) - ss.A, ss.B[:, wheel]) + ss.D[k, wheel]
                assert abs(h - direct) <= 1e-9 * abs(direct)
    np.testing.assert_array_equal(ours("theta_cx", "r_2"), ours.response[1, 1])
