"""Roads for :func:`fullcar.simulate` and :func:`fullcar.sweep`: the paper's sine, obstacles,
ISO 8608 random roads and measured profiles. Settings in SI units, as in road files.

>>> from fullcar import roads
>>> roads.iso8608(cls="C", seed=7).settings
{'class': 'C', 'seed': 7}
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple

__all__ = ["Road", "paper_sine", "bump", "step", "pothole", "iso8608", "measured"]


@dataclass(frozen=True, repr=False)
class Road:
    """A road: its kind and its settings (those not given keep their defaults). Settings keep
    their types: a number given as a string is refused when the road is built, as in a road
    file."""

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


def _given(**settings: Any) -> Dict[str, Any]:
    return {k: v for k, v in settings.items() if v is not None}


def paper_sine(amplitude=None, lambda_=None, length=None, s_1=None, s_2=None, s_3=None, s_4=None) -> Road:
    """The paper's road (eq. 20): ``A sin(π (x − s_i)/λ)`` for ``L`` metres after each wheel's
    lag ``s_i``; unset lags follow ``λ`` and the wheelbase, ``(0, λ/2, a+b, a+b+λ/2)``."""
    return Road(
        "paper-sine",
        _given(amplitude=amplitude, **{"lambda": lambda_}, length=length, s_1=s_1, s_2=s_2, s_3=s_3, s_4=s_4),
    )


def bump(height=None, length=None, start=None, shape=None, side=None) -> Road:
    """A bump: ``height`` (m), ``length`` (m), ``start`` (m), ``shape`` ``"half-sine"`` or
    ``"cosine"``, ``side`` ``"both"``, ``"left"`` or ``"right"``."""
    return Road("bump", _given(height=height, length=length, start=start, shape=shape, side=side))


def step(height=None, length=None, start=None, side=None) -> Road:
    """A rounded step (half a cosine) of ``height`` (m, negative: down) over ``length`` (m)."""
    return Road("step", _given(height=height, length=length, start=start, side=side))


def pothole(depth=None, length=None, start=None, side=None) -> Road:
    """A cosine dip of ``depth`` (m) over ``length`` (m)."""
    return Road("pothole", _given(depth=depth, length=length, start=start, side=side))


def iso8608(
    cls=None,
    seed=None,
    n_min=None,
    n_max=None,
    components=None,
    correlation=None,
    coherence=None,
    track_width=None,
    synthesis=None,
) -> Road:
    """An ISO 8608 random road of class ``cls`` (``"A"``..``"H"``), seeded (the same seed gives
    the same road, bit for bit), over wavenumbers ``n_min``..``n_max`` (cycles/m), the tracks
    correlated ``correlation`` (0 to 1) with ``coherence="constant"`` (the default), or as the
    tracks of an isotropic surface ``track_width`` m apart with ``coherence="isotropic"``;
    synthesised by one inverse FFT (``synthesis="fft"``, the default) or as ``components``
    log-spaced cosines summed point by point (``synthesis="cosines"``, earlier versions' roads
    bit for bit)."""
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
    """A measured profile: distances (m, increasing) and the right and left track heights (m),
    linear between samples, the last heights held after the end."""
    return Road("measured", {}, ([float(d) for d in distance], [float(h) for h in right], [float(h) for h in left]))
