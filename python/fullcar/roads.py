"""Roads for :func:`fullcar.simulate` and :func:`fullcar.sweep`: the paper's sine, obstacles,
ISO 8608 random roads, measured profiles and OpenCRG surfaces. Settings in SI units, as in road
files.

>>> from fullcar import roads
>>> roads.iso8608(cls="C", seed=7).settings
{'class': 'C', 'seed': 7}
"""

from __future__ import annotations

import numbers
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple, Union

__all__ = ["Road", "paper_sine", "bump", "step", "pothole", "iso8608", "measured", "crg"]


@dataclass(frozen=True, repr=False)
class Road:
    """A road: its kind and its settings (those not given keep their defaults). Made by the
    functions of this module, which refuse a value of the wrong kind (a string for a number, a
    bool) with a ``TypeError``, as ``Car`` does; a value out of its range is a ``ValueError``
    when the road is built (by :func:`fullcar.simulate` or :func:`fullcar.sweep`)."""

    kind: str
    settings: Dict[str, Any] = field(default_factory=dict)
    profile: Optional[Tuple[Sequence[float], Sequence[float], Sequence[float]]] = None

    def __repr__(self) -> str:
        # A measured profile may hold millions of samples: its extent, not its values.
        if self.profile is not None:
            distance = self.profile[0]
            extent = f"{len(distance)} samples"
            if len(distance):
                extent += f" from {distance[0]:g} to {distance[-1]:g} m"
            return f"Road({self.kind!r}, {extent})"
        return f"Road({self.kind!r}, {self.settings!r})"


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"`{name}` must be a number (SI units), not {type(value).__name__} {value!r}")
    return float(value)


def _whole(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"`{name}` must be a whole number, not {type(value).__name__} {value!r}")
    return int(value)


def _word(name: str, value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(f"`{name}` must be a word (a string), not {type(value).__name__} {value!r}")
    return value


#: The kind of each setting of the roads here (numbers otherwise): checked when the road is
#: made, as ``Car`` checks its parameters (a TypeError); ranges are checked when it is built.
_KINDS = {"seed": _whole, "components": _whole, "shape": _word, "side": _word, "class": _word,
          "coherence": _word, "synthesis": _word}


def _given(**settings: Any) -> Dict[str, Any]:
    return {k: _KINDS.get(k, _number)(k, v) for k, v in settings.items() if v is not None}

Number = Optional[float]


def paper_sine(
    amplitude: Number = None,
    lambda_: Number = None,
    length: Number = None,
    s_1: Number = None,
    s_2: Number = None,
    s_3: Number = None,
    s_4: Number = None,
) -> Road:
    """The paper's road (eq. 20): ``A sin(π (x − s_i)/λ)`` for ``L`` metres after each wheel's
    lag ``s_i``.

    Parameters
    ----------
    amplitude : float, optional
        ``A``, m (default 0.1).
    lambda_ : float, optional
        ``λ``, m (default 5; the sine's period is 2λ).
    length : float, optional
        ``L``, the length of the sine section, m (default 25).
    s_1, s_2, s_3, s_4 : float, optional
        The wheels' lags, m (default ``0, λ/2, a+b, a+b+λ/2``: the left wheels half a wave
        after the right, the rear ones a wheelbase behind).

    Returns
    -------
    Road

    Examples
    --------
    >>> paper_sine(amplitude=0.05, lambda_=2.5).settings
    {'amplitude': 0.05, 'lambda': 2.5}
    """
    return Road(
        "paper-sine",
        _given(amplitude=amplitude, **{"lambda": lambda_}, length=length, s_1=s_1, s_2=s_2, s_3=s_3, s_4=s_4),
    )


def bump(
    height: Number = None,
    length: Number = None,
    start: Number = None,
    shape: Optional[str] = None,
    side: Optional[str] = None,
) -> Road:
    """A bump across the road.

    Parameters
    ----------
    height : float, optional
        m (default 0.1).
    length : float, optional
        Its length along the road, m (default 0.5).
    start : float, optional
        Where it begins, m from the front wheels' start (default 5).
    shape : str, optional
        ``"half-sine"`` (default) or ``"cosine"`` (one period of ``1 − cos``, smooth at both
        ends).
    side : str, optional
        ``"both"`` tracks (default), ``"left"`` or ``"right"`` only.

    Returns
    -------
    Road

    Examples
    --------
    >>> bump(height=0.08, side="left")
    Road('bump', {'height': 0.08, 'side': 'left'})
    """
    return Road("bump", _given(height=height, length=length, start=start, shape=shape, side=side))


def step(height: Number = None, length: Number = None, start: Number = None, side: Optional[str] = None) -> Road:
    """A rounded step: half a cosine up (or down) to a new level, held after it.

    Parameters
    ----------
    height : float, optional
        m, negative for a step down (default 0.05).
    length : float, optional
        The length of the rise, m (default 0.2).
    start : float, optional
        Where it begins, m (default 5).
    side : str, optional
        ``"both"`` tracks (default), ``"left"`` or ``"right"`` only.

    Returns
    -------
    Road
    """
    return Road("step", _given(height=height, length=length, start=start, side=side))


def pothole(depth: Number = None, length: Number = None, start: Number = None, side: Optional[str] = None) -> Road:
    """A pothole: a cosine dip.

    Parameters
    ----------
    depth : float, optional
        m, positive (default 0.05).
    length : float, optional
        m (default 0.5).
    start : float, optional
        Where it begins, m (default 5).
    side : str, optional
        ``"both"`` tracks (default), ``"left"`` or ``"right"`` only.

    Returns
    -------
    Road
    """
    return Road("pothole", _given(depth=depth, length=length, start=start, side=side))


def iso8608(
    cls: Optional[str] = None,
    seed: Optional[int] = None,
    n_min: Number = None,
    n_max: Number = None,
    components: Optional[int] = None,
    correlation: Number = None,
    coherence: Optional[str] = None,
    track_width: Number = None,
    synthesis: Optional[str] = None,
) -> Road:
    """An ISO 8608 random road: displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-2``, ``n0`` = 0.1
    cycles/m, on both tracks.

    Parameters
    ----------
    cls : str, optional
        The class, ``"A"`` (best) to ``"H"`` (default ``"C"``, ``Gd(n0)`` = 256e-6 m³).
    seed : int, optional
        The same seed gives the same road (default 0).
    n_min, n_max : float, optional
        The band, cycles/m (default 0.01 to 10).
    components : int, optional
        The number of log-spaced cosines, for ``synthesis="cosines"`` only (default 1000).
    correlation : float, optional
        The correlation of the left track with the right, 0 to 1 (default 0), with
        ``coherence="constant"``.
    coherence : str, optional
        ``"constant"`` (default) or ``"isotropic"``: the tracks of an isotropic surface
        ``track_width`` apart, each wavenumber correlated as such a surface makes it.
    track_width : float, optional
        m, for the isotropic coherence (default 1.5).
    synthesis : str, optional
        ``"fft"`` (default: one cosine per wavenumber of the road's FFT grid, one inverse FFT),
        ``"blocks"`` (such roads of one period each, cross-faded and made as the road is read:
        the same PSD, a few blocks held whatever the road's length) or ``"cosines"``
        (``components`` log-spaced cosines summed point by point: the roads of earlier
        versions, bit for bit).

    Returns
    -------
    Road

    Examples
    --------
    >>> iso8608(cls="D", seed=3).settings
    {'class': 'D', 'seed': 3}
    """
    return Road(
        "iso8608",
        _given(
            **{"class": cls},
            seed=seed,
            n_min=n_min,
            n_max=n_max,
            components=components,
            correlation=correlation,
            coherence=coherence,
            track_width=track_width,
            synthesis=synthesis,
        ),
    )


def measured(distance: Sequence[float], right: Sequence[float], left: Sequence[float]) -> Road:
    """A measured profile, linear between samples, the last heights held after the end.

    Parameters
    ----------
    distance : sequence of float
        m, increasing.
    right, left : sequence of float
        The right and left tracks' heights at those distances, m.

    Returns
    -------
    Road
        Its ``repr`` gives its extent, not its samples.

    Examples
    --------
    >>> measured([0.0, 10.0], [0.0, 0.01], [0.0, -0.01])
    Road('measured', 2 samples from 0 to 10 m)
    """
    return Road("measured", {}, ([float(d) for d in distance], [float(h) for h in right], [float(h) for h in left]))


def crg(file: Union[str, "os.PathLike[str]"], offset: Number = None, start: Number = None) -> Road:
    """An OpenCRG road surface (``.crg``, text or binary), read under each track as the car
    follows the reference line: the right wheels at ``v = offset − c``, the left ones at
    ``v = offset + d``, the rear ones a wheelbase behind; heights between the grid's nodes by
    the standard's bilinear interpolation, beyond its edges as the file's border modes say.
    Heights are measured from the surface under the centre line at the front axle's start.

    Parameters
    ----------
    file : str or path
        The OpenCRG file. It is read when the road is used (by :func:`fullcar.simulate`, on a
        Dask worker too), so that path must be reachable there.
    offset : float, optional
        How far the car's centre line runs left of the reference line, m (default 0).
    start : float, optional
        Where the front axle stands when the run starts, m along the reference line from its
        first cross section (default 0).

    Returns
    -------
    Road

    Examples
    --------
    >>> crg("belgian_block.crg", offset=0.2).settings
    {'file': 'belgian_block.crg', 'offset': 0.2}
    """
    if not isinstance(file, (str, os.PathLike)):
        raise TypeError(f"`file` must be a path, not {type(file).__name__} {file!r}")
    return Road("crg", {"file": os.fspath(file), **_given(offset=offset, start=start)})
