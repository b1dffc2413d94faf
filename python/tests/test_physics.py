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


def test_spectral_is_the_integral_of_the_state_space_response_over_the_road_psd():
    # ISO 8608 class C, tracks independent (correlation 0): each track's displacement PSD
    # Gd(n) = 256e-6 m³ (n / 0.1)^-2 over 0.01-10 cycles/m, in time Gd(f/v)/v. The rear wheel
    # meets its track (a + b)/v after the front, so an output's PSD is
    # Σ_tracks |H_front + H_rear e^(-iω(a+b)/v)|² Gd(f/v)/v, with H = C (iωI − A)⁻¹ B from the
    # state space, integrated here by the trapezoid rule in ln f on 20 000 log-spaced
    # frequencies. Its error falls as the step squared (measured: 4e-9 at 15 000 points, 1e-10
    # at 60 000), so 1e-7 is 25 times what this grid leaves; spectral()'s own is below 1e-10.
    car = fullcar.Car()
    v = 20.0
    ss = car.state_space()
    A, B, C, _ = ss
    wheelbase = car.params["a"] + car.params["b"]
    f = np.geomspace(v * 0.01, v * 10.0, 20_000)
    s = 2j * np.pi * f
    names = ["r_dz", "theta_cx", "theta_cy", "r_w1z", "r_dy"]
    rows = [ss.outputs.index(n) for n in names]
    x = np.linalg.solve(s[:, None, None] * np.eye(len(A)) - A, np.broadcast_to(B, (len(f),) + B.shape))
    h = np.einsum("ij,fjk->fik", C[rows], x)
    delay = np.exp(-s * wheelbase / v)[:, None]
    track = 256e-6 * (f / v / 0.1) ** -2 / v
    psd = (np.abs(h[:, :, 0] + h[:, :, 2] * delay) ** 2 + np.abs(h[:, :, 1] + h[:, :, 3] * delay) ** 2) * track[:, None]
    log_f = np.log(f)
    variance = np.sum(0.5 * (psd[1:] * f[1:, None] + psd[:-1] * f[:-1, None]) * np.diff(log_f)[:, None], axis=0)
    ours = fullcar.spectral(car, v)
    for name, var in zip(names, variance):
        got = float(ours[f"{name}_rms"].iloc[0])
        assert abs(got - np.sqrt(var)) <= 1e-7 * np.sqrt(var), (name, got, np.sqrt(var))
    # The PSDs themselves, at grid frequencies near 0.5, 1.3, 9 and 40 Hz, to the solves'
    # rounding.
    k = [int(np.argmin(abs(f - x))) for x in [0.5, 1.3, 9.0, 40.0]]
    own = fullcar.spectral_psd(car, v, frequencies=[float(f[i]) for i in k])
    for i, name in enumerate(names):
        np.testing.assert_allclose(own[f"{name}_psd"].to_numpy(), psd[k, i], rtol=1e-9, err_msg=name)
