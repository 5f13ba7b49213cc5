"""Quotient-space fault isolation (fdi_drake.fdi.isolation): Algorithms 1-2 of the paper."""

import itertools

import numpy as np
import pytest

from fdi_drake.fdi import isolation, isolation_result, qsfi_exhaustive, qsfi_fast, qsfi_subsets
from fdi_drake.fdi.isolation import (
    METHODS,
    IsolationResult,
    _exhaustive_reference,
    isolate,
    relative_scale,
    relative_scales,
    undecided,
    unexplained,
)
from fdi_drake.models.uuv3dof.parameters import (
    INDEX,
    NUM_PARAMETERS,
    PAPER_TRUE,
    PARAMETER_NAMES,
    from_overrides,
)

QSFI = ("exhaustive", "fast")


def _norm_E(x, h):
    """||E|| of Alg. 2 for two non-zero vectors."""
    q, p = x / np.linalg.norm(x), h / np.linalg.norm(h)
    return np.linalg.norm(p - q * (q @ p))


def _near_threshold(rng, x_kept, target):
    """A vector at exactly ||E|| = target from x_kept (random direction and scale)."""
    q = x_kept / np.linalg.norm(x_kept)
    u = rng.normal(size=q.size)
    u -= q * (q @ u)
    u /= np.linalg.norm(u)
    return (np.sqrt(1.0 - target**2) * q + target * u) * rng.uniform(0.3, 3.0)


def _random_case(rng, n_lo, n_hi, k_hi):
    """Nominal, estimate, eps, k_max: scaled copies with faults, shared zeros, noise and,
    often, a subset whose ||E|| is within 1e-3 (relative) of eps."""
    n = int(rng.integers(n_lo, n_hi + 1))
    x = rng.normal(size=n) * rng.choice([0.3, 1.0, 3.0], size=n)
    scale = rng.choice([-2.0, 0.5, 1.0, 3.7])
    h = scale * x + rng.normal(size=n) * rng.choice([0.0, 1e-4, 1e-2])
    n_fault = int(rng.integers(0, min(5, n - 1)))
    faulty = rng.choice(n, n_fault, replace=False)
    h[faulty] = h[faulty] * rng.choice([0.0, 0.5, 1.5, -1.0], size=n_fault)
    zeros = rng.random(n) < 0.2
    x[zeros] = h[zeros] = 0.0
    if not np.any(x):
        x[0] = 1.0
    eps = float(rng.choice([0.02, 0.05, 0.1, 0.2]))
    near = None
    if rng.random() < 0.4:
        C = rng.choice(n, int(rng.integers(1, min(3, n - 2) + 1)), replace=False)
        kept = np.setdiff1d(np.flatnonzero(x), C)
        if kept.size >= 2:
            target = eps * (1.0 + rng.choice([-1.0, 1.0]) * rng.uniform(1e-6, 1e-3))
            h[kept] = _near_threshold(rng, x[kept], target)
            h[C] = rng.normal(size=C.size)
            h[zeros & ~np.isin(np.arange(n), C)] = 0.0
            near = (kept, target)
    return x, h, eps, int(rng.integers(0, k_hi + 1)), near


def _check_invariants(result, x, h):
    n = x.size
    assert result.flags.shape == (n,)
    if result.k is None:
        assert np.all(result.flags == -1)
        return
    assert set(np.unique(result.flags)) <= {0, result.k}
    if result.k == 0:
        assert np.all(result.flags == 0)
    else:
        # Only indices removed by every passing subset are flagged: at most k, maybe none
        # (several incompatible fault sets of size k explain the estimate).
        assert np.count_nonzero(result.flags) <= result.k
    # "Scaled zero parameters were not flagged" (Fig. 4).
    assert np.all(result.flags[(x == 0) & (h == 0)] == 0)


def _paper_faults(scale=2.3):
    two = from_overrides(PAPER_TRUE, {"a11": 0.5 * PAPER_TRUE[INDEX["a11"]],
                                      "a31": 0.5 * PAPER_TRUE[INDEX["a31"]]})
    five = from_overrides(two, {n: 1.5 * PAPER_TRUE[INDEX[n]]
                                for n in ("d2_11", "d2_22", "d2_33")})
    return scale * two, scale * five


# ----------------------------------------------------------------------- paper examples
@pytest.mark.parametrize("method", QSFI)
def test_fig1_example(method):
    result = isolate([1.0, 2.0, 3.0], [1.0, 2.0, 1.5], method, eps=0.05)
    np.testing.assert_array_equal(result.flags, [0, 0, 1])
    assert result.k == 1
    assert result == _exhaustive_reference([1.0, 2.0, 3.0], [1.0, 2.0, 1.5], 0.05)


def test_fig1_projection_reasoning():
    # The whole-vector error is large, and the xy-plane quotient removes it exactly.
    x, h = np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 1.5])
    assert _norm_E(x, h) > 0.05
    assert _norm_E(x[:2], h[:2]) < 1e-12


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("nominal", [np.array([1.0, 2.0, 3.0]), PAPER_TRUE])
def test_no_fault_for_scaled_copy(method, nominal):
    result = isolate(nominal, 3.7 * nominal, method)
    assert result.k == 0
    np.testing.assert_array_equal(result.flags, np.zeros(nominal.size))


@pytest.mark.parametrize("method", METHODS)
def test_paper_two_parameter_actuator_fault(method):
    two, _ = _paper_faults()
    result = isolate(PAPER_TRUE, two, method)
    assert result.k == 2
    assert [PARAMETER_NAMES[i] for i in result.faulty] == ["a11", "a31"]
    assert np.all(result.flags[result.flags != 2] == 0)


@pytest.mark.parametrize("method", METHODS)
def test_paper_five_parameter_fault(method):
    _, five = _paper_faults()
    result = isolate(PAPER_TRUE, five, method)
    assert result.k == 5
    assert sorted(PARAMETER_NAMES[i] for i in result.faulty) == sorted(
        ["a11", "a31", "d2_11", "d2_22", "d2_33"])
    _check_invariants(result, PAPER_TRUE, five)
    # The 13 zero parameters of PAPER_TRUE stay 0 ("scaled zero parameters were not flagged").
    assert np.count_nonzero(PAPER_TRUE == 0) == 13
    assert np.all(result.flags[PAPER_TRUE == 0] == 0)


@pytest.mark.parametrize("method", METHODS)
def test_undecided_when_k_max_too_small(method):
    _, five = _paper_faults()
    result = isolate(PAPER_TRUE, five, method, k_max=4)
    assert result.k is None
    assert result == undecided(NUM_PARAMETERS)


@pytest.mark.parametrize("method", QSFI)
def test_undecided_when_nothing_passes(method):
    assert isolate([1.0, 2.0, 3.0], [1.0, 2.0, 1.5], method, k_max=0) == undecided(3)
    # Orthogonal leftovers at every level up to n - 1 (k_max beyond n is capped at n - 1).
    x, h = [1.0, 0.0, 0.0], [0.0, 1.0, 1.0]
    assert isolate(x, h, method, k_max=10) == undecided(3)
    assert _exhaustive_reference(x, h, 0.05, 10) == undecided(3)


def test_undecided_helper():
    result = undecided(4)
    np.testing.assert_array_equal(result.flags, [-1, -1, -1, -1])
    assert result.k is None
    with pytest.raises(ValueError, match="n"):
        undecided(-1)


# ------------------------------------------------------------------------- conventions
@pytest.mark.parametrize("method", QSFI)
def test_all_zero_kept_parts_pass(method):
    # Removing the three non-zero coordinates leaves nominal 0 and estimate 0: a pass.
    x, h = [1.0, 2.0, 0.0, 0.0], [0.0, 0.0, 5.0, 0.0]
    expected = IsolationResult(np.array([3, 3, 3, 0]), 3)
    assert _exhaustive_reference(x, h, 0.05, 5) == expected
    assert isolate(x, h, method) == expected


@pytest.mark.parametrize("method", QSFI)
def test_zero_estimate_is_not_a_match(method):
    # A kept estimate that is all zero against a non-zero nominal has ||E|| = 1.
    x, h = [1.0, 2.0, 3.0, 4.0], [0.0, 0.0, 3.0, 4.0]
    expected = IsolationResult(np.array([2, 2, 0, 0]), 2)
    assert _exhaustive_reference(x, h, 0.05, 5) == expected
    assert isolate(x, h, method) == expected


@pytest.mark.parametrize("method", QSFI)
def test_eps_above_one_never_faults(method):
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, h = rng.normal(size=6), rng.normal(size=6)
        assert isolate(x, h, method, eps=1.01).k == 0


@pytest.mark.parametrize("method", QSFI)
def test_huge_fault_uses_direct_sums(method):
    # Removing a coordinate that dominates the totals must not lose the kept sums.
    rng = np.random.default_rng(4)
    for _ in range(10):
        x = rng.normal(size=8)
        h = 1.7 * x + 1e-6 * rng.normal(size=8)
        j = int(rng.integers(8))
        h[j] = 1e9
        expected = _exhaustive_reference(x, h, 0.05, 3)
        assert expected.k == 1 and list(expected.faulty) == [j]
        assert isolate(x, h, method, k_max=3) == expected


# ----------------------------------------------------------- exhaustive == literal loop
def test_exhaustive_matches_reference_loop():
    rng = np.random.default_rng(20261212)
    levels, near_count = set(), 0
    for _ in range(800):
        x, h, eps, k_max, near = _random_case(rng, 6, 10, 4)
        if near is not None:
            kept, target = near
            value = _norm_E(x[kept], h[kept])
            assert abs(value - eps) < 1.001e-3 * eps and value != eps
            near_count += 1
        expected = _exhaustive_reference(x, h, eps, k_max)
        result = isolate(x, h, "exhaustive", eps, k_max)
        assert result == expected, (x, h, eps, k_max)
        _check_invariants(result, x, h)
        levels.add(result.k)
    assert near_count > 150
    assert {None, 0, 1, 2, 3} <= levels


def test_exhaustive_chunking_and_uncached_combinations(monkeypatch):
    monkeypatch.setattr(qsfi_exhaustive, "_CACHE_ENTRIES", 12)
    for n, k in [(6, 1), (7, 3), (9, 4), (5, 5), (8, 2)]:
        chunks = list(qsfi_exhaustive._combination_chunks(n, k, 5))
        assert all(c.shape[0] == k and 0 < c.shape[1] <= 5 for c in chunks)
        got = np.concatenate(chunks, axis=1).T
        np.testing.assert_array_equal(got, list(itertools.combinations(range(n), k)))
    monkeypatch.setattr(qsfi_exhaustive, "_CHUNK_ENTRIES", 7)
    rng = np.random.default_rng(5)
    for _ in range(40):
        x, h, eps, k_max, _ = _random_case(rng, 6, 9, 4)
        assert _chunked(x, h, eps, k_max) == _exhaustive_reference(x, h, eps, k_max)


def _chunked(x, h, eps, k_max):
    """The numpy (chunked) form of exhaustive."""
    x, h = np.asarray(x, float), np.asarray(h, float)
    problem = qsfi_subsets._Problem(x, h, eps, np.abs(x).max(), np.abs(h).max())
    return qsfi_exhaustive._isolate_exhaustive_chunked(problem, k_max)


def test_compiled_exhaustive_equals_the_chunked_numpy_form():
    # Same arithmetic, so the same results even on exact ties (small integers), all-zero
    # kept parts and cancelling sums (a huge entry, re-summed directly).
    rng = np.random.default_rng(9)
    levels = set()
    for trial in range(1500):
        n = int(rng.integers(2, 11))
        if trial % 3 == 0:
            x = rng.integers(-2, 3, size=n).astype(float)
            h = x * rng.choice([1.0, 1.0, 0.0, 2.0, -1.0], size=n)
        else:
            x = rng.normal(size=n)
            h = 1.5 * x + rng.choice([0.0, 1e-3, 0.1]) * rng.normal(size=n)
            if trial % 3 == 1:
                h[rng.integers(n, size=int(rng.integers(1, 3)))] = 1e9 * rng.choice([1, -1])
        if not np.any(x):
            x[0] = 1.0
        eps = float(rng.choice([0.01, 0.05, 0.2, 0.9]))
        k_max = int(rng.integers(0, n + 1))
        expected = _chunked(x, h, eps, k_max)
        assert isolate(x, h, "exhaustive", eps, k_max) == expected, (x, h, eps, k_max)
        levels.add(expected.k)
    assert {None, 0, 1, 2, 3} <= levels


# ------------------------------------------------------------------- fast == exhaustive
def test_fast_matches_exhaustive_random():
    rng = np.random.default_rng(77)
    levels = set()
    for _ in range(2000):
        x, h, eps, k_max, _ = _random_case(rng, 3, 14, 5)
        expected = isolate(x, h, "exhaustive", eps, k_max)
        assert isolate(x, h, "fast", eps, k_max) == expected, (x, h, eps, k_max)
        levels.add(expected.k)
    assert {None, 0, 1, 2, 3, 4} <= levels


def test_fast_matches_exhaustive_degenerate():
    # Small integers (exact ties, repeated and proportional entries), many zeros, large eps
    # and k_max up to n: fast and exhaustive share the subset test, so they agree even on ties.
    rng = np.random.default_rng(8)
    levels = set()
    for _ in range(1000):
        n = int(rng.integers(2, 10))
        x = rng.integers(-2, 3, size=n).astype(float)
        if rng.random() < 0.5:
            h = rng.integers(-2, 3, size=n).astype(float)
        else:
            h = x * rng.choice([1.0, 1.0, 1.0, 0.0, 2.0], size=n)
        if not np.any(x):
            x[0] = 1.0
        eps = float(rng.choice([0.01, 0.2, 0.5, 0.9, 1.0]))
        k_max = int(rng.integers(0, n + 2))
        expected = isolate(x, h, "exhaustive", eps, k_max)
        assert isolate(x, h, "fast", eps, k_max) == expected, (x, h, eps, k_max)
        _check_invariants(expected, x, h)
        levels.add(expected.k)
    assert len(levels) >= 6


def test_fast_matches_exhaustive_on_paper_parameters():
    rng = np.random.default_rng(2024)
    nonzero = np.flatnonzero(PAPER_TRUE)
    reached = []
    for _ in range(150):
        n_fault = int(rng.integers(1, 6))
        faulty = rng.choice(nonzero, n_fault, replace=False)
        h = PAPER_TRUE.copy()
        h[faulty] *= rng.choice([0.3, 0.5, 0.8, 1.3, 1.5, 2.0], size=n_fault)
        h *= rng.uniform(0.2, 5.0) * rng.choice([1.0, -1.0])
        h += rng.normal(size=h.size) * rng.choice([0.0, 1e-3, 1e-2]) * np.abs(h).max() / 5
        eps = float(rng.choice([0.02, 0.05, 0.1]))
        expected = isolate(PAPER_TRUE, h, "exhaustive", eps, 5)
        assert isolate(PAPER_TRUE, h, "fast", eps, 5) == expected, (h, eps)
        _check_invariants(expected, PAPER_TRUE, h)
        reached.append(expected.k)
    assert sum(k is not None and k >= 4 for k in reached) >= 15


def _noisy_case(rng, n):
    x = rng.normal(size=n) * rng.choice([0.3, 1.0, 3.0], size=n)
    x[rng.random(n) < 0.2] = 0.0
    h = x * (1.0 + rng.choice([0.0, 1e-3, 1e-2, 3e-2]) * rng.normal(size=n))
    faulty = rng.choice(n, int(rng.integers(0, 5)), replace=False)
    h[faulty] *= rng.choice([0.0, 0.5, 1.5, 3.0], size=faulty.size)
    return x, h * rng.choice([-1.0, 2.0]), float(rng.choice([0.005, 0.01, 0.02, 0.05]))


def test_fast_matches_exhaustive_larger_noisy():
    # Noise comparable to eps: many indices compete near the boundary, arcs get split.
    rng = np.random.default_rng(12)
    for _ in range(40):
        x, h, eps = _noisy_case(rng, int(rng.integers(40, 61)))
        expected = isolate(x, h, "exhaustive", eps, 3)
        assert isolate(x, h, "fast", eps, 3) == expected, (x, h, eps)


@pytest.mark.parametrize("u_max, depth", [(2, 3), (10**6, 0)])
def test_fast_exact_whatever_the_splitting(monkeypatch, u_max, depth):
    # Splitting arcs is only for speed: forcing it everywhere, or never, changes nothing.
    monkeypatch.setattr(qsfi_fast, "_U_MAX", u_max)
    monkeypatch.setattr(qsfi_fast, "_DEPTH", depth)
    rng = np.random.default_rng(13)
    for _ in range(150):
        x, h, eps, k_max, _ = _random_case(rng, 3, 12, 4)
        assert isolate(x, h, "fast", eps, k_max) == isolate(x, h, "exhaustive", eps, k_max)
    for _ in range(15):
        x, h, eps = _noisy_case(rng, 40)
        assert isolate(x, h, "fast", eps, 3) == isolate(x, h, "exhaustive", eps, 3)


def test_fast_large_vector():
    # Polynomial time: n = 200 with an 8-parameter fault (exhaustive would need C(200, 8)).
    rng = np.random.default_rng(9)
    x = rng.uniform(1.0, 5.0, size=200) * rng.choice([-1.0, 1.0], size=200)
    faulty = rng.choice(np.flatnonzero(np.abs(x) > 3.0), 8, replace=False)
    h = x.copy()
    h[faulty] *= rng.choice([0.3, 2.0], size=8)
    result = isolate(x, 1.9 * h, "fast", eps=0.02, k_max=8)
    assert result.k == 8
    np.testing.assert_array_equal(result.faulty, np.sort(faulty))


# ---------------------------------------------------------------------------- relative
@pytest.mark.parametrize("name", ["net_weight", "m22"])
def test_relative_sees_small_parameter_fault(name):
    theta_hat = 0.7 * from_overrides(PAPER_TRUE, {name: 1.3 * PAPER_TRUE[INDEX[name]]})
    result = isolate(PAPER_TRUE, theta_hat, "relative")
    assert result.k == 1
    assert list(result.faulty) == [INDEX[name]]
    # QS-FI does not: a 30 % change of a small parameter barely moves the direction.
    assert isolate(PAPER_TRUE, theta_hat, "exhaustive").k == 0


@pytest.mark.parametrize("scale", [0.01, 0.7, 3.7, 1e4, -2.3])
def test_relative_no_fault_for_scaled_copy(scale):
    assert isolate(PAPER_TRUE, scale * PAPER_TRUE, "relative") == isolation_result._no_fault(34)


def test_relative_scale_invariant():
    rng = np.random.default_rng(11)
    nonzero = np.flatnonzero(PAPER_TRUE)
    seen = set()
    for _ in range(100):
        n_fault = int(rng.integers(0, 6))
        faulty = rng.choice(nonzero, n_fault, replace=False)
        h = PAPER_TRUE * (1.0 + 1e-4 * rng.normal(size=PAPER_TRUE.size))
        h[faulty] *= rng.choice([0.5, 0.7, 1.4, 2.0, 0.0], size=n_fault)
        if rng.random() < 0.3:                      # a zero nominal that became non-zero
            h[INDEX["m12"]] = rng.choice([-0.5, 0.5])
        base = isolate(PAPER_TRUE, h, "relative", k_max=6)
        for c in (1e-3, 0.37, 2.3, 1e3, -2.3):
            assert isolate(PAPER_TRUE, c * h, "relative", k_max=6) == base
        seen.add(base.k)
    assert {0, 1, 2, 3, 4, 5} <= seen


def test_relative_zero_floor_and_undecided():
    theta_hat = PAPER_TRUE.copy()
    s_ref = np.median(np.abs(PAPER_TRUE[PAPER_TRUE != 0]))
    theta_hat[INDEX["m12"]] = 0.9 * 0.1 * s_ref      # below zero_floor * s_ref
    assert isolate(PAPER_TRUE, theta_hat, "relative").k == 0
    theta_hat[INDEX["m12"]] = 1.1 * 0.1 * s_ref      # above it
    result = isolate(PAPER_TRUE, theta_hat, "relative")
    assert result.k == 1 and list(result.faulty) == [INDEX["m12"]]
    assert isolate(PAPER_TRUE, theta_hat, "relative", zero_floor=0.2).k == 0
    assert isolate(PAPER_TRUE, theta_hat, "relative", k_max=0) == undecided(34)
    # Zero parameters (nominal and estimate zero) are never flagged.
    assert np.all(result.flags[(PAPER_TRUE == 0) & (theta_hat == 0)] == 0)


def test_relative_small_nonzero_parameter_has_no_floor():
    # net_weight (0.2) is 15 times smaller than s_ref: it is judged relative to itself.
    theta_hat = from_overrides(PAPER_TRUE, {"net_weight": 0.2 * 1.25})
    assert list(isolate(PAPER_TRUE, theta_hat, "relative").faulty) == [INDEX["net_weight"]]
    theta_hat = from_overrides(PAPER_TRUE, {"net_weight": 0.2 * 1.15})
    assert isolate(PAPER_TRUE, theta_hat, "relative").k == 0


def test_relative_tolerance_is_a_parameter():
    theta_hat = from_overrides(PAPER_TRUE, {"m22": 1.15})
    assert isolate(PAPER_TRUE, theta_hat, "relative", rel_tol=0.1).k == 1
    assert isolate(PAPER_TRUE, theta_hat, "relative", rel_tol=0.2).k == 0


def test_relative_per_parameter_tolerances():
    # m22 up 15 %: flagged under a 10 % tolerance of its own, whatever the scalar says.
    theta_hat = from_overrides(PAPER_TRUE, {"m22": 1.15, "net_weight": 0.2 * 1.25})
    tols = np.full(NUM_PARAMETERS, 0.2)
    assert [PARAMETER_NAMES[i] for i in isolate(PAPER_TRUE, theta_hat, "relative",
                                                 rel_tol=tols).faulty] == ["net_weight"]
    tols[INDEX["m22"]] = 0.1
    tols[INDEX["net_weight"]] = 0.3
    assert [PARAMETER_NAMES[i] for i in isolate(PAPER_TRUE, theta_hat, "relative",
                                                 rel_tol=tols).faulty] == ["m22"]
    # A zero nominal is judged on its own floor; rel_tol's entry there is not read.
    s_ref = np.median(np.abs(PAPER_TRUE[PAPER_TRUE != 0]))
    theta_hat = from_overrides(PAPER_TRUE, {"m12": 0.05 * s_ref})
    floors = np.full(NUM_PARAMETERS, 0.1)
    assert isolate(PAPER_TRUE, theta_hat, "relative", zero_floor=floors).k == 0
    floors[INDEX["m12"]] = 0.04
    tols[INDEX["m12"]] = 100.0
    result = isolate(PAPER_TRUE, theta_hat, "relative", rel_tol=tols, zero_floor=floors)
    assert list(result.faulty) == [INDEX["m12"]]
    # Scalars equal to uniform arrays.
    h = _paper_faults()[1]
    assert isolate(PAPER_TRUE, h, "relative", rel_tol=np.full(NUM_PARAMETERS, 0.2),
                   zero_floor=np.full(NUM_PARAMETERS, 0.1)) == isolate(PAPER_TRUE, h, "relative")


def test_wide_tolerance_inlier_does_not_drag_the_scale():
    # m22 30 % off but within its own 45 %; the rest known to 1 %. An unweighted refit
    # would pull the scale 1 % towards m22 and flag everything else.
    theta_hat = from_overrides(PAPER_TRUE, {"m22": 1.3})
    tols = np.full(NUM_PARAMETERS, 0.01)
    tols[INDEX["m22"]] = 0.45
    assert isolate(PAPER_TRUE, theta_hat, "relative", rel_tol=tols).k == 0
    assert relative_scale(PAPER_TRUE, theta_hat, rel_tol=tols) == pytest.approx(1.0, abs=1e-3)


def test_relative_scale_is_the_fitted_scale():
    theta_hat = 2.5 * from_overrides(PAPER_TRUE, {"a11": 0.5, "a31": 0.5})
    assert relative_scale(PAPER_TRUE, theta_hat) == pytest.approx(2.5)   # faults left out
    assert relative_scale(PAPER_TRUE, -theta_hat) == pytest.approx(-2.5)


# ------------------------------------------------------ relative, one scale per block
# Two blocks of parameters that share no row of W: each keeps a scale of its own.
BLOCK_X = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.5])
BLOCKS = np.array([0, 0, 0, 0, 1, 1, 1])


def _two_scales(a, b):
    return np.where(BLOCKS == 0, a, b) * BLOCK_X


def test_one_scale_flags_a_block_that_moved_by_its_own_scale():
    # Block 1 6 % up relative to block 0, no fault: the common scale (the median ratio,
    # 1) flags all of block 1 under 2 % tolerances; one scale per block flags nothing.
    h = _two_scales(1.0, 1.06)
    assert list(isolate(BLOCK_X, h, "relative", rel_tol=0.02).faulty) == [4, 5, 6]
    assert isolate(BLOCK_X, h, "relative", rel_tol=0.02, scale_blocks=BLOCKS).k == 0
    np.testing.assert_allclose(relative_scales(BLOCK_X, h, 0.02, scale_blocks=BLOCKS),
                               [1.0] * 4 + [1.06] * 3)


@pytest.mark.parametrize("index, factor", [(1, 1.3), (5, 0.7), (6, 1.05)])
def test_per_block_flags_a_real_change_inside_either_block(index, factor):
    h = _two_scales(0.8, 0.8 * 1.06)
    h[index] *= factor
    result = isolate(BLOCK_X, h, "relative", rel_tol=0.02, scale_blocks=BLOCKS)
    assert result.k == 1 and list(result.faulty) == [index]


def test_per_block_is_invariant_to_each_block_s_own_scale():
    rng = np.random.default_rng(3)
    seen = set()
    for _ in range(50):
        h = BLOCK_X * (1.0 + 1e-4 * rng.normal(size=7))
        faulty = rng.choice(7, int(rng.integers(0, 3)), replace=False)
        h[faulty] *= rng.choice([0.5, 1.4], size=faulty.size)
        base = isolate(BLOCK_X, h, "relative", rel_tol=0.02, scale_blocks=BLOCKS)
        for a, b in ((2.0, 1.1), (0.3, -4.0), (-1.0, 7.0)):
            scaled = h * np.where(BLOCKS == 0, a, b)
            assert isolate(BLOCK_X, scaled, "relative", rel_tol=0.02,
                           scale_blocks=BLOCKS) == base
        seen.add(base.k)
    assert {0, 1, 2} <= seen


def test_a_block_without_non_zero_nominal_takes_the_largest_block_s_scale():
    x = np.array([1.0, 2.0, 3.0, 4.0, 0.0, 0.0])
    blocks = np.array([0, 0, 0, 1, 2, 2])
    # s_ref = |s| median|x| = 2.5 s; the zero block's estimates judged at block 0's s = 2
    h = np.array([2.0, 4.0, 6.0, 3.0 * 4.0, 0.9 * 0.1 * 5.0, 1.1 * 0.1 * 5.0])
    np.testing.assert_allclose(relative_scales(x, h, scale_blocks=blocks),
                               [2.0, 2.0, 2.0, 3.0, 2.0, 2.0])
    assert list(isolate(x, h, "relative", scale_blocks=blocks).faulty) == [5]


def test_one_block_is_the_common_scale_and_a_zero_block_scale_is_undecided():
    h = _paper_faults()[1]
    assert isolate(PAPER_TRUE, h, "relative", scale_blocks=np.zeros(34, dtype=int)) \
        == isolate(PAPER_TRUE, h, "relative")
    assert relative_scale(PAPER_TRUE, h) == relative_scales(PAPER_TRUE, h)[0]
    zero_block = _two_scales(1.0, 0.0)
    assert isolate(BLOCK_X, zero_block, "relative", scale_blocks=BLOCKS) == undecided(7)
    assert list(isolate(BLOCK_X, zero_block, "relative").faulty) == [4, 5, 6]


@pytest.mark.parametrize("blocks, method, match", [
    ([0, 1], "relative", "7 integer labels"),
    (BLOCKS.astype(float), "relative", "integer labels"),
    (BLOCKS, "fast", "relative method"),
])
def test_bad_scale_blocks(blocks, method, match):
    with pytest.raises(ValueError, match=match) as info:
        isolate(BLOCK_X, BLOCK_X, method, scale_blocks=blocks)
    assert "\n" not in str(info.value)


def test_unexplained_result_and_statuses():
    result = unexplained(4)
    assert result.k == isolation.UNEXPLAINED and result.status == "unexplained"
    assert list(result.flags) == [-1] * 4 and not result.faulty.size
    assert result != undecided(4)
    assert undecided(4).status == "undecided"
    assert isolate([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]).status == "healthy"
    assert isolate([1.0, 2.0, 3.0], [1.0, 2.0, 1.5]).status == "fault"


# -------------------------------------------------------------------- result & arguments
def test_result_is_immutable_and_comparable():
    result = isolate([1.0, 2.0, 3.0], [1.0, 2.0, 1.5])
    with pytest.raises(ValueError):
        result.flags[0] = 5
    same = IsolationResult([0, 0, 1], 1)
    assert result == same and hash(result) == hash(same)
    assert result != IsolationResult([0, 0, 1], 2)
    assert result.flags.dtype.kind == "i"


@pytest.mark.parametrize("scale", [1.0, 1e200, 1e-200])   # the extremes are rescaled
@pytest.mark.parametrize("method", METHODS)
def test_inputs_are_read_not_written(method, scale):
    # Float arrays are used without a copy: read-only ones would raise if written to.
    x = scale * PAPER_TRUE
    h = scale * _paper_faults()[1]
    expected = isolate(x.copy(), h.copy(), method)
    for v in (x, h):
        v.setflags(write=False)
    assert isolate(x, h, method) == expected
    np.testing.assert_array_equal(h, scale * _paper_faults()[1])
    assert {PARAMETER_NAMES[i] for i in expected.faulty} == {
        "a11", "a31", "d2_11", "d2_22", "d2_33"}


@pytest.mark.parametrize("kwargs, name", [
    (dict(method="magic"), "method"),
    (dict(theta_hat=[1.0, 2.0]), "length"),
    (dict(theta_hat=[1.0, np.nan, 3.0]), "theta_hat"),
    (dict(theta_nominal=[1.0, np.inf, 3.0]), "theta_nominal"),
    (dict(theta_nominal=[[1.0, 2.0, 3.0]]), "theta_nominal"),
    (dict(theta_nominal=[], theta_hat=[]), "theta_nominal"),
    (dict(theta_nominal=[0.0, 0.0, 0.0]), "theta_nominal"),
    (dict(theta_hat=["a", "b", "c"]), "theta_hat"),
    (dict(k_max=-1), "k_max"),
    (dict(k_max=2.5), "k_max"),
    (dict(eps=0.0), "eps"),
    (dict(eps=-0.1), "eps"),
    (dict(eps=np.nan), "eps"),
    (dict(rel_tol=0.0), "rel_tol"),
    (dict(zero_floor=-1.0), "zero_floor"),
    (dict(rel_tol=[0.1, 0.2]), "rel_tol"),
    (dict(rel_tol=[0.1, 0.0, 0.2]), "rel_tol"),
    (dict(zero_floor=[0.1, np.nan, 0.2]), "zero_floor"),
])
@pytest.mark.parametrize("method", METHODS)
def test_bad_arguments(kwargs, name, method):
    args = dict(theta_nominal=[1.0, 2.0, 3.0], theta_hat=[1.0, 2.0, 1.5], method=method)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name) as info:
        isolate(**args)
    assert "\n" not in str(info.value)
