"""fullcar: ride dynamics of a 14-degree-of-freedom full car with a passenger seat.

The model of Eroğlu's paper (a full car with a seat moving vertically and laterally), built
from the paper's energy functions and simulated exactly (the first-order-hold exponential, or
stepped exactly between events for tyres that leave the road). SI units, the paper's symbols.

>>> import fullcar
>>> car = fullcar.Car(m_c=500)
>>> run = fullcar.simulate(car, speed=20.0)
>>> round(float(abs(run.q_ddot["r_dz"]).max()), 2)
17.92
>>> df = fullcar.sweep(car, "speed", [10.0, 20.0])
>>> list(df.columns[:3])
['speed', 'max_abs_r_dz', 'max_abs_r_dz_ddot']
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Optional, Sequence, Union

import numpy as np

from . import _fullcar, roads
from ._fullcar import Car, __version__

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = [
    "Car",
    "COORDINATES",
    "FrequencyResponse",
    "SimulationResult",
    "StateSpace",
    "frf",
    "modes",
    "parameters",
    "roads",
    "simulate",
    "spectral",
    "spectral_psd",
    "state_space",
    "sweep",
]

#: The coordinates of eq. 5, in order: seat, body, wheels.
COORDINATES: List[str] = _fullcar.coordinates()


def _number(name: str, value) -> float:
    """``value`` as a float, or a TypeError that names the argument."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number (SI units), not {type(value).__name__}")
    return float(value)


def parameters() -> "pandas.DataFrame":
    """Every parameter of the paper's model (Table 1).

    Returns
    -------
    pandas.DataFrame
        One row per parameter: ``name`` (the paper's symbol, as ``Car`` takes it), ``unit``
        (SI) and ``description``.

    Examples
    --------
    >>> table = parameters()
    >>> table.set_index("name").loc["m_c", "unit"]
    'kg'
    """
    import pandas as pd

    return pd.DataFrame(_fullcar.parameters(), columns=["name", "unit", "description"])


@dataclass(eq=False, repr=False)
class SimulationResult:
    """One run's time history and what it reports.

    Attributes:
        t: time, s (samples every ``dt``).
        x: distance travelled, m.
        r: road heights under wheels 1-4 (right front, left front, right rear, left rear),
            an array of shape (samples, 4), m.
        q, q_dot, q_ddot: each coordinate's displacement (m, rad), velocity and acceleration,
            keyed by name (``"r_dz"``, ``"theta_cx"``, …).
        a_w: the ISO 2631-1 weighted seat accelerations ``a_wz``, ``a_wy``, m/s².
        tyre_load: dynamic tyre loads, shape (samples, 4), N.
        tyre_force: total tyre forces (static load included), shape (samples, 4), N.
        metrics: the run's comfort, road-holding and working-space figures, named as the
            columns of a sweep (``a_wz_rms``, ``vdv_z``, ``tyre_load_peak_w1``, …).
        events: mode switches of the nonlinear car (0 for the linear one).
        time, inputs, states, outputs: the same laid out as python-control's
            ``TimeResponseData`` (each signal a row, shape (signals, samples)), named by
            ``input_labels``, ``state_labels`` (as :class:`StateSpace`'s) and
            ``output_labels``.

    ``to_pandas()`` and ``to_xarray()`` give the history indexed by time with each column's
    unit; ``plot()`` draws columns against time (matplotlib).
    """

    columns: List[str]
    data: np.ndarray
    metrics: Dict[str, float]
    events: int = 0
    modes: int = 1
    t: np.ndarray = field(init=False)
    x: np.ndarray = field(init=False)
    r: np.ndarray = field(init=False)
    q: Dict[str, np.ndarray] = field(init=False)
    q_dot: Dict[str, np.ndarray] = field(init=False)
    q_ddot: Dict[str, np.ndarray] = field(init=False)
    a_w: Dict[str, np.ndarray] = field(init=False)
    tyre_load: np.ndarray = field(init=False)
    tyre_force: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        index = {name: i for i, name in enumerate(self.columns)}
        column = lambda name: self.data[:, index[name]]  # noqa: E731
        self.t = column("t")
        self.x = column("x")
        self.r = self.data[:, [index[f"r_{i}"] for i in range(1, 5)]]
        self.q = {q: column(q) for q in COORDINATES}
        self.q_dot = {q: column(f"{q}_dot") for q in COORDINATES}
        self.q_ddot = {q: column(f"{q}_ddot") for q in COORDINATES}
        self.a_w = {"a_wz": column("a_wz"), "a_wy": column("a_wy")}
        self.tyre_load = self.data[:, [index[f"tyre_load_w{i}"] for i in range(1, 5)]]
        self.tyre_force = self.data[:, [index[f"tyre_force_w{i}"] for i in range(1, 5)]]

    # As python-control's TimeResponseData: signals as rows, samples as columns, with labels.
    @property
    def time(self) -> np.ndarray:
        """Time, s: the same as ``t``."""
        return self.t

    @property
    def input_labels(self) -> List[str]:
        """The road heights under wheels 1-4: ``r_1`` … ``r_4``."""
        return [f"r_{i}" for i in range(1, 5)]

    @property
    def inputs(self) -> np.ndarray:
        """The road heights, shape (4, samples), m (``input_labels``)."""
        return self.r.T

    @property
    def state_labels(self) -> List[str]:
        """``q`` then ``q̇`` of eq. 5, named as :class:`StateSpace`'s states."""
        return list(COORDINATES) + [f"{q}_dot" for q in COORDINATES]

    @property
    def states(self) -> np.ndarray:
        """The car's state ``[q; q̇]``, shape (28, samples), SI units (``state_labels``)."""
        return self._rows(self.state_labels)

    @property
    def output_labels(self) -> List[str]:
        """Everything else the run records: the accelerations, the weighted seat
        accelerations, the tyre loads and forces."""
        taken = {"t", "x", *self.input_labels, *self.state_labels}
        return [c for c in self.columns if c not in taken]

    @property
    def outputs(self) -> np.ndarray:
        """The recorded outputs, shape (outputs, samples), SI units (``output_labels``)."""
        return self._rows(self.output_labels)

    def _rows(self, names: List[str]) -> np.ndarray:
        index = {name: i for i, name in enumerate(self.columns)}
        return self.data[:, [index[n] for n in names]].T

    def to_pandas(self) -> "pandas.DataFrame":
        """The time history as a DataFrame indexed by time ``t`` (s), the other columns the
        command line's CSV columns, each column's SI unit in ``attrs["units"]``
        (``reset_index()`` gives the CSV's layout)."""
        import pandas as pd

        frame = pd.DataFrame(self.data, columns=self.columns).set_index("t")
        frame.attrs["units"] = _units(self.columns)
        return frame

    def to_xarray(self) -> "xarray.Dataset":
        """The time history as an ``xarray.Dataset`` along ``t`` (s): one variable per column
        but ``t``, each with its SI unit in ``attrs["units"]``, the run's ``metrics`` and
        ``events`` in the dataset's ``attrs`` (needs the ``xarray`` package).

        Examples
        --------
        >>> ds = simulate(Car(), duration=0.5).to_xarray()
        >>> ds["r_dz_ddot"].attrs["units"]
        'm/s²'
        """
        try:
            import xarray as xr
        except ImportError as error:
            raise ImportError("to_xarray needs xarray: pip install xarray") from error
        units = _units(self.columns)
        variables = {
            name: ("t", self.data[:, i], {"units": units[name]} if name in units else {})
            for i, name in enumerate(self.columns)
            if name != "t"
        }
        attrs: Dict[str, Union[float, int]] = dict(self.metrics)
        attrs["events"] = self.events
        return xr.Dataset(variables, coords={"t": ("t", self.t, {"units": "s", "long_name": "time"})}, attrs=attrs)

    def plot(
        self, names: Union[str, Sequence[str]] = ("r_dz_ddot", "a_wz", "tyre_load_w1"), *, axes: Any = None
    ) -> np.ndarray:
        """Draws columns against time, one panel each, sharing the time axis (needs
        matplotlib).

        Parameters
        ----------
        names : str or sequence of str
            Columns of the run (``columns``): default the seat's vertical acceleration, its
            ISO 2631-1 weighted value and the right front tyre's dynamic load.
        axes : sequence of matplotlib Axes, optional
            One per name, to draw into (default: a new figure).

        Returns
        -------
        numpy.ndarray of matplotlib Axes
            One per name, each labelled with the column and its SI unit.
        """
        import matplotlib.pyplot as plt

        names = _names("names", names)
        index = {name: i for i, name in enumerate(self.columns)}
        unknown = [n for n in names if n not in index]
        if unknown:
            raise ValueError(f"{unknown[0]!r} is not a column of this run: use one of its columns ({', '.join(self.columns[:6])}, …)")
        if axes is None:
            _, axes = plt.subplots(len(names), 1, sharex=True, squeeze=False, figsize=(7, 1.9 * len(names) + 0.6))
            axes = axes[:, 0]
        axes = np.asarray(axes, dtype=object).ravel()
        if len(axes) != len(names):
            raise ValueError(f"axes holds {len(axes)} axes for {len(names)} names: give one per name")
        units = _units(self.columns)
        for ax, name in zip(axes, names):
            ax.plot(self.t, self.data[:, index[name]], linewidth=0.9)
            ax.set_ylabel(f"{name} ({units[name]})" if name in units else name)
            ax.grid(True, linewidth=0.4, alpha=0.6)
        axes[-1].set_xlabel("t (s)")
        return axes

    def __len__(self) -> int:
        return self.data.shape[0]

    def __repr__(self) -> str:
        # Its size and what it holds, not its arrays (compared, two results are the same
        # object or not: arrays have no single truth value).
        samples = len(self)
        span = f" over {self.t[-1] - self.t[0]:g} s" if samples else ""
        return (
            f"<SimulationResult: {samples} samples{span}, {len(self.columns)} columns, "
            f"{len(self.metrics)} metrics, {self.events} events>"
        )


def _units(columns: List[str]) -> Dict[str, str]:
    """Each column's SI unit, from the core's table."""
    return {c: u for c, u in zip(columns, _fullcar.units(list(columns))) if u is not None}


def _count(name: str, value) -> int:
    """``value`` as a whole number of 1 or more (numpy's integers too), or a ValueError."""
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise ValueError(f"{name}={value!r} is not allowed: a whole number, 1 or more")
    return int(value)


def _road(road) -> Optional[roads.Road]:
    """``road`` if it is one of :mod:`fullcar.roads`' (or None), else a TypeError."""
    if road is None or isinstance(road, roads.Road):
        return road
    raise TypeError(
        f"road must be a road of fullcar.roads (roads.bump(), roads.iso8608(cls='C'), …) or None, "
        f"not {type(road).__name__} {road!r}"
    )


def _outputs(outputs) -> Optional[List[str]]:
    """The output groups: a list of names, or one string of comma-separated names."""
    if outputs is None:
        return None
    if isinstance(outputs, str):
        return [group.strip() for group in outputs.split(",")]
    groups = list(outputs)
    for group in groups:
        if not isinstance(group, str):
            raise TypeError(f"outputs must be names of output groups, not {type(group).__name__} {group!r}")
    return groups


def simulate(
    car: Car,
    speed: float = 20.0,
    duration: float = 6.25,
    dt: float = 1e-3,
    method: str = "exact",
    road: Optional[roads.Road] = None,
    contact: Optional[str] = None,
    model: str = "energy",
    k_z: float = 1.0,
    k_y: float = 1.0,
    window: Optional[float] = None,
    control: Optional[str] = None,
) -> SimulationResult:
    """One run of ``car`` at constant speed from rest (static equilibrium), sampled every
    ``dt``.

    Parameters
    ----------
    car : Car
        The car, its contact and control settings included.
    speed : float
        Speed, m/s (default 20).
    duration : float
        Length of the run, s (default 6.25, the paper's).
    dt : float
        Sampling step, s (default 0.001).
    method : str
        ``"exact"`` (the first-order-hold exponential; the default and the only one for a
        nonlinear car), ``"euler"`` or ``"rk4"``.
    road : fullcar.roads.Road, optional
        The road (default: the paper's sine, eq. 20).
    contact : str, optional
        ``"linear"`` or ``"unilateral"`` tyres, overriding the car's.
    model : str
        ``"energy"`` (Lagrange's equations of the paper's energies, default) or
        ``"paper-printed"`` (eqs. 6-19 as printed, for comparison only).
    k_z, k_y : float
        ISO 2631-1 factors of the seat's vertical and lateral axes in the total value
        ``a_v`` (seat surface: 1).
    window : float, optional
        Integration time of the running r.m.s. for MTVV, s (default: ISO 2631-1's 1 s, or
        the whole run if shorter).
    control : str, optional
        ``"passive"``, ``"skyhook"``, ``"groundhook"``, ``"hybrid"`` or ``"lqr"``, overriding
        the car's (its gains kept).

    Returns
    -------
    SimulationResult
        The time history (``t``, ``x``, ``r``, ``q``, ``q_dot``, ``q_ddot``, ``a_w``, tyre
        loads and forces) and ``metrics``, named as a sweep's columns; a controlled car's hold
        its actuators' figures (``actuator_force_peak_w1`` … ``actuator_power_mean_w4``, N and
        W).

    Raises
    ------
    ValueError
        A value out of its range, naming it and what is allowed.
    TypeError
        A value of the wrong kind (a string for a number, a bool).

    Notes
    -----
    What may mislead (an undersampled road or peak, a run past a measured profile's end) is a
    ``UserWarning``. The GIL is released while the run is computed.

    Examples
    --------
    >>> run = simulate(Car(), speed=10.0, duration=1.0)
    >>> len(run), float(run.t[-1])
    (1001, 1.0)
    """
    columns, data, metrics, events, mode_count, warned = _fullcar.simulate(
        car,
        _number("speed", speed),
        _number("duration", duration),
        _number("dt", dt),
        method,
        _road(road),
        contact,
        model,
        _number("k_z", k_z),
        _number("k_y", k_y),
        None if window is None else _number("window", window),
        control,
    )
    for message in warned:
        warnings.warn(message, UserWarning, stacklevel=2)
    return SimulationResult(columns, data, dict(metrics), events, mode_count)


def sweep(
    car: Car,
    name: str,
    values: Iterable[float],
    *,
    speed: float = 20.0,
    duration: float = 6.25,
    distance: Optional[float] = None,
    dt: float = 1e-3,
    method: str = "exact",
    road: Optional[roads.Road] = None,
    contact: Optional[str] = None,
    model: str = "energy",
    outputs: Optional[Union[str, Sequence[str]]] = None,
    k_z: float = 1.0,
    k_y: float = 1.0,
    window: Optional[float] = None,
    control: Optional[str] = None,
    threads: Optional[int] = None,
    _check: bool = False,
) -> "pandas.DataFrame":
    """Runs of ``car`` at each of ``values`` of ``name``, as ``fullcar sweep`` does.

    Parameters
    ----------
    car : Car
        The car every run starts from.
    name : str
        What is swept: ``"speed"``, a parameter (``"m_c"``) or a group of four wheels
        (``"k_wz"``), as ``fullcar params --list`` names them.
    values : iterable of float
        The values, in SI units.
    speed, duration, dt, method, road, contact, model, k_z, k_y, window, control
        As for :func:`simulate` (``speed`` is the runs' speed when ``name`` is not
        ``"speed"``).
    distance : float, optional
        Run each speed over this many metres instead of for ``duration``.
    outputs : list of str or str, optional
        The column groups: ``"peaks"``, ``"comfort"``, ``"road-holding"``,
        ``"working-space"`` (a list, or one comma-separated string; default all). Fewer groups
        run faster.
    threads : int, optional
        Threads the sweep runs on (default: every core).

    Returns
    -------
    pandas.DataFrame
        One row per value: the swept name, then the command line's sweep columns; each
        column's SI unit in ``attrs["units"]``.

    Raises
    ------
    ValueError, TypeError
        As for :func:`simulate`; every value is checked before any run.

    Notes
    -----
    A speed sweep steps its runs together in the batched kernel; a sweep uses every core
    unless ``threads`` says otherwise, with the GIL released. Ctrl-C stops it within a
    fraction of a second.

    Examples
    --------
    >>> df = sweep(Car(), "k_wz", [20000.0, 30000.0], outputs=["peaks"])
    >>> df.shape
    (2, 29)
    """
    import pandas as pd

    values = [_number("values", v) for v in values]
    columns, data = _fullcar.sweep(
        car,
        name,
        values,
        _number("speed", speed),
        _number("duration", duration),
        None if distance is None else _number("distance", distance),
        _number("dt", dt),
        method,
        _road(road),
        contact,
        model,
        _outputs(outputs),
        _number("k_z", k_z),
        _number("k_y", k_y),
        None if window is None else _number("window", window),
        control,
        None if threads is None else _count("threads", threads),
        _check,
    )
    if _check:
        # Every value and setting checked as for the sweep, no run made (fullcar.dask).
        return None
    frame = pd.DataFrame(data, columns=columns)
    frame.insert(0, name, values)
    frame.attrs["units"] = _units(list(frame.columns))
    return frame


def _speeds(speed) -> List[float]:
    """One speed or several, as a list of floats."""
    if isinstance(speed, (str, bytes)):
        raise TypeError(f"speed must be a number or numbers, m/s, not {type(speed).__name__} {speed!r}")
    try:
        values = list(speed)
    except TypeError:
        values = [speed]
    return [_number("speed", v) for v in values]


def spectral(
    car: Car,
    speed: Union[float, Sequence[float]] = 20.0,
    *,
    road: Optional[roads.Road] = None,
    contact: Optional[str] = None,
    control: Optional[str] = None,
    model: str = "energy",
    k_z: float = 1.0,
    k_y: float = 1.0,
) -> "pandas.DataFrame":
    """The stationary response of the linear car on a random road, from the road's PSD (no
    seeds, no samples), as ``fullcar spectral`` computes it.

    Parameters
    ----------
    car : Car
        The car: its linear model, with an LQR loop closed. A car with anything a linear model
        leaves out (unilateral tyres, stops, damper laws, semi-active dampers) is refused.
    speed : float or sequence of float
        The speed, or several, m/s.
    road : fullcar.roads.Road, optional
        ``roads.iso8608(...)`` (its class, band, correlation and coherence; the seed does not
        matter) or ``roads.measured(...)`` (its own PSD, Welch in third octaves). Default: ISO
        8608's class C.
    contact, control, model, k_z, k_y
        As for :func:`simulate`.

    Returns
    -------
    pandas.DataFrame
        One row per speed: ``speed``, then the r.m.s. columns of ``fullcar spectral --out``
        (``a_wz_rms``, ``a_wy_rms``, ``a_v``, ``tyre_load_rms_w1`` …, ``<q>_rms``,
        ``<q>_ddot_rms``), exact to the integral's tolerance. ``attrs`` holds ``units``, the
        ``relative_error`` estimate of each variance (a column name to one value per speed),
        ``band_hz`` (the road's band in time at each speed) and ``road`` (in words).

    Raises
    ------
    ValueError, TypeError
        As for :func:`simulate`; a road that is not random, or a car that is not linear.

    Examples
    --------
    >>> table = spectral(Car(), [10.0, 20.0])
    >>> table.shape[0], bool((table.a_wz_rms > 0).all())
    (2, True)
    """
    import pandas as pd

    speeds = _speeds(speed)
    columns, rms, errors, bands, words, warned = _fullcar.spectral(
        car, speeds, _road(road), contact, control, model, _number("k_z", k_z), _number("k_y", k_y)
    )
    for message in warned:
        warnings.warn(message, UserWarning, stacklevel=2)
    frame = pd.DataFrame(rms, columns=columns)
    frame.insert(0, "speed", speeds)
    frame.attrs["units"] = _units(list(frame.columns))
    frame.attrs["relative_error"] = {c: errors[:, i].tolist() for i, c in enumerate(columns)}
    frame.attrs["band_hz"] = [tuple(b) for b in bands]
    frame.attrs["road"] = words
    return frame


def spectral_psd(
    car: Car,
    speed: float = 20.0,
    *,
    road: Optional[roads.Road] = None,
    frequencies: Optional[Iterable[float]] = None,
    contact: Optional[str] = None,
    control: Optional[str] = None,
    model: str = "energy",
) -> "pandas.DataFrame":
    """Every output's response PSD on a random road at ``speed``, as the CSV of ``fullcar
    spectral --psd`` holds them.

    Parameters
    ----------
    car, road, contact, control, model
        As for :func:`spectral`.
    speed : float
        The speed, m/s.
    frequencies : iterable of float, optional
        Where, Hz (default: the command line's 400 log-spaced frequencies over the road's band
        in time). Outside the band the PSD is zero.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``f_hz``: a column per output, named ``_psd`` for the r.m.s. columns'
        ``_rms`` (``a_wz_psd``, ``tyre_load_w1_psd``, ``r_dz_ddot_psd``), in (SI unit)²/Hz.
        ``attrs["road"]`` is the road in words.

    Examples
    --------
    >>> psd = spectral_psd(Car(), 20.0, frequencies=[1.0, 10.0])
    >>> list(psd.index), bool((psd.a_wz_psd > 0).all())
    ([1.0, 10.0], True)
    """
    import pandas as pd

    wanted = None if frequencies is None else [_number("frequencies", f) for f in frequencies]
    f_hz, names, data, words, warned = _fullcar.spectral_psd(
        car, _number("speed", speed), _road(road), contact, control, model, wanted
    )
    for message in warned:
        warnings.warn(message, UserWarning, stacklevel=2)
    frame = pd.DataFrame(data, columns=names, index=pd.Index(f_hz, name="f_hz"))
    frame.attrs["road"] = words
    return frame


def modes(car: Car, lambda_: float = 5.0, *, lam: Optional[float] = None) -> "pandas.DataFrame":
    """The undamped and damped modes of the car's linear model (tyres in contact).

    Parameters
    ----------
    car : Car
        The car (an LQR car's closed loop; a semi-active car's passive one, with a warning).
    lambda_ : float
        Half-wavelength of the sine road, m (as :func:`fullcar.roads.paper_sine` names it),
        for the speed ``v = 2 λ f`` at which the road meets each mode.
    lam : float, optional
        The old name of ``lambda_`` (deprecated).

    Returns
    -------
    pandas.DataFrame
        One row per mode: ``kind`` (undamped or damped), ``number``, ``character``,
        ``frequency_hz``, ``natural_frequency_hz``, ``damping_ratio``, the damped modes'
        ``eigenvalue`` of ``A`` (complex, 1/s) and ``multiplicity``, ``label`` (what moves) and
        ``resonant_speed_m_per_s``.

    Examples
    --------
    >>> table = modes(Car())
    >>> table.query("kind == 'undamped'").character.iloc[0]
    'rigid'
    >>> round(float(table.query("kind == 'undamped'").frequency_hz.iloc[2]), 3)
    0.984
    """
    import pandas as pd

    if lam is not None:
        warnings.warn("modes(lam=...) is now modes(lambda_=...)", DeprecationWarning, stacklevel=2)
        lambda_ = lam
    # Its range is the binding's to check (one message for every caller).
    return pd.DataFrame(_fullcar.modes(car, _number("lambda_", lambda_)))


@dataclass(eq=False, repr=False)
class FrequencyResponse:
    """A steady-state frequency response per metre of road, shaped like python-control's
    ``FrequencyResponseData``: ``response[i, j, k]`` is output ``i`` to input ``j`` at
    frequency ``k``.

    Attributes:
        frequencies: the frequencies, in Hz (``hz=True``) or rad/s.
        response: complex, shape (outputs, inputs, frequencies).
        outputs, inputs: their names, in order.
        hz: whether ``frequencies`` are in Hz.
    """

    frequencies: np.ndarray
    response: np.ndarray
    outputs: List[str]
    inputs: List[str]
    hz: bool = True

    @property
    def omega(self) -> np.ndarray:
        """The frequencies in rad/s."""
        return 2 * np.pi * self.frequencies if self.hz else self.frequencies

    def __call__(self, output: str, input: str) -> np.ndarray:
        """The response of ``output`` to ``input`` over the frequencies (complex)."""
        return self.response[self.outputs.index(output), self.inputs.index(input)]

    def __repr__(self) -> str:
        unit = "Hz" if self.hz else "rad/s"
        return (
            f"<FrequencyResponse: {len(self.outputs)} outputs × {len(self.inputs)} inputs at "
            f"{len(self.frequencies)} frequencies ({unit})>"
        )


def _names(name: str, value) -> List[str]:
    """One name or a list of names."""
    names = [value] if isinstance(value, str) else list(value)
    for n in names:
        if not isinstance(n, str):
            raise TypeError(f"{name} must be names (strings), not {type(n).__name__} {n!r}")
    if not names:
        raise ValueError(f"{name} is empty: give at least one name")
    return names


def _input(name: str) -> str:
    """A road input's name, the old ``wheel1``..``wheel4`` mapped to ``r_1``..``r_4``."""
    if name in ("wheel1", "wheel2", "wheel3", "wheel4"):
        new = f"r_{name[-1]}"
        warnings.warn(
            f"input {name!r} is now named {new!r} (as the state space's inputs)",
            DeprecationWarning,
            stacklevel=3,
        )
        return new
    return name


def frf(
    car: Car,
    outputs: Union[str, Sequence[str]] = "r_dz_ddot",
    inputs: Union[str, Sequence[str]] = "r_1",
    freqs: Optional[Sequence[float]] = None,
    speed: float = 20.0,
    *,
    hz: bool = True,
) -> FrequencyResponse:
    """The steady-state frequency response of ``car`` per metre of road.

    Parameters
    ----------
    car : Car
        The car (its linear model: the tyres in contact, an LQR loop closed).
    outputs : str or list of str
        A coordinate with an optional ``_dot``/``_ddot``, ``tyre_load_w1..4``,
        ``deflection_w1..4``, ``a_wz`` or ``a_wy``.
    inputs : str or list of str
        ``"r_1"``..``"r_4"`` (the road under one wheel, named as :class:`StateSpace`'s
        inputs), ``"in-phase"`` or ``"paper-road"`` (the paper's wheel delays at ``speed``).
        The names of earlier versions, ``"wheel1"``..``"wheel4"``, still work with a
        ``DeprecationWarning``.
    freqs : sequence of float, optional
        The frequencies, in Hz, or in rad/s when ``hz`` is False (default: 400 log-spaced
        points from 0.1 to 30 Hz).
    speed : float
        Speed, m/s, for ``"paper-road"``.
    hz : bool
        Whether ``freqs`` (and the result's ``frequencies``) are in Hz or in rad/s.

    Returns
    -------
    FrequencyResponse
        ``response`` of shape (outputs, inputs, frequencies) with the frequencies and names.

    Examples
    --------
    >>> h = frf(Car(), ["r_dz_ddot", "a_wz"], ["r_1", "r_3"], [1.0, 2.0])
    >>> h.response.shape
    (2, 2, 2)
    """
    outputs = _names("outputs", outputs)
    inputs = [_input(name) for name in _names("inputs", inputs)]
    if not isinstance(hz, bool):
        raise TypeError(f"hz must be True or False, not {type(hz).__name__}")
    if freqs is None:
        grid = np.geomspace(0.1, 30.0, 400) if hz else 2 * np.pi * np.geomspace(0.1, 30.0, 400)
    else:
        grid = np.asarray([_number("freqs", f) for f in freqs], dtype=float)
    in_hz = [float(f) for f in (grid if hz else grid / (2 * np.pi))]
    speed = _number("speed", speed)
    response = np.empty((len(outputs), len(inputs), len(in_hz)), dtype=complex)
    for i, output in enumerate(outputs):
        for j, input in enumerate(inputs):
            re, im = _fullcar.frf(car, in_hz, output, input, speed)
            response[i, j] = np.asarray(re) + 1j * np.asarray(im)
    return FrequencyResponse(np.asarray(grid, dtype=float), response, outputs, inputs, hz)


class StateSpace:
    """``(A, B, C, D)`` of ``ẋ = A x + B r``, ``y = C x + D r`` with ``x = [q; q̇]``,
    ``y = [q; q̇; q̈]`` and ``r`` the four road heights, with the names of the states, inputs
    and outputs: it unpacks as its four matrices (``A, B, C, D = ss``; hand it to
    ``scipy.signal.StateSpace(*ss)``), or convert it by :meth:`to_scipy` or :meth:`to_control`
    (python-control, the names carried). ``M``, ``C_q`` (damping), ``K`` and ``F`` of the
    equations of motion are attributes too. It pickles and copies, so that it can go to Dask,
    joblib or multiprocessing."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: List[str]
    inputs: List[str]
    outputs: List[str]

    def __init__(self, matrices) -> None:
        by_name = {name: (rows, columns, values) for name, rows, columns, values in matrices}
        self.A, self.B, self.C, self.D = (by_name[n][2] for n in ("A", "B", "C_y", "D_y"))
        self.states = list(by_name["A"][0])
        self.inputs = list(by_name["B"][1])
        self.outputs = list(by_name["C_y"][0])
        self.M, self.C_q, self.K, self.F = (by_name[n][2] for n in ("M", "C", "K", "F"))
        self.coordinates = list(by_name["M"][0])

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter((self.A, self.B, self.C, self.D))

    def __len__(self) -> int:
        return 4

    def __getitem__(self, index: int) -> np.ndarray:
        return (self.A, self.B, self.C, self.D)[index]

    def __repr__(self) -> str:
        return (
            f"<StateSpace: {len(self.states)} states, {len(self.inputs)} inputs, "
            f"{len(self.outputs)} outputs>"
        )

    def to_scipy(self) -> Any:
        """``scipy.signal.StateSpace(A, B, C, D)`` (scipy's class holds no names: the order of
        the states, inputs and outputs is ``states``, ``inputs`` and ``outputs``)."""
        from scipy import signal

        return signal.StateSpace(*self)

    def to_control(self) -> Any:
        """A python-control ``StateSpace`` with the names of the states, inputs and outputs
        (needs the ``control`` package)."""
        try:
            import control
        except ImportError as error:  # pragma: no cover - exercised without the package
            raise ImportError("to_control needs python-control: pip install control") from error
        return control.ss(*self, states=self.states, inputs=self.inputs, outputs=self.outputs)


def state_space(car: Car) -> StateSpace:
    """The car's state space with named rows.

    Parameters
    ----------
    car : Car
        The car (its linear model, as :func:`modes` takes it).

    Returns
    -------
    StateSpace
        ``A, B, C, D`` with ``x = [q; q̇]``, ``y = [q; q̇; q̈]`` and the four road heights in.

    Examples
    --------
    >>> A, B, C, D = state_space(Car())
    >>> A.shape, B.shape
    ((28, 28), (28, 4))
    """
    return StateSpace(car.matrices())

