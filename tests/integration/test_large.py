"""Large robots: a 12-dof spatial chain derives every joint-space function, and emits C and
numpy, within bounded time and memory (a fresh process under an address-space limit), and
the result is right (generated numpy against the numeric Newton-Euler)."""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

SECONDS = 300
MEMORY = 3 * 1024**3

SCRIPT = textwrap.dedent("""
    import json, resource, sys, tempfile, time
    from pathlib import Path
    sys.path.insert(0, sys.argv[3])  # tests/: the support helpers
    import numpy as np
    import symdyn
    from symdyn.codegen.emit import build
    from symdyn.codegen.modules import load_module
    from symdyn.verify import check as CHK, numeric_ne as NE
    from support.chains import spatial_chain
    from symdyn.verify.model import numeric_chain
    n = int(sys.argv[1])
    robot = symdyn.load_robot(spatial_chain(n, seed=n, prismatic=(n - 2,)))
    start = time.perf_counter()
    gen = build(symdyn.derive(robot), targets=("c", "python"), jobs=int(sys.argv[2]))
    seconds = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{robot.name}_dynamics.py"
        path.write_text(gen.texts[path.name])
        module = load_module(path)
    x = CHK.random_inputs(n, 3, seed=1)
    chain = numeric_chain(robot, CHK.check_values(robot))
    tau = module.inverse_dynamics(x["q"], x["qd"], x["qdd"])
    ref = np.array([NE.inverse_dynamics(chain, *s) for s in zip(x["q"], x["qd"], x["qdd"])])
    M = module.mass_matrix(x["q"])
    refM = np.array([NE.mass_matrix(chain, q) for q in x["q"]])
    print(json.dumps({"seconds": seconds, "functions": [s.name for s in gen.specs],
                      "tau_error": CHK.relative_error(tau, ref), "M_error": CHK.relative_error(M, refM),
                      "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
""")


@pytest.mark.slow
def test_twelve_dof_chain_derives_in_bounded_time_and_memory():
    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))

    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, "12", "2", str(Path(__file__).resolve().parents[1])],
        capture_output=True,
        text=True,
        timeout=SECONDS,
        preexec_fn=limits,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert {"inverse_dynamics", "mass_matrix", "coriolis_matrix", "forward_dynamics", "dynamics_terms"} <= set(
        result["functions"]
    )
    assert result["tau_error"] < 1e-10 and result["M_error"] < 1e-10
    assert result["seconds"] < SECONDS and result["rss_mb"] < MEMORY / 1024**2
