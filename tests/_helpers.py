"""Helpers shared by several test modules (imported as ``_helpers``: pytest puts this
folder on sys.path)."""

import os
import subprocess

import numpy as np

from fdi_drake.models.uuv3dof.parameters import INDEX, NUM_PARAMETERS, PAPER_TRUE

NOMINAL = np.array(PAPER_TRUE, dtype=float)


def scaled(**factors):
    """The paper's true parameters with the named ones multiplied by their factors."""
    theta = NOMINAL.copy()
    for name, factor in factors.items():
        theta[INDEX[name]] *= factor
    return theta


def ports(system):
    """({input name: size}, {output name: size}) of a Drake system."""
    inputs = {system.get_input_port(i).get_name(): system.get_input_port(i).size()
              for i in range(system.num_input_ports())}
    outputs = {system.get_output_port(i).get_name(): system.get_output_port(i).size()
               for i in range(system.num_output_ports())}
    return inputs, outputs


def random_theta(rng):
    """Random parameters with a well-conditioned, positive-definite mass matrix."""
    theta = rng.normal(size=NUM_PARAMETERS)
    theta[INDEX["m11"]] = 1.0 + rng.random()
    theta[INDEX["m22"]] = 1.0 + rng.random()
    theta[INDEX["m12"]] = 0.3 * rng.uniform(-1, 1)
    theta[INDEX["m33"]] = 0.5 + rng.random()
    return theta


def make_dry_run(root, *targets):
    """`make -n -o .venv/.installed TARGETS` in root: the recipe commands, not run (the
    virtual environment's set-up left out). Run outside the make that may be running the
    tests (`make test`): its MAKELEVEL would make the dry run print "Entering directory"
    lines among the commands."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("MAKELEVEL", "MAKEFLAGS", "MFLAGS")}
    return subprocess.run(["make", "--no-print-directory", "-n", "-o", ".venv/.installed",
                           *targets], cwd=root, capture_output=True, text=True, env=env)
