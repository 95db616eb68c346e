"""Road models from a configuration's ``[road]`` settings."""

from __future__ import annotations

from hiirs.errors import ConfigError
from hiirs.road.coherence import FullyCoherent, Independent, IsotropicCoherence
from hiirs.road.spectrum import RoadSpectrum

__all__ = ["coherence_model", "road_spectrum"]


def coherence_model(settings, name: str | None = None):
    """The left/right coherence model named in ``settings`` (or ``name`` when given).

    Parameters
    ----------
    settings : hiirs.config.RoadSettings
        ``coherence`` in {"isotropic", "coherent", "independent"}, ``track``, ``waviness``.
    name : str, optional
        Overrides ``settings.coherence``.
    """
    kind = settings.coherence if name is None else name
    if kind == "isotropic":
        return IsotropicCoherence(settings.track, settings.waviness)
    if kind == "coherent":
        return FullyCoherent()
    if kind == "independent":
        return Independent()
    raise ConfigError("road.coherence", kind, "one of ['isotropic', 'coherent', 'independent']")


def road_spectrum(settings, road_class: str) -> RoadSpectrum:
    """The ISO 8608 spectrum of ``road_class`` with the waviness of ``settings``.

    Parameters
    ----------
    settings : hiirs.config.RoadSettings
        Only ``waviness`` is used.
    road_class : str
        ISO 8608 class (``"A"`` … ``"H"``).

    Returns
    -------
    RoadSpectrum
    """
    return RoadSpectrum.iso8608(road_class, waviness=settings.waviness)
