"""Integrators: hiirs's own Radau IIA on a semilinear system, the driver every method shares, and the method names."""
