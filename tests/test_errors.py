"""hiirs's exceptions travel between processes whole (process pools pickle what a task raises)."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import pytest

from hiirs.errors import ArgumentError, ConfigError, ModelError, NetworkError
from hiirs.numerics.parallel import process_context, stop_pool


def _raise(kind: str):
    if kind == "config":
        raise ConfigError("region", (-1e9, 0.0), "a finite rectangle")
    raise {"model": ModelError, "network": NetworkError, "argument": ArgumentError}[kind](f"a {kind} error")


@pytest.mark.parametrize("error", [ConfigError("vehicle.sprung_mass", -5.0, "a positive mass"),
                                   ModelError("s: shape (2, 2)"), NetworkError("dangling node"),
                                   ArgumentError("system: got 3")])
def test_a_pickled_error_is_the_same_error(error):
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error) and back.args == error.args
    if isinstance(error, ConfigError):
        assert (back.key, back.value, back.expected) == (error.key, error.value, error.expected)


def test_an_error_raised_in_a_worker_process_reaches_the_caller():
    pool = ProcessPoolExecutor(1, mp_context=process_context([]))
    try:
        for kind, cls in (("config", ConfigError), ("model", ModelError)):
            with pytest.raises(cls) as exc:
                pool.submit(_raise, kind).result()
            if cls is ConfigError:
                assert exc.value.key == "region"
        assert pool.submit(abs, -2).result() == 2          # the pool is not broken
    finally:
        stop_pool(pool)
