"""Validated configuration: immutable values in SI units."""

from __future__ import annotations

from dataclasses import dataclass

from hiirs.elements import Fluid
from hiirs.errors import ConfigError
from hiirs.mechanics import HalfCar, Vehicle
from hiirs.network import Network
from hiirs.system import Chamber

__all__ = ["TraditionalSuspension", "CylinderSpec", "RoadSettings", "AnalysisSettings",
           "Assumption", "Config"]


@dataclass(frozen=True)
class TraditionalSuspension:
    """The comparison car's conventional suspension.

    Attributes
    ----------
    spring_stiffness : float
        Spring of every strut in N/m.
    damper : float
        Damper of every strut in N·s/m.
    anti_roll_bars : tuple of (str, float)
        Stiffness (N/m) of the vehicle's anti-roll bars by name, for a general vehicle
        (``()``: the bars as the vehicle declares them; the half car has none).
    """

    spring_stiffness: float
    damper: float
    anti_roll_bars: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class CylinderSpec:
    """A double-acting cylinder: piston areas (m²), stroke (m), piston leakage (Pa·s/m³)."""

    upper_area: float
    lower_area: float
    stroke: float
    leakage_resistance: float


@dataclass(frozen=True)
class RoadSettings:
    """Road description shared by the random-response analyses.

    Attributes
    ----------
    waviness : float
        Exponent w of ``S_q(n) ∝ n^(-2w)``.
    coherence : str
        ``"isotropic"`` (paper Eq. 54), ``"coherent"`` or ``"independent"``.
    track : float
        Distance between the left and right wheel tracks in m.
    """

    waviness: float
    coherence: str
    track: float


@dataclass(frozen=True)
class AnalysisSettings:
    """Frequency band (Hz) of RMS values and power integrals."""

    band_low: float
    band_high: float

    @property
    def band(self) -> tuple[float, float]:
        """``(band_low, band_high)`` in Hz."""
        return (self.band_low, self.band_high)


@dataclass(frozen=True)
class Assumption:
    """A value the paper does not state: its key, the value as written, and why."""

    key: str
    value: str
    reason: str


@dataclass(frozen=True, eq=False)
class Config:
    """A complete, validated configuration.

    Attributes
    ----------
    name : str
        ``meta.name``.
    vehicle : HalfCar or Vehicle
        HIIRS car: the paper's half car (its wheel stations have no passive damper), or a
        general vehicle on struts (:mod:`hiirs.config.vehicle`).
    traditional : TraditionalSuspension
    fluid : Fluid
    cylinders : tuple of (str, CylinderSpec)
    components : tuple of (str, element)
    network : Network
        The circuit, ports being the four chambers.
    chambers : tuple of Chamber
    road : RoadSettings
    analysis : AnalysisSettings
    assumptions : tuple of Assumption
    toml : str
        The effective configuration as TOML (what ``hiirs config show`` prints).
    """

    name: str
    vehicle: HalfCar | Vehicle
    traditional: TraditionalSuspension
    fluid: Fluid
    cylinders: tuple[tuple[str, CylinderSpec], ...]
    components: tuple[tuple[str, object], ...]
    network: Network
    chambers: tuple[Chamber, ...]
    road: RoadSettings
    analysis: AnalysisSettings
    assumptions: tuple[Assumption, ...]
    toml: str

    def component(self, name: str) -> object:
        """A component (element) by name.

        Parameters
        ----------
        name : str
            Key of the component in the ``[components]`` table.

        Returns
        -------
        object
            The element (:class:`~hiirs.elements.Pipeline`, :class:`~hiirs.elements.Accumulator`, …).

        Raises
        ------
        ConfigError
            If there is no component of that name; keyed ``components.<name>``, the
            message lists the known names.
        """
        return _lookup(self.components, "components", name)

    def cylinder(self, name: str) -> CylinderSpec:
        """A cylinder by name (a key of ``[cylinders]``).

        Parameters
        ----------
        name : str
            Key of the cylinder in the ``[cylinders]`` table.

        Returns
        -------
        CylinderSpec

        Raises
        ------
        ConfigError
            If there is no cylinder of that name; keyed ``cylinders.<name>``, the message
            lists the known names.
        """
        return _lookup(self.cylinders, "cylinders", name)

    def _rows(self) -> list[tuple[str, str, str | None]]:
        """``(key, value as written, assumption reason or None)`` of every effective value."""
        import tomllib

        from hiirs.config.tomlout import dumps
        from hiirs.config.tree import leaves

        tree = tomllib.loads(self.toml)
        reasons = {a.key: a.reason for a in self.assumptions}
        out = []
        for key, v in leaves({k: t for k, t in tree.items() if k != "assumptions"}).items():
            text = v if isinstance(v, str) else dumps({"v": v})[4:].strip()
            out.append((key, text, reasons.get(key)))
        return out

    def to_dataframe(self):
        """The effective values and their assumptions as a table (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            Index ``key`` (dotted, as ``hiirs config show`` writes it), columns ``value``
            (as written, units included) and ``assumption`` (the reason of a stated
            assumption, missing otherwise).
        """
        from hiirs.output.frames import require

        pd = require("pandas", "Config.to_dataframe()")
        rows = self._rows()
        return pd.DataFrame({"value": [v for _, v, _ in rows], "assumption": [a for _, _, a in rows]},
                            index=pd.Index([k for k, _, _ in rows], name="key"))

    def _repr_html_(self) -> str:
        """The effective values (assumed ones marked) and the assumptions with their reasons."""
        from hiirs.output import html

        rows = self._rows()
        values = html.table([(k, v, "assumed" if a else "") for k, v, a in rows],
                            header=("key", "value", ""), caption=f"effective values ({len(rows)})")
        assumed = html.table([(a.key, a.value, a.reason) for a in self.assumptions],
                             header=("key", "value", "reason"),
                             caption=f"assumptions ({len(self.assumptions)})")
        return html.block(f"Config {self.name}", values, assumed)


def _lookup(pairs: tuple[tuple[str, object], ...], table: str, name: str):
    for key, value in pairs:
        if key == name:
            return value
    raise ConfigError(f"{table}.{name}", name, f"a name in [{table}], one of {[k for k, _ in pairs]}")
