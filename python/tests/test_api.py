"""The Python API: cars, results, roads, modes, pickling, the GIL, and errors that name the
bad value without crashing the interpreter."""

import math
import pickle
import threading
import time

import numpy as np
import pytest

import fullcar
from fullcar import roads


def test_a_car_has_the_papers_parameters_and_changes_them():
    car = fullcar.Car()
    assert car.params["m_c"] == 2000.0 and car.params["h"] == 0.5
    light = car.with_(m_c=500, k_wz=30000)
    assert light.params["m_c"] == 500.0
    assert all(light.params[f"k_w{i}z"] == 30000.0 for i in range(1, 5))
    assert car.params["m_c"] == 2000.0, "with_ leaves the original alone"
    # A group first, then a single corner, whatever the order given.
    mixed = fullcar.Car(k_w1z=2000, k_wz=1000)
    assert mixed.params["k_w1z"] == 2000.0 and mixed.params["k_w2z"] == 1000.0
    # The loads carry the body, the seat and the four wheels: 2000 + 100 + 4 × 45 kg.
    assert sum(car.static_tyre_loads()) == pytest.approx(2280 * 9.80665, rel=1e-9)


def test_a_car_round_trips_through_toml_and_pickle(tmp_path):
    car = fullcar.Car(m_c=750, contact="unilateral", k_wz_stop_front=2e5, damper_w1z=[(-1, -800), (0, 0), (1, 2000)],
                      stop_wz_rear=[(-0.2, -3e4), (-0.08, 0), (0.1, 0), (0.15, 5e3)])
    assert car.settings["stop_w4z"] == [(-0.2, -3e4), (-0.08, 0), (0.1, 0), (0.15, 5e3)]
    path = tmp_path / "car.toml"
    path.write_text(car.to_toml())
    assert fullcar.Car.from_toml(str(path)) == car
    again = pickle.loads(pickle.dumps(car))
    assert again == car and again.contact == "unilateral"


def test_a_result_holds_arrays_by_name_and_the_metrics():
    run = fullcar.simulate(fullcar.Car(), speed=20.0, duration=2.0)
    assert len(run) == 2001 and run.t[-1] == 2.0
    assert set(run.q) == set(fullcar.COORDINATES) == set(run.q_ddot)
    assert run.r.shape == (2001, 4) and run.tyre_force.shape == (2001, 4)
    np.testing.assert_array_equal(run.x, 20.0 * run.t)
    frame = run.to_pandas()
    assert frame.index.name == "t" and np.array_equal(frame.index, run.t)
    assert list(frame.columns[:5]) == ["x", "r_1", "r_2", "r_3", "r_4"]
    units = frame.attrs["units"]
    assert (units["t"], units["r_dz_ddot"], units["theta_cx"], units["tyre_load_w1"]) == ("s", "m/s²", "rad", "N")
    assert set(units) == set(run.columns), "every column has its unit"
    swept = fullcar.sweep(fullcar.Car(), "k_wz", [2e4], outputs="peaks")
    assert swept.attrs["units"]["k_wz"] == "N/m" and swept.attrs["units"]["max_abs_r_dz"] == "m"
    assert run.metrics["max_abs_r_dz_ddot"] == np.abs(run.q_ddot["r_dz"]).max()
    assert 0 < run.metrics["a_wz_rms"] < 10


def test_every_road_runs():
    profile = roads.measured([0.0, 10.0, 20.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.0])
    for road in [roads.paper_sine(amplitude=0.05, lambda_=2.5), roads.bump(height=0.08, side="left"),
                 roads.step(height=-0.03), roads.pothole(depth=0.04), roads.iso8608(cls="C", seed=7), profile]:
        run = fullcar.simulate(fullcar.Car(), speed=10.0, duration=1.0, road=road)
        assert np.isfinite(run.data).all(), road.kind
    # The sine's lags follow λ: wheel 2 meets the road λ/2 after wheel 1.
    run = fullcar.simulate(fullcar.Car(), speed=10.0, duration=1.0, road=roads.paper_sine(lambda_=2.5))
    first = lambda w: run.t[np.argmax(run.r[:, w] != 0)]  # noqa: E731
    assert first(1) - first(0) == pytest.approx(1.25 / 10.0, abs=2e-3)


def test_modes_and_frf():
    frame = fullcar.modes(fullcar.Car())
    hop = frame[frame.label.str.startswith("wheel hop") & (frame.kind == "undamped")]
    assert sorted(p.split()[2] for p in hop.label) == ["bounce", "pitch", "roll", "warp"]
    h = fullcar.frf(fullcar.Car(), "tyre_load_w1", "r_1", [1.0, 10.0])
    assert h.response.shape == (1, 1, 2) and h.response.dtype == complex
    assert np.all(np.abs(h.response) > 0) and h.outputs == ["tyre_load_w1"] and len(repr(h)) < 100


def test_a_sweep_releases_the_gil():
    # While a sweep computes, another Python thread keeps running.
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    try:
        before = len(ticks)
        fullcar.sweep(fullcar.Car(), "speed", np.arange(3.0, 50.0, 0.5), duration=20.0)
        during = len(ticks) - before
    finally:
        stop.set()
        thread.join()
    assert during > 20, f"the other thread ran {during} times during the sweep"


@pytest.mark.parametrize(
    "call, error, words",
    [
        (lambda: fullcar.Car(m_c=-1), ValueError, "m_c = -1"),
        (lambda: fullcar.Car(m_c="heavy"), TypeError, "m_c"),
        (lambda: fullcar.Car(k_wz_typo=1), ValueError, "k_wz_typo"),
        (lambda: fullcar.Car(contact="sticky"), ValueError, "sticky"),
        (lambda: fullcar.Car(m_c=math.nan), ValueError, "m_c"),
        (lambda: fullcar.Car.from_toml("/nonexistent/car.toml"), OSError, "car.toml"),
        (lambda: fullcar.simulate(fullcar.Car(), dt=-1), ValueError, "dt=-1"),
        (lambda: fullcar.simulate(fullcar.Car(), speed=1e300), ValueError, "speed=1e300"),
        (lambda: fullcar.simulate(fullcar.Car(), method="leapfrog"), ValueError, "leapfrog"),
        (lambda: fullcar.simulate(fullcar.Car(), road=roads.bump(height=50)), ValueError, "height"),
        (lambda: fullcar.simulate(fullcar.Car(), speed="fast"), TypeError, "speed"),
        (lambda: fullcar.sweep(fullcar.Car(), "m_q", [1.0]), ValueError, "m_q"),
        (lambda: fullcar.sweep(fullcar.Car(), "speed", []), ValueError, "no values"),
        (lambda: fullcar.frf(fullcar.Car(), "r_dz_acc"), ValueError, "r_dz_acc"),
        (lambda: fullcar.frf(fullcar.Car(), inputs="wheel9"), ValueError, "r_1, r_2, r_3, r_4"),
        (lambda: fullcar.frf(fullcar.Car(), freqs=[-1.0]), ValueError, "-1"),
        (lambda: fullcar.spectral(fullcar.Car(control="skyhook")), ValueError, "skyhook semi-active dampers"),
        (lambda: fullcar.spectral(fullcar.Car(), road=roads.bump()), ValueError, "bump is not a random road"),
        (lambda: fullcar.spectral(fullcar.Car(), -1.0), ValueError, "speed=-1"),
        (lambda: fullcar.spectral(fullcar.Car(), "fast"), TypeError, "speed"),
        (lambda: fullcar.spectral(fullcar.Car(), []), ValueError, "speed=[]"),
        (lambda: fullcar.spectral_psd(fullcar.Car(), frequencies=[0.0]), ValueError, "0 Hz"),
        # One range for every list of frequencies, the core's: the same words from both.
        (lambda: fullcar.spectral_psd(fullcar.Car(), frequencies=[1.0, 2e6]),
         ValueError, "a frequency of 2000000 Hz is not allowed: frequencies must be from 1e-6 to 1e6 Hz"),
        (lambda: fullcar.frf(fullcar.Car(), freqs=[1.0, 2e6]),
         ValueError, "a frequency of 2000000 Hz is not allowed: frequencies must be from 1e-6 to 1e6 Hz"),
        (lambda: roads.measured([0, 1], [0], [0, 0]) and fullcar.simulate(fullcar.Car(), road=roads.measured([0, 1], [0], [0, 0])), ValueError, "heights"),
    ],
)
def test_bad_arguments_raise_with_the_name(call, error, words):
    with pytest.raises(error) as raised:
        call()
    assert words in str(raised.value)


def test_settings_combine_as_in_files_and_controls_are_first_class():
    # One rule in every face: a group before a single corner, whatever the order given; the
    # same car as the parameter file with the same lines.
    keywords = fullcar.Car(control="hybrid", alpha_w1z=0.2, alpha_wz=0.8)
    text = 'control = "hybrid"\nalpha_w1z = 0.2\nalpha_wz = 0.8\n'
    assert keywords == fullcar.Car.from_toml_string(text)
    assert keywords.settings["alpha_w1z"] == 0.2 and keywords.settings["alpha_w2z"] == 0.8
    # A gain does not choose a control, and one that would not act is refused.
    with pytest.raises(ValueError, match="lqr_travel does not act"):
        fullcar.Car(lqr_travel=400.0)
    with pytest.raises(TypeError, match="bool"):
        fullcar.Car(m_c=True)
    with pytest.raises(TypeError, match="`m_c` must be a number"):
        fullcar.Car(m_c="500")
    # A gain survives the file and pickling (so every Dask worker gets it) and acts.
    sky = fullcar.Car(control="skyhook", c_wz_hook=5000.0)
    again = pickle.loads(pickle.dumps(sky))
    assert again == sky and again.control == "skyhook" and again.settings["c_w3z_hook"] == 5000.0
    assert "control='skyhook'" in repr(sky) and "c_w1z_hook=5000.0" in repr(sky)
    runs = [fullcar.simulate(c, duration=1.0) for c in (sky, again, fullcar.Car(control="skyhook"))]
    np.testing.assert_array_equal(runs[0].data, runs[1].data)
    assert not np.array_equal(runs[0].data, runs[2].data), "the gain acts"
    assert runs[0].metrics["actuator_force_peak_w1"] > 0


def test_an_lqr_car_is_described_by_its_closed_loop():
    passive, active = fullcar.Car(), fullcar.Car(control="lqr")
    a_passive = passive.state_space().A
    a_active = active.state_space().A
    assert not np.allclose(a_passive, a_active), "the loop is closed"
    # The closed loop is stable apart from the lateral drift's double zero.
    assert np.sort(np.linalg.eigvals(a_active).real)[-3] < 0
    run = fullcar.simulate(active, duration=1.0)
    assert run.metrics["actuator_force_rms_w1"] > 0
    assert fullcar.simulate(passive, duration=1.0, control="lqr").metrics == run.metrics
    # A semi-active car has no linear model of its own: the passive one, with a warning.
    with pytest.warns(UserWarning, match="leaves out: skyhook semi-active dampers"):
        fullcar.modes(fullcar.Car(control="skyhook"))


def test_a_state_space_pickles_copies_and_converts_with_its_names():
    import copy

    ss = fullcar.Car(m_c=750).state_space()
    for again in (pickle.loads(pickle.dumps(ss)), copy.copy(ss), copy.deepcopy(ss)):
        assert type(again) is fullcar.StateSpace
        assert all(np.array_equal(a, b) for a, b in zip(again, ss))
        assert (again.states, again.inputs, again.outputs) == (ss.states, ss.inputs, ss.outputs)
        assert np.array_equal(again.M, ss.M) and again.coordinates == ss.coordinates
    deep = copy.deepcopy(ss)
    deep.A[0, 0] = 123.0
    assert ss.A[0, 0] != 123.0, "a deep copy holds its own arrays"
    scipy_ss = ss.to_scipy()
    assert np.array_equal(scipy_ss.A, ss.A) and np.array_equal(scipy_ss.D, ss.D)
    sys = ss.to_control()
    assert np.array_equal(sys.A, ss.A) and np.array_equal(sys.C, ss.C)
    assert (sys.state_labels, sys.input_labels, sys.output_labels) == (ss.states, ss.inputs, ss.outputs)


def test_a_car_is_hashable_and_its_parameters_read_only():
    a, b = fullcar.Car(m_c=500), fullcar.Car(m_c=500.0)
    assert a == b and hash(a) == hash(b)
    assert len({a, b, fullcar.Car()}) == 2
    with pytest.raises(TypeError):
        a.params["m_c"] = 1.0
    assert a.params["m_c"] == 500.0


def test_values_keep_their_types_and_groups_may_be_one_string():
    car = fullcar.Car()
    # A road setting of the wrong kind is refused when the road is made, with the TypeError
    # Car gives; a numpy number is a number.
    for bad in [lambda: roads.bump(height="0.05"), lambda: roads.bump(height=True),
                lambda: roads.iso8608(seed=3.5), lambda: roads.bump(side=1),
                lambda: roads.iso8608(cls=3)]:
        with pytest.raises(TypeError, match="must be a"):
            bad()
    with pytest.raises(TypeError, match="`height` must be a number"):
        roads.bump(height="0.05")
    fine = fullcar.simulate(car, road=roads.bump(height=np.float64(0.05)), duration=0.1)
    same = fullcar.simulate(car, road=roads.bump(height=0.05), duration=0.1)
    assert np.array_equal(fine.data, same.data)
    seeded = fullcar.simulate(car, road=roads.iso8608(seed=np.int64(3)), duration=0.1)
    assert np.array_equal(seeded.data, fullcar.simulate(car, road=roads.iso8608(seed=3), duration=0.1).data)
    # A road named by a string is not a road: a TypeError that says what is.
    with pytest.raises(TypeError, match="fullcar.roads"):
        fullcar.simulate(car, road="bump")
    # One group, or several comma-separated, as a string.
    one = fullcar.sweep(car, "speed", [10.0], outputs="peaks")
    assert list(one.columns) == list(fullcar.sweep(car, "speed", [10.0], outputs=["peaks"]).columns)
    two = fullcar.sweep(car, "speed", [10.0], outputs="peaks, comfort")
    assert "a_wz_rms" in two.columns
    with pytest.raises(ValueError, match="lambda_"):
        fullcar.modes(car, lambda_=-1)
    with pytest.raises(TypeError, match="lambda_"):
        fullcar.modes(car, lambda_="5")
    with pytest.warns(DeprecationWarning):
        old = fullcar.modes(car, lam=4.0)
    assert old.equals(fullcar.modes(car, lambda_=4.0))
    damped = fullcar.modes(car).query("kind == 'damped'")
    assert all(isinstance(e, complex) for e in damped["eigenvalue"])
    from fullcar.dask import chunks

    assert chunks([1.0, 2.0, 3.0], np.int64(2)) == [[1.0, 2.0], [3.0]]


def test_results_and_roads_print_short_and_compare_as_objects():
    run = fullcar.simulate(fullcar.Car(), duration=1.0)
    text = repr(run)
    assert len(text) < 200 and "1001 samples" in text, text
    other = fullcar.simulate(fullcar.Car(), duration=1.0)
    assert run == run and run != other, "compared as objects, not array by array"
    d = np.linspace(0.0, 1000.0, 10**6)
    road = roads.measured(d, np.zeros_like(d), np.zeros_like(d))
    text = repr(road)
    assert len(text) < 200 and "1000000 samples" in text, text


@pytest.mark.parametrize("name, values", [("speed", [3.0 + 0.1 * k for k in range(471)]), ("k_wz", [2e4 + 1e3 * k for k in range(40)])])
def test_ctrl_c_stops_a_sweep_within_a_fraction_of_a_second(name, values):
    # Each sweep takes several seconds (runs of 60 s): a SIGINT after 0.3 s must raise
    # KeyboardInterrupt well before the sweep could have ended, the work given up.
    import os
    import signal

    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            fullcar.sweep(fullcar.Car(control="skyhook"), name, values, duration=60.0)
    finally:
        timer.cancel()
    elapsed = time.perf_counter() - start
    assert elapsed < 1.0, f"interrupted after {elapsed:.2f} s"
    # The next call runs as usual.
    assert fullcar.sweep(fullcar.Car(), "speed", [10.0], outputs="peaks").shape == (1, 29)


def test_ctrl_c_stops_a_long_simulate_within_a_fraction_of_a_second():
    # A skyhook run over 600 s of a class D road at 5 m/s takes about 3.5 s here (176 000
    # switches): a SIGINT after 0.3 s must raise KeyboardInterrupt well before it could end.
    import os
    import signal

    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            fullcar.simulate(fullcar.Car(control="skyhook"), speed=5.0, duration=600.0,
                             road=roads.iso8608(cls="D", seed=1))
    finally:
        timer.cancel()
    elapsed = time.perf_counter() - start
    assert elapsed < 1.0, f"interrupted after {elapsed:.2f} s"
    assert len(fullcar.simulate(fullcar.Car(), duration=0.1)) == 101


def test_a_sweep_runs_on_the_threads_asked_for_with_the_same_result():
    speeds = [5.0 + k for k in range(20)]
    every = fullcar.sweep(fullcar.Car(), "speed", speeds, outputs="peaks")
    for threads in (1, np.int64(3)):
        pd_equal = fullcar.sweep(fullcar.Car(), "speed", speeds, outputs="peaks", threads=threads)
        assert pd_equal.equals(every)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="threads"):
            fullcar.sweep(fullcar.Car(), "speed", speeds, threads=bad)


def test_a_result_has_time_inputs_states_and_outputs_as_python_control_lays_them_out():
    run = fullcar.simulate(fullcar.Car(), duration=0.5)
    n = len(run)
    assert run.time is run.t
    assert run.inputs.shape == (4, n) and np.array_equal(run.inputs[2], run.r[:, 2])
    ss = fullcar.Car().state_space()
    assert run.state_labels == ss.states and run.states.shape == (28, n)
    assert np.array_equal(run.states[ss.states.index("theta_cx_dot")], run.q_dot["theta_cx"])
    labels = run.output_labels
    assert "r_dz_ddot" in labels and "a_wz" in labels and "tyre_load_w4" in labels
    assert not set(labels) & set(run.state_labels + run.input_labels + ["t", "x"])
    assert run.outputs.shape == (len(labels), n)
    assert np.array_equal(run.outputs[labels.index("a_wy")], run.a_w["a_wy"])


def test_wheels_are_named_one_way():
    # Everything of a wheel ends in w1..w4 (as the paper's r_w1z); the road under a wheel is
    # the paper's r_1..r_4, also the state space's inputs and frf's.
    import re

    run = fullcar.simulate(fullcar.Car(contact="unilateral"), duration=0.2)
    names = list(run.columns) + list(run.metrics)
    wheel_names = [n for n in names if re.search(r"(load|force|deflection|airborne|lift_offs|stop)", n)]
    assert wheel_names
    for name in wheel_names:
        if "seat" in name or name == "leaves_road":
            continue
        assert re.search(r"_w[1-4](_|$)", name), name
    assert run.input_labels == fullcar.state_space(fullcar.Car()).inputs == ["r_1", "r_2", "r_3", "r_4"]
    assert fullcar.frf(fullcar.Car(), "a_wz", "r_2", [1.0]).inputs == ["r_2"]
    with pytest.warns(DeprecationWarning, match="'wheel2' is now named 'r_2'"):
        old = fullcar.frf(fullcar.Car(), "a_wz", "wheel2", [1.0])
    np.testing.assert_array_equal(old.response, fullcar.frf(fullcar.Car(), "a_wz", "r_2", [1.0]).response)


def test_road_docstrings_give_the_cores_defaults():
    # Each "(default X)" a road function's docstring gives is the core's default, read from
    # the road file `fullcar road` would write (one source of truth for the defaults).
    import inspect
    import re
    import tomllib

    kinds = {roads.paper_sine: "paper-sine", roads.bump: "bump", roads.step: "step",
             roads.pothole: "pothole", roads.iso8608: "iso8608"}
    checked = 0
    for function, kind in kinds.items():
        defaults = tomllib.loads(fullcar._fullcar.road_defaults(kind))
        doc = inspect.getdoc(function)
        for names, text in re.findall(r"^(\w[\w, ]*) : [^\n]*\n((?:    [^\n]*\n?)+)", doc, re.M):
            match = re.search(r"\(default (?:``)?\"?([-\w.]+)\"?", text)
            if not match:
                continue
            name = {"lambda_": "lambda", "cls": "class"}.get(names.split(",")[0], names.split(",")[0])
            if name not in defaults:
                continue
            core = defaults[name]
            given = match.group(1)
            if isinstance(core, str):
                assert given == core, (kind, name, given, core)
            else:
                assert float(given) == float(core), (kind, name, given, core)
            checked += 1
    assert checked >= 15, checked


def test_the_bindings_examples_run():
    # The docstrings of the compiled module (Car's) are doctests too.
    import doctest

    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner()
    tests = finder.find(fullcar._fullcar, extraglobs={"Car": fullcar.Car})
    # The finder does not look into static methods.
    tests += finder.find(fullcar.Car.from_toml_string, "Car.from_toml_string", globs={"Car": fullcar.Car})
    for test in tests:
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0 and result.attempted >= 5, result


def test_results_go_to_xarray_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    run = fullcar.simulate(fullcar.Car(), duration=0.5)
    ds = run.to_xarray()
    np.testing.assert_array_equal(ds["t"].values, run.t)
    np.testing.assert_array_equal(ds["r_dz_ddot"].values, run.q_ddot["r_dz"])
    frame = run.to_pandas()
    assert {name: ds[name].attrs["units"] for name in frame.attrs["units"]} == frame.attrs["units"]
    assert ds.attrs["vdv_z"] == run.metrics["vdv_z"] and ds.attrs["events"] == 0
    axes = run.plot(["r_dz_ddot", "tyre_load_w3"])
    assert len(axes) == 2 and axes[1].get_ylabel() == "tyre_load_w3 (N)"
    np.testing.assert_array_equal(axes[1].lines[0].get_ydata(), run.tyre_load[:, 2])
    with pytest.raises(ValueError, match="'r_dz_acc' is not a column"):
        run.plot("r_dz_acc")
    import matplotlib.pyplot as plt

    plt.close("all")


def test_every_public_object_pickles():
    # What a user may hand to Dask, joblib or multiprocessing comes back the same.
    car = fullcar.Car(m_c=500.0, contact="unilateral", control="skyhook")
    run = fullcar.simulate(car, duration=0.3, road=roads.bump(height=0.08))
    h = fullcar.frf(fullcar.Car(), ["a_wz", "tyre_load_w1"], ["r_1", "paper-road"], [1.0, 3.0], speed=10.0)
    d = np.linspace(0.0, 10.0, 11)
    road_list = [roads.paper_sine(amplitude=0.05), roads.bump(height=0.08, side="left"), roads.step(height=-0.03),
                 roads.pothole(depth=0.04), roads.iso8608(cls="C", seed=7), roads.measured(d, 0.01 * d, -0.01 * d)]
    for obj in [car, *road_list]:
        assert pickle.loads(pickle.dumps(obj)) == obj, obj
    again = pickle.loads(pickle.dumps(run))
    np.testing.assert_array_equal(again.data, run.data)
    assert (again.columns, again.metrics, again.events) == (run.columns, run.metrics, run.events)
    np.testing.assert_array_equal(again.q["r_dz"], run.q["r_dz"])
    back = pickle.loads(pickle.dumps(h))
    np.testing.assert_array_equal(back.response, h.response)
    assert (back.outputs, back.inputs, back.hz) == (h.outputs, h.inputs, h.hz)
    ss = pickle.loads(pickle.dumps(fullcar.state_space(car.with_(contact="linear", control="passive"))))
    assert ss.inputs == ["r_1", "r_2", "r_3", "r_4"]
    for frame in [fullcar.sweep(fullcar.Car(), "speed", [10.0, 20.0], outputs="peaks"), fullcar.modes(fullcar.Car()),
                  fullcar.parameters(), run.to_pandas(), fullcar.spectral(fullcar.Car()), fullcar.spectral_psd(fullcar.Car())]:
        assert pickle.loads(pickle.dumps(frame)).equals(frame)


def test_anti_roll_bars_act_through_every_face():
    # A bar given as a keyword, in a parameter file or by pickling is the same car, and it
    # stiffens the roll mode; none (the default) is the paper's car.
    barred = fullcar.Car(k_arb_front=20000.0, k_arb_rear=20000.0)
    assert barred.params["k_arb_front"] == 20000.0 and fullcar.Car().params["k_arb_rear"] == 0.0
    assert fullcar.Car.from_toml_string(barred.to_toml()) == barred
    assert pickle.loads(pickle.dumps(barred)) == barred
    def roll(car):
        frame = fullcar.modes(car)
        undamped = frame[frame.kind == "undamped"]
        return float(undamped[undamped.label.str.startswith("body roll")].frequency_hz.iloc[0])
    assert roll(barred) > 1.3 * roll(fullcar.Car())
    np.testing.assert_array_equal(fullcar.simulate(fullcar.Car(k_arb_front=0.0), duration=1.0).data,
                                  fullcar.simulate(fullcar.Car(), duration=1.0).data)
    with pytest.raises(ValueError, match="k_arb_front"):
        fullcar.Car(k_arb_front=-1.0)


def test_axle_groups_set_one_axles_two_corners():
    car = fullcar.Car(k_wz=20000.0, k_wz_front=30000.0, k_w2z=31000.0, c_wz_rear=1500.0)
    assert [car.params[f"k_w{i}z"] for i in range(1, 5)] == [30000.0, 31000.0, 20000.0, 20000.0]
    assert [car.params[f"c_w{i}z"] for i in range(1, 5)] == [1000.0, 1000.0, 1500.0, 1500.0]
    sky = fullcar.Car(control="skyhook", c_wz_hook_rear=5000.0)
    hooks = {k: v for k, v in sky.settings.items() if k.endswith("_hook")}
    assert hooks == {"c_w3z_hook": 5000.0, "c_w4z_hook": 5000.0}
    frame = fullcar.sweep(fullcar.Car(), "k_wz_rear", [20000.0, 30000.0], outputs="peaks")
    assert list(frame["k_wz_rear"]) == [20000.0, 30000.0]
