"""The FMU that `fullcar fmu` writes, loaded by FMPy: validated, simulated, and held against
`fullcar simulate`.

The FMU is driven here through FMPy's FMU2Slave, step by step: at each communication point the
road heights are set and their rates over the step given with fmi2SetRealInputDerivatives, so
the road is linear over every step, as the exact method of `fullcar simulate` takes it between
its samples. Both then step the same exact map, and agree to rounding (judged at 1e-9 of each
output's peak).
"""

import ctypes
import subprocess

import numpy as np
import pandas as pd
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE  # noqa: E402
from fmpy.logging import addLoggerProxy  # noqa: E402
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

OUTPUTS = None  # filled from the model description


def build_fmu(fullcar_bin, directory, name, *flags):
    path = directory / f"{name}.fmu"
    subprocess.run([str(fullcar_bin), "fmu", "--out", str(path), *flags], check=True, capture_output=True)
    return path


def simulate_csv(fullcar_bin, directory, name, *flags):
    path = directory / f"{name}.csv"
    subprocess.run([str(fullcar_bin), "simulate", "--out", str(path), *flags], check=True, capture_output=True)
    return pd.read_csv(path)


class Slave:
    """An FMU instance with a logger that keeps the messages."""

    def __init__(self, fmu, directory):
        self.description = read_model_description(str(fmu))
        self.references = {v.name: v.valueReference for v in self.description.modelVariables}
        self.outputs = [v.name for v in self.description.modelVariables if v.causality == "output"]
        self.messages = []
        unzipped = extract(str(fmu), unzipdir=str(directory / (fmu.stem + "_unzipped")))

        def logger(environment, instance, status, category, message):
            self.messages.append((status, message.decode("utf-8")))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        addLoggerProxy(ctypes.byref(self.callbacks))
        self.fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=unzipped,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName="car",
        )
        self.fmu.instantiate(callbacks=self.callbacks)

    def vr(self, names):
        return [self.references[n] for n in names]

    def start(self, parameters=None):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        if parameters:
            self.fmu.setReal(self.vr(parameters), list(parameters.values()))
        self.fmu.exitInitializationMode()

    def run(self, road, h):
        """Steps over the road heights `road` (one row per communication point, every `h` s),
        linear over each step; returns the outputs at every point."""
        inputs = self.vr(["r_1", "r_2", "r_3", "r_4"])
        outputs = self.vr(self.outputs)
        rows = [self.fmu.getReal(outputs)]
        for k in range(len(road) - 1):
            self.fmu.setReal(inputs, list(road[k]))
            self.fmu.setRealInputDerivatives(inputs, [1] * 4, list((road[k + 1] - road[k]) / h))
            self.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            self.fmu.setReal(inputs, list(road[k + 1]))
            rows.append(self.fmu.getReal(outputs))
        return pd.DataFrame(rows, columns=self.outputs)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


class Slave3:
    """The same for FMI 3.0, where the road's rates are the inputs der(r_1)..der(r_4)."""

    def __init__(self, fmu, directory):
        self.description = read_model_description(str(fmu))
        self.references = {v.name: v.valueReference for v in self.description.modelVariables}
        self.outputs = [v.name for v in self.description.modelVariables if v.causality == "output"]
        self.messages = []
        unzipped = extract(str(fmu), unzipdir=str(directory / (fmu.stem + "_unzipped3")))

        def log(environment, status, category, message):
            self.messages.append((status, message.decode("utf-8")))

        self.fmu = FMU3Slave(
            guid=self.description.instantiationToken,
            unzipDirectory=unzipped,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName="car",
        )
        self.fmu.instantiate(logMessage=log)

    def vr(self, names):
        return [self.references[n] for n in names]

    def run(self, road, h):
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        heights = self.vr(["r_1", "r_2", "r_3", "r_4"])
        rates = self.vr(["der(r_1)", "der(r_2)", "der(r_3)", "der(r_4)"])
        outputs = self.vr(self.outputs)
        rows = [self.fmu.getFloat64(outputs)]
        for k in range(len(road) - 1):
            self.fmu.setFloat64(heights + rates, list(road[k]) + list((road[k + 1] - road[k]) / h))
            self.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            self.fmu.setFloat64(heights, list(road[k + 1]))
            rows.append(self.fmu.getFloat64(outputs))
        self.fmu.terminate()
        self.fmu.freeInstance()
        return pd.DataFrame(rows, columns=self.outputs)


def assert_same(fmu_run, csv, tolerance=1e-9):
    """Every output column of the FMU against the CSV's, relative to the column's peak."""
    assert len(fmu_run) == len(csv)
    for column in fmu_run.columns:
        expected = csv[column].to_numpy()
        peak = max(np.abs(expected).max(), 1e-12)
        worst = np.abs(fmu_run[column].to_numpy() - expected).max()
        assert worst <= tolerance * peak, f"{column}: {worst:.3e} of {peak:.3e}"


@pytest.fixture(scope="module")
def table1(fullcar_bin, tmp_path_factory):
    return build_fmu(fullcar_bin, tmp_path_factory.mktemp("fmu"), "car")


def test_fmpy_validates_the_fmu_and_simulates_it(table1, tmp_path):
    assert validate_fmu(str(table1)) == []
    # FMPy's own driver, inputs held between its points: at rest on a flat road the car stays
    # at its static equilibrium, the tyres carrying their static loads.
    result = fmpy.simulate_fmu(str(table1), stop_time=0.5, output_interval=0.01)
    assert np.abs(result["r_cz"]).max() == 0.0
    assert result["tyre_force_w1"][0] > 0.0


def test_a_1_ms_run_equals_fullcar_simulate(fullcar_bin, table1, tmp_path):
    csv = simulate_csv(fullcar_bin, tmp_path, "paper")
    road = csv[["r_1", "r_2", "r_3", "r_4"]].to_numpy()
    slave = Slave(table1, tmp_path)
    slave.start()
    run = slave.run(road, 1e-3)
    slave.close()
    assert_same(run, csv[run.columns])


def test_a_10_ms_step_is_still_the_exact_solution_of_a_road_linear_over_it(fullcar_bin, table1, tmp_path):
    # `simulate --dt 0.01` steps the exact map of a road linear between its 10 ms samples; the
    # FMU given the same heights and rates over 10 ms steps agrees with it to rounding.
    csv = simulate_csv(fullcar_bin, tmp_path, "coarse", "--dt", "0.01")
    road = csv[["r_1", "r_2", "r_3", "r_4"]].to_numpy()
    slave = Slave(table1, tmp_path)
    slave.start()
    run = slave.run(road, 1e-2)
    slave.close()
    assert_same(run, csv[run.columns])


def test_the_unilateral_fmu_and_its_parameters(fullcar_bin, tmp_path):
    # The event-driven solver inside the FMU: a 500 kg body on unilateral tyres, which lift,
    # its mass set as the FMU's parameter, against `simulate` of the same car.
    fmu = build_fmu(fullcar_bin, tmp_path, "unilateral", "--contact", "unilateral")
    csv = simulate_csv(fullcar_bin, tmp_path, "light", "--contact", "unilateral", "--set", "m_c=500")
    # A wheel lifts: its force reaches zero (to rounding of the static load, 1e-11 N here).
    assert (csv[["tyre_force_w1", "tyre_force_w2", "tyre_force_w3", "tyre_force_w4"]].min().abs() < 1e-6).any()
    road = csv[["r_1", "r_2", "r_3", "r_4"]].to_numpy()
    slave = Slave(fmu, tmp_path)
    slave.start({"m_c": 500.0})
    run = slave.run(road, 1e-3)
    slave.close()
    assert_same(run, csv[run.columns])


def test_errors_come_back_as_fmi2_error_with_a_message(table1, tmp_path):
    slave = Slave(table1, tmp_path)
    with pytest.raises(FMICallException) as error:
        slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert error.value.status == 3
    assert "fmi2ExitInitializationMode" in slave.messages[-1][1]
    slave.fmu.setupExperiment(startTime=0.0)
    slave.fmu.enterInitializationMode()
    slave.fmu.setReal(slave.vr(["m_c"]), [-5.0])
    with pytest.raises(FMICallException):
        slave.fmu.exitInitializationMode()
    assert "m_c" in slave.messages[-1][1], slave.messages
    slave.fmu.setReal(slave.vr(["m_c"]), [2000.0])
    slave.fmu.exitInitializationMode()
    for step in (-1e-3, 0.0, float("nan")):
        with pytest.raises(FMICallException):
            slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=step)
        assert "communication step" in slave.messages[-1][1]
    with pytest.raises(FMICallException):
        slave.fmu.setReal(slave.vr(["m_c"]), [1000.0])
    assert "parameter" in slave.messages[-1][1]
    with pytest.raises(FMICallException):
        slave.fmu.setReal(slave.vr(["r_cz"]), [1.0])
    with pytest.raises(FMICallException):
        slave.fmu.getReal([10_000])
    assert "value reference 10000" in slave.messages[-1][1]
    with pytest.raises(FMICallException):
        slave.fmu.doStep(currentCommunicationPoint=5.0, communicationStepSize=1e-3)
    # After the refusals the instance still steps.
    slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    slave.close()


def test_the_fmi_3_fmu_validates_and_runs_as_simulate_at_1_and_10_ms(fullcar_bin, tmp_path):
    fmu = build_fmu(fullcar_bin, tmp_path, "car3", "--fmi-version", "3")
    assert validate_fmu(str(fmu)) == []
    assert read_model_description(str(fmu)).fmiVersion == "3.0"
    for h, flags in [(1e-3, []), (1e-2, ["--dt", "0.01"])]:
        csv = simulate_csv(fullcar_bin, tmp_path, f"fmi3_{h}", *flags)
        road = csv[["r_1", "r_2", "r_3", "r_4"]].to_numpy()
        run = Slave3(fmu, tmp_path).run(road, h)
        assert_same(run, csv[run.columns])


def test_fmi_3_errors_come_back_as_errors_with_a_message(fullcar_bin, tmp_path):
    fmu = build_fmu(fullcar_bin, tmp_path, "car3e", "--fmi-version", "3")
    slave = Slave3(fmu, tmp_path)
    slave.fmu.enterInitializationMode(startTime=0.0)
    slave.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=-1.0)
    assert "communication step" in slave.messages[-1][1]
    with pytest.raises(FMICallException):
        slave.fmu.setFloat64(slave.vr(["m_c"]), [1000.0])
    assert "parameter" in slave.messages[-1][1]
    slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    slave.fmu.terminate()
    slave.fmu.freeInstance()
