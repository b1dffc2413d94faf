"""Overhead of the Python face against the command line: the 471-speed sweep (every output)
and one paper run, best of several, on this machine. Run after `pip install ./python` with the
release binary built: python python/benchmarks/bench.py [path/to/fullcar]."""

import os
import subprocess
import sys
import time

import numpy as np

import fullcar


def best(f, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times), float(np.median(times))


binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/fullcar"
car = fullcar.Car()
speeds = np.round(np.arange(3.0, 50.0 + 1e-9, 0.1), 1)
py_sweep = best(lambda: fullcar.sweep(car, "speed", speeds), 7)
cli_sweep = best(
    lambda: subprocess.run([binary, "sweep", "--param", "speed", "--from", "3", "--to", "50", "--step", "0.1"],
                           check=True, capture_output=True),
    7,
)
run = best(lambda: fullcar.simulate(car), 30)
short = fullcar.Car()
loop = best(lambda: [fullcar.simulate(short, duration=0.5) for _ in range(1000)], 3)
print(f"cores: {os.cpu_count()}")
print(f"471-speed sweep, every output: Python best {py_sweep[0]*1e3:.0f} ms (median {py_sweep[1]*1e3:.0f}), "
      f"CLI best {cli_sweep[0]*1e3:.0f} ms (median {cli_sweep[1]*1e3:.0f}, process start included)")
print(f"one paper run (6,251 samples, metrics, DataFrame-ready arrays): best {run[0]*1e3:.2f} ms, median {run[1]*1e3:.2f} ms")
print(f"1000 short runs (0.5 s, 501 samples each) in a loop: best {loop[0]:.2f} s, median {loop[1]:.2f} s "
      f"(the core's own: cargo bench -p fullcar --bench simulate short_run_as_python_gets_it, times 1000)")
