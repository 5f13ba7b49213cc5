"""The blocks of parameters that share rows of a model's regressor W_pa: each block's rows
involve no other parameter, so W theta = 0 leaves each block a free scale of its own
(``VehicleModel.scale_blocks``; the relative isolation's ``isolation.scales: per_block``)."""

import numpy as np


def rows_blocks(model, states=4, seed=0) -> np.ndarray:
    """The connected components of the parameters that share a row of W_pa: a label per
    parameter. Which entries of W_pa are non-zero is read at `states` random states and
    their negatives (v, vdot and xi negated: both signs of every command, for models
    whose columns are split by the command's sign), with a fixed seed: exact for any
    model whose entries vanish only on a set of measure zero. A parameter in no row (an
    all-zero column) joins the block with the most parameters."""
    rng = np.random.default_rng(seed)
    p = model.num_parameters
    present = np.zeros((model.nv, p), dtype=bool)
    for _ in range(states):
        vdot, v = rng.normal(size=model.nv), rng.normal(size=model.nv)
        q = model.normalize_q(rng.normal(size=model.nq))
        xi = rng.uniform(-1.0, 1.0, model.nu)
        for sign in (1.0, -1.0):
            w = np.abs(np.asarray(model.regressor(sign * vdot, sign * v, q, sign * xi)))
            present |= w > 1e-12 * w.max(axis=1, keepdims=True)
    parent = list(range(p))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for row in present:
        members = np.flatnonzero(row)
        for i in members[1:]:
            parent[root(int(i))] = root(int(members[0]))
    roots = np.array([root(i) for i in range(p)])
    alone = ~present.any(axis=0)
    if alone.any() and not alone.all():
        counts = np.bincount(roots[~alone], minlength=p)
        roots[alone] = int(np.argmax(counts))
    _, first, labels = np.unique(roots, return_index=True, return_inverse=True)
    order = np.argsort(np.argsort(first))               # labels by first parameter
    return order[labels].astype(int)
