"""Energy harvesting of the HIIRS under random road input (paper section 4).

* :mod:`hiirs.energy.motor`: transfer functions from the road to every motor-generator's
  flow, speed, EMF, current, torque and pressure drop (Eq. 56);
* :mod:`hiirs.energy.power`: exact power densities (harvested ``R_e I²`` and dissipated
  in every element, by the element types' energy categories) from cross-spectra;
* :mod:`hiirs.energy.mean`: their band means (:func:`mean_power`, :func:`road_mean_power`);
* :mod:`hiirs.energy.band`: the default band, its log grid, band integrals;
* :mod:`hiirs.energy.balance`: the energy balance, per frequency and integrated;
* :mod:`hiirs.energy.traces`: seeded time traces of ``Q_M``, ``I`` and ``R_e I²``
  (Figure 10, Eq. 60);
* :mod:`hiirs.energy.tradeoff`: power versus a design variable and ride comfort;
  :mod:`hiirs.energy.plots`: their PNG plots;
* :mod:`hiirs.energy.table7`: the paper's Table 7 (paper values from :mod:`hiirs.paperdata`).

Every density and mean accepts a batched system (a design axis ``D``): arrays carry ``D``
after the frequency axis (densities) or in front (means).
"""

from hiirs.energy.balance import EnergyBalance, energy_balance
from hiirs.energy.mean import PowerResult, mean_power, road_mean_power, road_mean_powers
from hiirs.energy.motor import MotorResponse, motor_branches, motor_response
from hiirs.energy.plots import plot_power_vs_comfort, plot_power_vs_load
from hiirs.energy.power import PowerSpectra, cross_density, power_spectra, tyre_stations
from hiirs.energy.table7 import Table7, table7
from hiirs.energy.traces import PowerTrace, power_trace
from hiirs.energy.tradeoff import TradeoffResult, replace_elements, tradeoff_study, with_design

__all__ = [
    "EnergyBalance",
    "MotorResponse",
    "PowerResult",
    "PowerSpectra",
    "PowerTrace",
    "Table7",
    "TradeoffResult",
    "cross_density",
    "energy_balance",
    "mean_power",
    "motor_branches",
    "motor_response",
    "plot_power_vs_comfort",
    "plot_power_vs_load",
    "power_spectra",
    "power_trace",
    "replace_elements",
    "road_mean_power",
    "road_mean_powers",
    "table7",
    "tradeoff_study",
    "tyre_stations",
    "with_design",
]
