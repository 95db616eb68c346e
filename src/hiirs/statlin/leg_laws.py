"""The rectifier legs' laws of the statistical linearisation, by name (a module without imports,
so that the command line and the sweep specifications can check a name cheaply).

* ``"relay"``: every reversal of the chamber flow passed at once, less the trapped oil's ``C J``;
* ``"stick-slip"``: the relay that sticks in the dead band a fraction of the time
  (:func:`hiirs.statlin.equivalent.stick_fraction`);
* ``"stick-slip-remnant"``: that law with the relay's switching remnant driving the
  fluctuation problem (:mod:`hiirs.statlin.remnant`);
* ``"relay-pulsation"``: the relay with the resistance the legs' pulsation adds, and the
  pulsation's share of the accumulators' gas fluctuation (:mod:`hiirs.statlin.pulsation`).
"""

from __future__ import annotations

__all__ = ["LEG_LAWS", "STICKING_LAWS", "REMNANT_LAWS", "PULSATION_LAWS", "CIRCUIT_LEG_LAWS"]

#: every leg law
LEG_LAWS = ("relay", "stick-slip", "stick-slip-remnant", "relay-pulsation")
#: the laws whose legs stick
STICKING_LAWS = ("stick-slip", "stick-slip-remnant")
#: the laws whose fluctuation problem carries the remnant (its variance added beside the circuit)
REMNANT_LAWS = ("stick-slip-remnant",)
#: the laws whose legs carry the pulsation's resistance
PULSATION_LAWS = ("relay-pulsation",)
#: the laws whose statistics are all those of their equivalent circuit (what a sweep, the
#: design report and ``hiirs road`` evaluate)
CIRCUIT_LEG_LAWS = tuple(law for law in LEG_LAWS if law not in REMNANT_LAWS)
