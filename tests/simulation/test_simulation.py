"""Forward dynamics (6.115) and simulation (6.116–6.117): energy, inverses, integrators."""

import numpy as np
import pytest
import yaml
from support.shared import ALL_ROBOTS, ROOT, c_library, numpy_module, robot

import symdyn
from symdyn.simulation import Model, Stepper, model_of, with_overrides
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values


def planar_3r(viscous=0.0):
    data = yaml.safe_load((ROOT / "robots" / "planar_3r.yaml").read_text())
    if viscous:
        for link in data["links"]:
            link["friction"] = {"viscous": viscous}
    return symdyn.load_robot(data)


def test_energy_is_conserved_without_torque_and_friction():
    r = symdyn.simulate(planar_3r(), np.radians([30, 30, 10]), None, None, t_end=5.0, dt=1e-3, method="rk4")
    assert len(r.t) == 5001 and r.t[-1] == pytest.approx(5.0)
    drift = np.max(np.abs(r.energy - r.energy[0])) / abs(r.energy[0])
    assert drift < 1e-6
    assert np.ptp(r.q[:, 1]) > 1.0  # it really moves


def test_energy_never_increases_with_friction():
    r = symdyn.simulate(
        planar_3r(viscous=5.0), np.radians([30, 30, 10]), None, None, t_end=5.0, dt=1e-3, method="rk4", every=0.005
    )
    assert np.all(np.diff(r.energy) <= 1e-9)
    assert r.energy[-1] < r.energy[0] - 50  # it dissipates towards hanging down


def test_hanging_arm_stays_at_rest():  # Programming Exercise test (a)
    r = symdyn.simulate(planar_3r(), np.radians([-90, 0, 0]), None, None, t_end=2.0, dt=1e-3, method="euler", every=0.1)
    assert np.max(np.abs(r.q - np.radians([-90, 0, 0]))) < 1e-12


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_forward_and_inverse_dynamics_are_inverses_numpy(name):
    mod = numpy_module(name)
    r = robot(name)
    values = CHK.check_values(r, seed=5)
    params = {p.name: values[p.symbol] for p in r.parameters if p.kind != "constant"} or None
    x = CHK.random_inputs(r.dof, 10, seed=5)
    qdd, status = mod.forward_dynamics(x["q"], x["qd"], x["tau"], params=params)
    assert np.all(status == 0)
    tau = mod.inverse_dynamics(x["q"], x["qd"], qdd, params=params)
    assert CHK.relative_error(tau, x["tau"]) < 1e-10
    # and agrees with numpy's solve of the generated M
    M = mod.mass_matrix(x["q"], params=params)
    h = (
        mod.velocity_terms(x["q"], x["qd"], params=params)
        + mod.gravity_terms(x["q"], params=params)
        + mod.friction_terms(x["qd"], params=params)
    )
    want = np.linalg.solve(M, (x["tau"] - h)[..., None])[..., 0]
    assert CHK.relative_error(qdd, want) < 1e-10


@pytest.mark.parametrize("name", ["planar_2r_steel", "spatial_4dof", "rp_arm", "one_link"])
def test_forward_and_inverse_dynamics_are_inverses_c(name):
    lib = c_library(name)
    r = robot(name)
    values = CHK.check_values(r, seed=6)
    x = CHK.random_inputs(r.dof, 8, seed=6)
    p = lib.params(r, values)
    (qdd,), status = lib.call("forward_dynamics", x, p)
    assert np.all(status == 0)
    (tau,), _ = lib.call("inverse_dynamics", {**x, "qdd": qdd}, p)
    assert CHK.relative_error(tau, x["tau"]) < 1e-10
    chain = numeric_chain(r, values)
    ref = np.array([NE.forward_dynamics(chain, a, b, c) for a, b, c in zip(x["q"], x["qd"], x["tau"])])
    assert CHK.relative_error(qdd, ref) < 1e-10


def test_forward_dynamics_reports_a_mass_matrix_that_is_not_positive_definite():
    mod = numpy_module("planar_2r")
    bad = {"l1": 1.0, "l2": 1.0, "m1": -5.0, "m2": 1.0, "g": 9.81}  # negative mass: M indefinite
    qdd, status = mod.forward_dynamics(np.zeros(2), np.zeros(2), np.ones(2), params=bad)
    assert status == 1 and np.all(np.isnan(qdd))


def test_euler_is_6_117_step_by_step():
    r = planar_3r()
    mod = model_of(r)
    q0, qd0 = np.radians([30, 30, 10]), np.zeros(3)
    dt = 1e-3
    res = symdyn.simulate(r, q0, qd0, None, t_end=0.05, dt=dt, method="euler")
    q, qd = q0.copy(), qd0.copy()
    for k in range(len(res.t)):
        np.testing.assert_allclose(res.q[k], q, rtol=0, atol=1e-14)
        np.testing.assert_allclose(res.qd[k], qd, rtol=0, atol=1e-14)
        qdd = mod.accel(q, qd, np.zeros(3))
        np.testing.assert_allclose(res.qdd[k], qdd, rtol=0, atol=1e-12)
        q, qd = q + qd * dt + 0.5 * qdd * dt**2, qd + qdd * dt  # (6.117)


def test_rk45_agrees_with_rk4_at_a_fine_step():
    r = planar_3r()
    fine = symdyn.simulate(r, np.radians([30, 30, 10]), None, None, t_end=1.0, dt=2e-4, method="rk4", every=0.01)
    adaptive = symdyn.simulate(r, np.radians([30, 30, 10]), None, None, t_end=1.0, dt=0.01, method="rk45", every=0.01)
    assert np.allclose(fine.t, adaptive.t)
    assert np.max(np.abs(fine.q - adaptive.q)) < 1e-6


def test_own_dormand_prince_without_scipy():
    from symdyn.simulation.integrators import dormand_prince

    # y'' = -y: y = cos t
    t = np.linspace(0, 6, 13)
    ys = dormand_prince(lambda t, y: np.array([y[1], -y[0]]), 0.0, np.array([1.0, 0.0]), t, max_step=0.1)
    assert np.max(np.abs(ys[:, 0] - np.cos(t))) < 1e-8


def test_torque_callable_and_sampling():
    r = robot("one_link")  # Exercise 6.12 link, no gravity: (Izz + m |Pc|^2) qdd = tau = 6 qdd
    res = symdyn.simulate(
        r, [0.0], [0.0], lambda t, q, qd: np.array([6.0 * t]), t_end=1.0, dt=1e-3, method="rk4", every=0.25
    )
    np.testing.assert_allclose(res.t, [0, 0.25, 0.5, 0.75, 1.0])
    np.testing.assert_allclose(res.q[:, 0], res.t**3 / 6, atol=1e-12)  # qdd = t
    np.testing.assert_allclose(res.tau[:, 0], 6.0 * res.t)


def test_stepper_update_mirrors_the_exercise_procedure():
    r = planar_3r()
    s = Stepper(r, np.radians([30, 30, 10]), dt=1e-3, method="euler")
    for _ in range(5):
        theta, thetadot = s.update(np.zeros(3), 0.1)
    res = symdyn.simulate(r, np.radians([30, 30, 10]), None, None, t_end=0.5, dt=1e-3, method="euler")
    np.testing.assert_allclose(theta, res.q[-1], atol=1e-12)
    assert s.t == pytest.approx(0.5)


def test_overrides_and_errors():
    r = robot("matlab_3r")
    still = symdyn.simulate(with_overrides(r, {"g": 0.0}), [0.1, 0.2, 0.3], None, None, t_end=0.1, dt=1e-3)
    assert np.max(np.abs(still.q - [0.1, 0.2, 0.3])) < 1e-14
    with pytest.raises(symdyn.SymdynError, match="unknown parameter 'mass'"):
        with_overrides(r, {"mass": 1.0})
    with pytest.raises(symdyn.SymdynError, match="have no value"):
        symdyn.simulate(robot("spatial_3dof_std"), [0, 0, 0], None, None, t_end=0.1, dt=1e-3)
    with pytest.raises(symdyn.SymdynError, match="needs 3 values"):
        symdyn.simulate(r, [0, 0], None, None, t_end=0.1, dt=1e-3)
    with pytest.raises(symdyn.SymdynError, match="unknown method"):
        symdyn.simulate(r, [0, 0, 0], None, None, t_end=0.1, dt=1e-3, method="leapfrog")


def test_exercise_6b_torques_agree_with_numeric_newton_euler():
    r = robot("matlab_3r")
    mod = numpy_module("matlab_3r")
    theta, thetad, thetadd = np.radians([10, 20, 30]), np.array([1.0, 2.0, 3.0]), np.array([0.5, 1.0, 1.5])
    chain = numeric_chain(r, parameter_values(r))
    np.testing.assert_allclose(
        mod.inverse_dynamics(theta, thetad, thetadd), NE.inverse_dynamics(chain, theta, thetad, thetadd), rtol=1e-13
    )
    np.testing.assert_allclose(mod.gravity_terms(theta), NE.gravity_terms(chain, theta), rtol=1e-13)
    # the gravity load by hand: m_i g times the horizontal lever arms of the centres of mass (+Y up)
    g, L, m = 9.81, [4, 3, 2], [20, 15, 10]
    a = np.cumsum(theta)
    x = [
        L[0] / 2 * np.cos(a[0]),
        L[0] * np.cos(a[0]) + L[1] / 2 * np.cos(a[1]),
        L[0] * np.cos(a[0]) + L[1] * np.cos(a[1]) + L[2] / 2 * np.cos(a[2]),
    ]
    G1 = g * sum(mi * xi for mi, xi in zip(m, x))
    assert mod.gravity_terms(theta)[0] == pytest.approx(G1, rel=1e-13)


def test_rk45_is_bounded_in_steps_and_says_what_stiffened(monkeypatch):
    """Huge torques make the adaptive steps tiny: past max(20000, 20000 T, 5 T/dt) steps (here
    lowered to 500 to keep the test short) the run stops with a one-line error instead of running
    for minutes; the dynamics were evaluated 6 times a step."""
    import symdyn.simulation as SIM

    monkeypatch.setattr(SIM, "RK45_MIN_STEPS", 500)
    monkeypatch.setattr(SIM, "RK45_STEPS_PER_SECOND", 500)
    model, calls = _counting(robot("planar_2r"))
    with pytest.raises(
        symdyn.SymdynError,
        match=r"rk45 took more than 500 steps .* too fast or stiff for its tolerances \(joint \d accelerates",
    ):
        symdyn.simulate(model, [0, 0], None, [1e6, 0], t_end=0.1, dt=1e-3, method="rk45")
    assert len(calls) == 6 * 500


def _counting(r):
    """A Model of robot ``r`` whose forward-dynamics calls are counted (the list it returns)."""
    module = model_of(r).module
    calls = []

    class Counting:  # the generated module, counting its forward-dynamics calls
        DOF, PARAMS = module.DOF, module.PARAMS

        def __getattr__(self, name):
            return getattr(module, name)

        def forward_dynamics(self, *a, **k):
            calls.append(1)
            return module.forward_dynamics(*a, **k)

    return Model(Counting()), calls


@pytest.mark.slow  # (the default run stays within its 8 minutes; CI runs it)
def test_rk45_bound_leaves_room_for_fast_ordinary_motion():
    """An arm spun up by a constant torque for 1 s takes thousands of steps: within the bound, which
    does not shrink with a longer largest step (dt 0.01 allowed 2,000 steps before: a false error)."""
    model, calls = _counting(robot("planar_2r"))
    res = symdyn.simulate(model, [0, 0], None, [100, 0], t_end=2.0, dt=1e-2, method="rk45", every=0.25)
    assert res.t[-1] == 2.0 and np.abs(res.qd).max() > 50
    assert len(calls) > 6 * 2000  # more than the old bound allowed


@pytest.mark.parametrize("method", ["euler", "rk4", "rk45"])
def test_progress_reaches_100_percent(method):
    seen = []
    symdyn.simulate(robot("one_link"), [0.3], None, [0.1], t_end=0.2, dt=1e-3, method=method, progress=seen.append)
    assert seen[-1] == 1.0 and seen == sorted(seen) and len(seen) >= 2, seen


def test_the_plot_legends_sit_beside_the_panels_not_over_the_curves():
    pytest.importorskip("matplotlib")
    from symdyn.simulation.plots import simulation_figure

    res = symdyn.simulate(robot("planar_3r"), [0.3, 0.2, 0.1], None, None, t_end=0.1, dt=1e-3)
    fig = simulation_figure(res, revolute=[True] * 3, title="planar_3r")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        legend = ax.get_legend().get_window_extent(renderer)
        panel = ax.get_window_extent(renderer)
        assert legend.x0 >= panel.x1 and not legend.overlaps(panel), (legend, panel)
        assert legend.x1 <= fig.bbox.x1 + 1  # inside the figure
