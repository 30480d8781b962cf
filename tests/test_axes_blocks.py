"""The loaded bang-bang solver gives every candidate the same answer whatever it is solved with.

``solve`` works in blocks of candidates and leaves converged candidates out of its iterations, so a
candidate's result must not depend on its neighbours: solved in blocks of 7, one by one, or all at once, every
output agrees (the segment tables padded as documented: accelerating-phase rows repeat the switch at the end,
braking-phase rows at the start).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_axes_ode import _random_axes, _solve, motor_chain

from motorsel.core.moves import bangbang

N = 60


@pytest.fixture(scope="module")
def axes() -> dict[str, np.ndarray]:
    return _random_axes(N, seed=11)


def _fields(res) -> dict[str, np.ndarray]:
    return {k: getattr(res, k) for k in res.__dataclass_fields__}


def _trim(key: str, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bring two segment tables to the same number of rows by the documented padding."""
    per_stage = ("peak_stage_torque", "stage_torque_square", "holding_stage_torque")  # (S, n), not segment tables
    if a.ndim < 2 or a.shape[0] == b.shape[0] or key in per_stage:
        return a, b
    m = max(a.shape[0], b.shape[0])

    def pad(x: np.ndarray) -> np.ndarray:
        extra = np.repeat(x[-1:] if key.startswith("accel_") else x[:1], m - x.shape[0], axis=0)
        return np.concatenate([x, extra] if key.startswith("accel_") else [extra, x])

    return pad(a), pad(b)


def test_blocks_do_not_change_any_result(axes, monkeypatch) -> None:
    whole = _fields(_solve(axes))
    monkeypatch.setattr(bangbang, "_BLOCK", 7)
    blocks = _fields(_solve(axes))
    assert np.count_nonzero(whole["reasons"] == 0) >= 0.9 * N
    for key, val in whole.items():
        a, b = _trim(key, val, blocks[key])
        assert a.shape == b.shape, key
        np.testing.assert_allclose(b, a, rtol=1e-14, atol=0, err_msg=key)


def test_one_candidate_alone_matches_the_batch(axes) -> None:
    whole = _fields(_solve(axes))
    for i in (0, 17, 42):
        one = _fields(_solve({k: v[i : i + 1] for k, v in axes.items()}))
        for key, val in whole.items():
            a, b = _trim(key, val[..., i : i + 1], one[key])
            np.testing.assert_allclose(b, a, rtol=1e-14, atol=0, err_msg=f"{key} of candidate {i}")


def test_a_candidate_converges_alone() -> None:
    """Regression: solved alone, this lowering axis (test_axes_properties' down case, candidate 697) used to get
    NO_CONVERGENCE: the peak-speed Newton demanded |f| <= 4e-16 x, below the rounding noise of the distance,
    and only passed in a batch because converged candidates kept iterating until all had converged."""
    n = 2000
    p = _random_axes(n, seed=7)
    gravity = np.abs(p["F"])
    p["F"] = -gravity + 0.3 * gravity * np.random.default_rng(1).random(n)
    res = _solve({k: v[697:698] for k, v in p.items()})
    assert res.reasons[0] == 0
    assert res.stop_time[0] == pytest.approx(p["ts"][697], rel=1e-13)


def _tiled(axes: dict[str, np.ndarray], times: int, seed: int = 3) -> dict[str, np.ndarray]:
    """Each axis ``times`` over, shuffled: a catalogue's variants of one winding and one gearhead ratio."""
    order = np.random.default_rng(seed).permutation(N * times)
    return {k: np.tile(v, times)[order] for k, v in axes.items()}


@pytest.mark.parametrize("collide", [False, True], ids=["distinct", "hash-collision"])
def test_each_distinct_candidate_solved_once_gives_the_same_bits(axes, monkeypatch, collide: bool) -> None:
    """Duplicated candidates are solved once and spread back (:mod:`motorsel.core.moves._distinct`): every
    output equal bit for bit to solving every row; where every row hashes alike (a forced collision), the
    exact check falls back to solving every row."""
    from motorsel.core.moves import _distinct

    p = _tiled(axes, 80)
    solved = []
    inner = bangbang._solve
    monkeypatch.setattr(bangbang, "_solve", lambda *a: solved.append(a[9]) or inner(*a))  # (a[9]: n)
    if collide:
        monkeypatch.setattr(_distinct, "_MUL", np.uint64(0))  # every row hashes to 0
    once = _fields(_solve(p))
    assert solved == [N * 80 if collide else N]
    monkeypatch.setattr(_distinct, "MIN_ROWS", 10**9)
    every = _fields(_solve(p))
    assert solved[-1] == N * 80
    for key, val in every.items():
        assert once[key].shape == val.shape and np.array_equal(once[key], val, equal_nan=True), key


def test_without_the_tables_every_other_output_is_the_same(axes) -> None:
    """``tables=False`` (the engine's checks) leaves the segment tables empty, ``(0, n)``, and every other output
    bit for bit as with them."""
    motor, chain = motor_chain(axes)
    whole = _fields(bangbang.solve(motor, chain, axes["dist"], axes["ts"], k_max=np.inf))
    bare = _fields(bangbang.solve(motor, chain, axes["dist"], axes["ts"], k_max=np.inf, tables=False))
    for key, val in whole.items():
        if key in bangbang._TABLES:
            assert bare[key].shape == (0, N), key
            assert val.shape[0] >= 1, key
        else:
            assert np.array_equal(bare[key], val), key
