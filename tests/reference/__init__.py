"""Slow, independent references for the acceptance tests (per-frequency scalar loops, mpmath)."""
