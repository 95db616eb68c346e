"""The sweep the interrupt tests stop: 60 designs in chunks of 2, long enough that a 2-worker
pool is busy when the first chunk is done (tests/test_interrupts.py)."""

SPEC = """
[[parameters]]
key = "components.la.mean_pressure"
low = "0.1 MPa"
high = "0.4 MPa"
points = 60

[metrics]
names = ["heave_acc_rms", "bounce_frequency_hz"]
roads = [{class = "C", speed_kmh = 54}]
n_freq = 400

[output]
path = "out.csv"
chunk_size = 2
"""
