"""Shared fixtures: the checkout's root, the `dyngen` command line (the Rust results every
function is compared against), random states."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED_URDF = os.path.abspath(os.path.join(ROOT, "..", "shared", "urdf"))


def robot(name):
    """A description of the checkout's `robots/`."""
    return os.path.join(ROOT, "robots", name)


def _find_cli():
    env = os.environ.get("DYNGEN_CLI")
    if env:
        return env
    for profile in ("release", "debug"):
        p = os.path.join(ROOT, "target", profile, "dyngen")
        if os.path.exists(p):
            return p
    return shutil.which("dyngen")


@pytest.fixture(scope="session")
def cli():
    """Runs the `dyngen` binary (DYNGEN_CLI, else target/{release,debug}/dyngen): returns
    (status, stdout, stderr). Without one, the tests that need it are skipped, unless
    DYNGEN_REQUIRE_CLI=1 (CI), where they fail."""
    path = _find_cli()
    if not path or not os.path.exists(path):
        if os.environ.get("DYNGEN_REQUIRE_CLI") == "1":
            pytest.fail("no dyngen binary: build it (cargo build -p dyngen-cli) or set DYNGEN_CLI")
        pytest.skip("no dyngen binary (set DYNGEN_CLI)")

    def run(*args):
        out = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        return out.returncode, out.stdout, out.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args):
        code, out, err = cli(*args)
        assert code == 0, err
        return json.loads(out)

    return run


def csv(x):
    return ",".join(repr(float(v)) for v in x)


def states(n, count, seed=0, scale=1.0):
    rng = np.random.default_rng(seed)
    return tuple(rng.uniform(-scale, scale, (count, n)) for _ in range(4))
