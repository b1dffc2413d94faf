"""Python results against the command line's files for the same runs, to the last printed
digit (both print shortest round-trip floats, so equal doubles print equal text)."""

import subprocess

import numpy as np
import pandas as pd

import fullcar


def read_csv(path):
    # Python's own float() parses shortest round-trip text exactly; pandas' parsers need not.
    # The matrices file has text columns too; those stay text.
    frame = pd.read_csv(path, dtype=str)
    for column in frame.columns:
        try:
            frame[column] = [float(v) for v in frame[column]]
        except ValueError:
            pass
    return frame


def test_a_run_equals_the_cli_csv(tmp_path, fullcar_bin):
    out = tmp_path / "run.csv"
    subprocess.run([fullcar_bin, "simulate", "--set", "m_c=500", "--speed", "15", "--out", out], check=True, capture_output=True)
    cli = read_csv(out)
    py = fullcar.simulate(fullcar.Car(m_c=500), speed=15.0).to_pandas().reset_index()
    assert list(py.columns) == list(cli.columns)
    assert py.shape == cli.shape
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())


def test_a_unilateral_run_on_a_bump_equals_the_cli_csv(tmp_path, fullcar_bin):
    out = tmp_path / "run.csv"
    subprocess.run(
        [fullcar_bin, "simulate", "--contact", "unilateral", "--road", "bump", "--road-set", "height=0.15",
         "--road-set", "side=left", "--speed", "10", "--duration", "3", "--out", out],
        check=True, capture_output=True,
    )
    cli = read_csv(out)
    run = fullcar.simulate(fullcar.Car(), speed=10.0, duration=3.0, contact="unilateral",
                           road=fullcar.roads.bump(height=0.15, side="left"))
    np.testing.assert_array_equal(run.to_pandas().reset_index().to_numpy(), cli.to_numpy())
    assert run.events > 0


def test_a_speed_sweep_equals_the_cli_sweep_csv(tmp_path, fullcar_bin):
    out = tmp_path / "sweep.csv"
    subprocess.run([fullcar_bin, "sweep", "--param", "speed", "--from", "3", "--to", "50", "--step", "0.5", "--out", out],
                   check=True, capture_output=True)
    cli = read_csv(out)
    speeds = cli["speed"].tolist()
    py = fullcar.sweep(fullcar.Car(), "speed", speeds)
    assert list(py.columns) == list(cli.columns)
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())


def test_a_parameter_sweep_over_a_random_road_equals_the_cli(tmp_path, fullcar_bin):
    out = tmp_path / "sweep.csv"
    subprocess.run([fullcar_bin, "sweep", "--param", "k_wz", "--values", "20000,30000", "--road", "iso8608",
                    "--road-set", "class=D", "--seed", "3", "--duration", "4", "--out", out],
                   check=True, capture_output=True)
    cli = read_csv(out)
    py = fullcar.sweep(fullcar.Car(), "k_wz", [20000, 30000], duration=4.0, road=fullcar.roads.iso8608(cls="D", seed=3))
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())


def test_an_isotropic_road_equals_the_cli(tmp_path, fullcar_bin):
    out = tmp_path / "iso.csv"
    subprocess.run([fullcar_bin, "sweep", "--param", "k_wz", "--values", "20000,30000", "--road", "iso8608",
                    "--road-set", "coherence=isotropic", "--road-set", "track_width=1.5", "--seed", "3",
                    "--duration", "3", "--out", out],
                   check=True, capture_output=True)
    cli = read_csv(out)
    road = fullcar.roads.iso8608(seed=3, coherence="isotropic", track_width=1.5)
    py = fullcar.sweep(fullcar.Car(), "k_wz", [20000, 30000], duration=3.0, road=road)
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())


def test_the_cosine_synthesis_equals_the_cli_and_differs_from_the_fft(tmp_path, fullcar_bin):
    out = tmp_path / "cosines.csv"
    subprocess.run([fullcar_bin, "sweep", "--speeds", "10,20", "--road", "iso8608",
                    "--road-set", "synthesis=cosines", "--road-set", "components=300", "--seed", "4",
                    "--duration", "2", "--out", out],
                   check=True, capture_output=True)
    cli = read_csv(out)
    cosines = fullcar.roads.iso8608(seed=4, synthesis="cosines", components=300)
    py = fullcar.sweep(fullcar.Car(), "speed", [10, 20], duration=2.0, road=cosines)
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())
    fft = fullcar.sweep(fullcar.Car(), "speed", [10, 20], duration=2.0, road=fullcar.roads.iso8608(seed=4))
    assert not np.array_equal(fft.to_numpy(), py.to_numpy())


def test_the_road_made_block_by_block_equals_the_cli_and_differs_from_the_fft(tmp_path, fullcar_bin):
    # 2.5 km: the runs cross three of the road's 1 km segments (its blocks are 2 km long).
    out = tmp_path / "blocks.csv"
    subprocess.run([fullcar_bin, "sweep", "--speeds", "15,30", "--road", "iso8608",
                    "--road-set", "synthesis=blocks", "--seed", "4",
                    "--distance", "2500", "--outputs", "peaks", "--out", out],
                   check=True, capture_output=True)
    cli = read_csv(out)
    blocks = fullcar.roads.iso8608(seed=4, synthesis="blocks")
    py = fullcar.sweep(fullcar.Car(), "speed", [15, 30], distance=2500.0, road=blocks, outputs=["peaks"])
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())
    fft = fullcar.sweep(fullcar.Car(), "speed", [15, 30], distance=2500.0, road=fullcar.roads.iso8608(seed=4),
                        outputs=["peaks"])
    assert not np.array_equal(fft.to_numpy(), py.to_numpy())


def test_the_matrices_equal_the_cli_export(tmp_path, fullcar_bin):
    out = tmp_path / "m.csv"
    subprocess.run([fullcar_bin, "matrices", "--set", "c_wz=1500", "--out", out], check=True, capture_output=True)
    cli = read_csv(out)
    ss = fullcar.Car(c_wz=1500).state_space()
    a = cli[cli.matrix == "A"]
    for row, column, value in zip(a.row, a.column, a.value):
        assert ss.A[ss.states.index(row), ss.states.index(column)] == value


def test_an_opencrg_road_equals_the_cli(tmp_path, fullcar_bin):
    import pathlib
    import pickle

    import pytest

    sample = pathlib.Path(__file__).resolve().parents[2] / "examples" / "roads" / "crg" / "handmade_curved.crg"
    out = tmp_path / "crg.csv"
    subprocess.run([fullcar_bin, "simulate", "--road-file", sample, "--road-set", "offset=0.3", "--speed", "8",
                    "--duration", "2.5", "--out", out], check=True, capture_output=True)
    cli = read_csv(out)
    road = fullcar.roads.crg(sample, offset=0.3)
    assert pickle.loads(pickle.dumps(road)) == road
    py = fullcar.simulate(fullcar.Car(), speed=8.0, duration=2.5, road=road).to_pandas().reset_index()
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())
    with pytest.raises(TypeError, match="offset"):
        fullcar.roads.crg(sample, offset="0.3")
    with pytest.raises(ValueError, match="unknown setting"):
        fullcar.simulate(fullcar.Car(), road=fullcar.roads.Road("crg", {"file": str(sample), "width": 1.0}))
    with pytest.raises(OSError):
        fullcar.simulate(fullcar.Car(), road=fullcar.roads.crg(tmp_path / "absent.crg"))


def test_damped_tyres_on_unilateral_contact_equal_the_cli(tmp_path, fullcar_bin):
    # c_r as a group keyword is the CLI's --set c_r, bit for bit, on the event-driven solver;
    # the tyre loads read the road's rate as the CLI's do.
    out = tmp_path / "damped.csv"
    subprocess.run([fullcar_bin, "simulate", "--set", "c_r_rear=300", "--contact", "unilateral",
                    "--duration", "2", "--out", out], check=True, capture_output=True)
    cli = read_csv(out)
    car = fullcar.Car(c_r_rear=300.0, contact="unilateral")
    assert [car.params[f"c_r{i}"] for i in range(1, 5)] == [0.0, 0.0, 300.0, 300.0]
    py = fullcar.simulate(car, duration=2.0).to_pandas().reset_index()
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())
    assert fullcar.Car.from_toml_string(car.to_toml()) == car


def test_a_tyre_radius_equals_the_cli(tmp_path, fullcar_bin):
    # R_0 as a keyword is the CLI's --set R_0: the same effective road, bit for bit.
    out = tmp_path / "disc.csv"
    subprocess.run([fullcar_bin, "simulate", "--road", "step", "--set", "R_0=0.316", "--duration", "1.5",
                    "--out", out], check=True, capture_output=True)
    cli = read_csv(out)
    py = fullcar.simulate(fullcar.Car(R_0=0.316), duration=1.5, road=fullcar.roads.step()).to_pandas().reset_index()
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())


def test_the_spectral_response_and_its_psds_equal_the_cli(tmp_path, fullcar_bin):
    out, stem = tmp_path / "spectral.csv", tmp_path / "psd"
    subprocess.run([fullcar_bin, "spectral", "--road-set", "class=D", "--road-set", "correlation=0.4", "--set", "m_c=500",
                    "--speeds", "10,25", "--k-y", "1.4", "--out", out, "--psd", stem], check=True, capture_output=True)
    cli = read_csv(out)
    road = fullcar.roads.iso8608(cls="D", correlation=0.4)
    py = fullcar.spectral(fullcar.Car(m_c=500), [10.0, 25.0], road=road, k_y=1.4)
    assert list(py.columns) == list(cli.columns)
    np.testing.assert_array_equal(py.to_numpy(), cli.to_numpy())
    psd = read_csv(tmp_path / "psd.csv")
    ours = fullcar.spectral_psd(fullcar.Car(m_c=500), 10.0, road=road).reset_index()
    assert list(ours.columns) == list(psd.columns)
    np.testing.assert_array_equal(ours.to_numpy(), psd.to_numpy())


def test_the_spectral_response_on_a_measured_profile_equals_the_cli(tmp_path, fullcar_bin):
    profile = tmp_path / "road.csv"
    subprocess.run([fullcar_bin, "road", "--road", "iso8608", "--distance", "600", "--out", profile],
                   check=True, capture_output=True)
    out = tmp_path / "spectral.csv"
    subprocess.run([fullcar_bin, "spectral", "--road-csv", profile, "--speeds", "15", "--out", out],
                   check=True, capture_output=True)
    table = read_csv(profile)
    road = fullcar.roads.measured(table.iloc[:, 0], table.iloc[:, 1], table.iloc[:, 2])
    py = fullcar.spectral(fullcar.Car(), 15.0, road=road)
    np.testing.assert_array_equal(py.to_numpy(), read_csv(out).to_numpy())
