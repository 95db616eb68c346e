"""Draws docs/figures/architecture.png (the layers of hiirs); run from the repository root."""

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyBboxPatch

LAYERS = [
    ("CLI, report", "cli/  report/  (one output layer, units, provenance)", "#e8e8e8"),
    ("analyses", "analysis/ (road response)  modal/ (certified modes)  energy/ (power balance)\n"
                 "sweep/ (designs batched)  calibration/   — all name outputs from outputs.py", "#dbe9f6"),
    ("coupled system", "system/coupled.py: owns the plan, B(s) = s²M + sC + K + s Wᵀ Y⁻¹ W, augmented matrix\n"
                       "system/response.py: H = B⁻¹F and every pressure and flow (design axis optional)", "#d5ecd4"),
    ("mechanics", "mechanics/vehicle.py: rigid body (DOF roles) on struts → M, C, K, K_r, C_r, kinematic rows\n"
                  "mechanics/halfcar.py, models.py: the half car, quarter car, three-strut body", "#fbe5c8"),
    ("network", "network/graph.py: nodes, branches, shunts   network/plan.py: elimination plan, compiled once,\n"
                "run on any array of s (frequency × design) → Y_port, log det Y_ii, every node", "#f6d5d5"),
    ("elements", "elements/: one TYPE declaration per element type (fields, units, bounds, energy category)\n"
                 "and one method (transfer(s) or admittance(s)), singular_points(s_min)", "#eadcf2"),
]

fig = Figure(figsize=(10, 6.2))
FigureCanvasAgg(fig)
ax = fig.add_axes((0, 0, 1, 1))
ax.set_xlim(0, 10)
ax.set_ylim(0, len(LAYERS) + 0.3)
ax.axis("off")
for k, (title, text, colour) in enumerate(LAYERS):
    y = len(LAYERS) - k - 1 + 0.15
    ax.add_patch(FancyBboxPatch((0.2, y), 9.6, 0.85, boxstyle="round,pad=0.02", fc=colour, ec="#555555"))
    ax.text(0.35, y + 0.62, title, fontsize=11, weight="bold", va="center")
    ax.text(0.35, y + 0.3, text, fontsize=8.5, va="center", family="monospace")
ax.text(9.75, len(LAYERS) + 0.1, "each layer uses only the layers below it; config/ builds layers 1-4 from TOML",
        fontsize=8, ha="right", style="italic")
fig.savefig("docs/figures/architecture.png", dpi=110)
