"""A typed script: CI runs `mypy --strict` on it, so that the package's annotations and stubs
serve a user whose own code is strictly typed.

    python python/examples/typed.py
"""

import numpy as np

import fullcar
from fullcar import roads


def seat_peak(car: fullcar.Car, speed: float) -> float:
    """The largest seat acceleration over a 5 cm bump, m/s²."""
    run = fullcar.simulate(car, speed=speed, duration=3.0, road=roads.bump(height=0.05))
    return float(np.abs(run.q_ddot["r_dz"]).max())


def main() -> None:
    car = fullcar.Car(m_c=500.0)
    peaks = {speed: seat_peak(car, speed) for speed in (5.0, 10.0, 20.0)}
    run = fullcar.simulate(car, duration=1.0)
    frame = run.to_pandas()
    table = fullcar.sweep(car, "speed", [10.0, 20.0], outputs="peaks")
    ss = fullcar.state_space(car)
    h = fullcar.frf(car, "a_wz", "r_1", [1.0, 2.0])
    modes = fullcar.modes(car)
    rms = fullcar.spectral(car, [10.0, 20.0], road=roads.iso8608(cls="D"))
    psd = fullcar.spectral_psd(car, 20.0, frequencies=[1.0, 10.0])
    print(rms.a_wz_rms.tolist(), psd.shape)
    print(peaks)
    print(len(frame), table.shape, ss, h, len(modes))


if __name__ == "__main__":
    main()
