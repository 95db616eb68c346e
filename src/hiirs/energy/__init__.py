"""Energy harvesting of the HIIRS under random road input (paper section 4).

* :mod:`hiirs.energy.motor`: transfer functions from the road to every motor-generator's
  flow, speed, EMF, current, torque and pressure drop (Eq. 56);
* :mod:`hiirs.energy.power`: exact mean powers (harvested ``R_e E[I²]`` and dissipated in
  every element) as integrals of cross-spectra;
* :mod:`hiirs.energy.balance`: the energy balance, per frequency and integrated;
* :mod:`hiirs.energy.traces`: seeded time traces of ``Q_M``, ``I`` and ``R_e I²``
  (Figure 10, Eq. 60);
* :mod:`hiirs.energy.tradeoff`: power versus load resistance, comfort versus power
  trade-offs, PNG plots, and the paper's Table 7.
"""

from hiirs.energy.balance import EnergyBalance, energy_balance
from hiirs.energy.motor import MotorResponse, motor_branches, motor_response
from hiirs.energy.traces import PowerTrace, power_trace
from hiirs.energy.tradeoff import (
    TABLE7_CONCLUSION_W,
    TABLE7_PAPER_W,
    Table7,
    TradeoffResult,
    plot_power_vs_comfort,
    plot_power_vs_load,
    replace_elements,
    table7,
    tradeoff_study,
    with_design,
)
from hiirs.energy.power import (
    DEFAULT_BAND,
    PowerResult,
    PowerSpectra,
    cross_density,
    log_grid,
    mean_power,
    power_spectra,
    road_mean_power,
    tyre_stations,
)

__all__ = [
    "DEFAULT_BAND",
    "EnergyBalance",
    "MotorResponse",
    "PowerResult",
    "PowerSpectra",
    "PowerTrace",
    "TABLE7_CONCLUSION_W",
    "TABLE7_PAPER_W",
    "Table7",
    "TradeoffResult",
    "cross_density",
    "energy_balance",
    "log_grid",
    "mean_power",
    "motor_branches",
    "motor_response",
    "plot_power_vs_comfort",
    "plot_power_vs_load",
    "power_spectra",
    "power_trace",
    "replace_elements",
    "road_mean_power",
    "table7",
    "tradeoff_study",
    "tyre_stations",
    "with_design",
]
