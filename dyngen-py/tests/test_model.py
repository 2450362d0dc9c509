"""Every function of `dyngen.Model` against the Rust results (`dyngen eval`, `print`,
`generate`, `identify`), the batched path against the one-state path, the course's closed
forms of the two-link arm, and the exceptions."""

import json
import math
import os

import numpy as np
import pytest

import dyngen
from conftest import ROOT, SHARED_URDF, csv, robot, states

# (description, Model's settings, the CLI's flags for the same settings: before and after
# the subcommand)
ROBOTS = [
    ("puma560.yaml", {}, ([], [])),
    ("stanford.yaml", {}, ([], [])),
    ("scara.yaml", {}, ([], [])),
    (
        "planar2.yaml",
        {"params": {"a1": 1, "a2": 0.8, "l1": 0.5, "l2": 0.4, "m1": 2, "m2": 1.5,
                    "I1": 0.1, "I2": "1/20", "g": 9.81}},
        ([], ["--set", "a1=1", "--set", "a2=0.8", "--set", "l1=0.5", "--set", "l2=0.4",
         "--set", "m1=2", "--set", "m2=1.5", "--set", "I1=0.1", "--set", "I2=1/20",
         "--set", "g=9.81"]),
    ),
    ("puma560.urdf", {}, ([], [])),
    ("rx90.urdf", {"gravity": [0, 0, -9.8]}, (["--gravity", "0,0,-9.8"], [])),
]


def model(name, settings):
    return dyngen.Model(robot(name), **settings)


def close(a, b, rtol=1e-9):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.max(np.abs(b)))) if b.size else 1.0
    err = float(np.max(np.abs(a - b))) / scale if b.size else 0.0
    assert err <= rtol, f"relative error {err:.3e}"
    return err


@pytest.mark.parametrize("name,settings,flags", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_every_function_against_cli_eval(cli_json, name, settings, flags):
    m = model(name, settings)
    n = m.n
    q, qd, qdd, tau = states(n, 3, seed=7)
    for k in range(3):
        d = cli_json(*flags[0], "eval", robot(name), f"--q={csv(q[k])}", f"--qd={csv(qd[k])}",
                     f"--qdd={csv(qdd[k])}", f"--tau={csv(tau[k])}", "--derivatives",
                     "--friction", *flags[1])
        assert d["joints"] == m.joints
        close(m.inertia(q[k]), d["B"])
        close(m.coriolis(q[k], qd[k]), d["C"])
        close(m.gravity(q[k]), d["g"])
        close(m.inverse_dynamics(q[k], qd[k], qdd[k]), d["tau"])
        close(m.forward_dynamics(q[k], qd[k], tau[k]), d["qdd"])
        close(m.jacobian(q[k]), d["J"])
        close(m.forward_kinematics(q[k]), d["pose"])
        close(m.regressor(q[k], qd[k], qdd[k]), d["Y"])
        close(m.base_regressor(q[k], qd[k], qdd[k]), d["Yb"])
        close(m.pi, d["pi"])
        close(m.pib, d["pib"])
        dq, dqd = m.inverse_dynamics_derivatives(q[k], qd[k], qdd[k])
        close(dq, d["dtau_dq"])
        close(dqd, d["dtau_dqd"])
        fq, fqd, fb = m.forward_dynamics_derivatives(q[k], qd[k], tau[k])
        close(fq, d["dqdd_dq"], rtol=1e-8)
        close(fqd, d["dqdd_dqd"], rtol=1e-8)
        close(fb, np.linalg.inv(d["B"]), rtol=1e-8)
        if k == 0:
            # Friction: the CLI's τ with `--friction` less its τ without.
            d0 = cli_json(*flags[0], "eval", robot(name), f"--q={csv(q[k])}",
                          f"--qd={csv(qd[k])}", f"--qdd={csv(qdd[k])}", *flags[1])
            close(m.friction(qd[k]), np.subtract(d["tau"], d0["tau"]), rtol=1e-9)


@pytest.mark.parametrize("name,settings,flags", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_identities(name, settings, flags):
    """What holds between the functions: τ = Yπ = Y_b π_b = Bq̈ + h, FD inverts ID, B⁻¹,
    ∂g/∂q by differences, T = ½q̇ᵀBq̇, π_b = Kπ."""
    m = model(name, settings)
    q, qd, qdd, _ = states(m.n, 20, seed=3)
    tau = m.inverse_dynamics(q, qd, qdd)
    close(np.einsum("kij,j->ki", m.regressor(q, qd, qdd), m.pi), tau)
    close(np.einsum("kij,j->ki", m.base_regressor(q, qd, qdd), m.pib), tau)
    B = m.inertia(q)
    close(np.einsum("kij,kj->ki", B, qdd) + m.nonlinear_effects(q, qd), tau)
    close(m.forward_dynamics(q, qd, tau), qdd, rtol=1e-8)
    close(m.inertia_inverse(q), np.linalg.inv(B), rtol=1e-8)
    close(m.kinetic_energy(q, qd), 0.5 * np.einsum("ki,kij,kj->k", qd, B, qd))
    close(m.base_parameters(m.pi), m.pib)
    h = 1e-6
    G = m.gravity_jacobian(q[0])
    for j in range(m.n):
        e = np.zeros(m.n)
        e[j] = h
        close(G[:, j], (m.gravity(q[0] + e) - m.gravity(q[0] - e)) / (2 * h), rtol=1e-6)
    # The potential energy's gradient is g.
    for j in range(m.n):
        e = np.zeros(m.n)
        e[j] = h
        dU = (m.potential_energy(q[0] + e) - m.potential_energy(q[0] - e)) / (2 * h)
        assert abs(dU - m.gravity(q[0])[j]) <= 1e-6 * max(1, np.abs(m.gravity(q[0])).max())
    # J̇q̇ by differences of J along q̇.
    Jd = (m.jacobian(q[0] + h * qd[0]) - m.jacobian(q[0] - h * qd[0])) / (2 * h)
    close(m.jacobian_dot_qdot(q[0], qd[0]), Jd @ qd[0], rtol=1e-6)


FUNCTIONS = [
    ("inertia", "q"),
    ("coriolis", "q qd"),
    ("gravity", "q"),
    ("friction", "qd"),
    ("nonlinear_effects", "q qd"),
    ("inverse_dynamics", "q qd qdd"),
    ("forward_dynamics", "q qd tau"),
    ("inertia_inverse", "q"),
    ("forward_kinematics", "q"),
    ("jacobian", "q"),
    ("jacobian_dot_qdot", "q qd"),
    ("kinetic_energy", "q qd"),
    ("potential_energy", "q"),
    ("inverse_dynamics_derivatives", "q qd qdd"),
    ("forward_dynamics_derivatives", "q qd tau"),
    ("gravity_jacobian", "q"),
    ("regressor", "q qd qdd"),
    ("base_regressor", "q qd qdd"),
]


@pytest.mark.parametrize("fn,argnames", FUNCTIONS, ids=[f[0] for f in FUNCTIONS])
def test_batched_equals_one_state(fn, argnames):
    """N states at once (blocks of 32, 4 and 1, two threads) give, row by row, exactly the
    one-state results; a non-contiguous or integer array is read as its values."""
    m = dyngen.Model(robot("puma560.yaml"))
    q, qd, qdd, tau = states(m.n, 77, seed=11, scale=3.0)
    pool = {"q": q, "qd": qd, "qdd": qdd, "tau": tau}
    args = [pool[a] for a in argnames.split()]
    f = getattr(m, fn)
    many = f(*args, threads=2)
    one_thread = f(*args, threads=1)
    tuple_result = isinstance(many, tuple)
    parts = many if tuple_result else (many,)
    for k in (0, 1, 31, 32, 63, 64, 70, 76):
        single = f(*[a[k] for a in args])
        single = single if tuple_result else (single,)
        for p, s in zip(parts, single):
            np.testing.assert_array_equal(p[k], s)
    for p, s in zip(parts, one_thread if tuple_result else (one_thread,)):
        np.testing.assert_array_equal(p, s)
        assert p.shape[0] == 77
    # A strided view and a list of lists.
    wrap = (lambda r: r) if tuple_result else (lambda r: (r,))
    strided = wrap(f(*[np.asfortranarray(a) for a in args]))
    listed = wrap(f(*[a[5].tolist() for a in args]))
    for p, st, li in zip(parts, strided, listed):
        np.testing.assert_array_equal(st, p)
        np.testing.assert_array_equal(li, p[5])


def test_large_angles_and_empty_batch():
    """Angles beyond the fast reduction's range take the platform's sin/cos; zero states
    give an empty result."""
    m = dyngen.Model(robot("puma560.yaml"))
    q = np.full((40, 6), 0.3)
    q[3, 2] = 2e5
    g = m.gravity(q)
    close(g[3], m.gravity(q[3] - np.array([0, 0, 2e5 - math.fmod(2e5, 2 * math.pi), 0, 0, 0])),
          rtol=1e-8)
    assert m.gravity(np.zeros((0, 6))).shape == (0, 6)
    assert m.inertia(np.zeros((0, 6))).shape == (0, 6, 6)


def test_sin_cos_agree_with_the_platform():
    m = dyngen.Model(robot("planar2.yaml"), params={"a1": 1, "a2": 1, "l1": 1, "l2": 1,
                                                    "m1": 0, "m2": 1, "I1": 0, "I2": 0,
                                                    "g": 1})
    x = np.linspace(-1000, 1000, 200_001)
    q = np.stack([x, np.zeros_like(x)], axis=1)
    pose = m.forward_kinematics(q)
    # The tip of a two-link arm with a1 = a2 = 1 at q2 = 0: (2 cos q1, 2 sin q1).
    assert np.max(np.abs(pose[:, 0, 3] - 2 * np.cos(x))) < 1e-14 * 1000
    assert np.max(np.abs(pose[:, 1, 3] - 2 * np.sin(x))) < 1e-14 * 1000


def test_attributes():
    m = dyngen.Model(robot("puma560.yaml"))
    assert m.n == 6
    assert m.joints == [f"joint{i}" for i in range(1, 7)]
    assert m.params == {"g": 9.81}
    assert m.pi.shape == (len(m.pi_names),)
    assert m.pib.shape == (len(m.pib_names),)
    assert "inverse_dynamics" in m.functions
    assert "puma560" in repr(m)
    p = dyngen.Model(robot("planar2.yaml"), params={"m2": 1.5})
    assert p.params["m2"] == 1.5 and p.params["m1"] is None
    # numpy scalars, exponents and exact expressions as values.
    for value, want in [(np.float64(2.5), 2.5), (np.int64(3), 3.0), (1e-7, 1e-7),
                        ("1/3", 1 / 3)]:
        assert dyngen.Model(robot("puma560.yaml"), params={"g": value}).params["g"] == want


def test_course_closed_forms_planar2():
    """The two-link arm of the course (Sciavicco–Siciliano 7.3.2): B, C and g in closed
    form at a state."""
    v = dict(a1=1.0, a2=0.8, l1=0.5, l2=0.4, m1=2.0, m2=1.5, I1=0.1, I2=0.05, g=9.81)
    m = dyngen.Model(robot("planar2.yaml"), params=v)
    q = np.array([0.7, -0.4])
    qd = np.array([0.3, 1.1])
    a1, l1, l2, m1, m2, I1, I2, g = (v[k] for k in "a1 l1 l2 m1 m2 I1 I2 g".split())
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    b11 = I1 + m1 * l1**2 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    b12 = I2 + m2 * (l2**2 + a1 * l2 * c2)
    b22 = I2 + m2 * l2**2
    close(m.inertia(q), [[b11, b12], [b12, b22]], rtol=1e-14)
    h = -m2 * a1 * l2 * s2
    close(m.coriolis(q, qd), [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0]], rtol=1e-14)
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    close(m.gravity(q), [(m1 * l1 + m2 * a1) * g * c1 + m2 * l2 * g * c12, m2 * l2 * g * c12],
          rtol=1e-14)


def test_text_and_latex_as_the_cli_prints(cli):
    m = dyngen.Model(robot("planar2.yaml"))
    code, out, err = cli("print", robot("planar2.yaml"))
    assert code == 0, err
    assert m.text() == out
    code, out, err = cli("print", robot("puma560.yaml"), "--format", "latex", "--only", "B,g")
    assert code == 0, err
    assert dyngen.Model(robot("puma560.yaml")).latex(only=["B", "g"]) == out
    code, out, err = cli("print", robot("planar2.yaml"), "--only", "Y,pi,base")
    assert m.text(only=["Y", "pi", "base"]) == out
    code, out, err = cli("print", robot("stanford.yaml"), "--symbolic", "--only", "g")
    assert dyngen.Model(robot("stanford.yaml")).text(only=["g"], symbolic=True) == out
    with pytest.raises(ValueError, match="unknown part"):
        m.text(only=["Q"])


def test_repr_latex():
    m = dyngen.Model(robot("planar2.yaml"))
    s = m._repr_latex_()
    assert s.startswith(r"\begin{align*}") and "b_{11}" in s and "g_{1}" in s
    assert r"\documentclass" not in s


def test_generate_rust_as_the_cli(cli, tmp_path):
    for name, settings, cli_settings in [
        ("planar2.yaml", {}, []),
        ("puma560.yaml", {"scalar": "f32", "module": "arm"}, ["--scalar", "f32", "--module",
                                                               "arm"]),
    ]:
        path = robot(name)
        out = dyngen.Model(path).generate_rust(tmp_path / "x.rs", **settings)
        code, want, err = cli("generate", path, *cli_settings)
        assert code == 0, err
        assert open(out).read() == want
    with pytest.raises(ValueError, match="scalar"):
        dyngen.Model(robot("planar2.yaml")).generate_rust(tmp_path / "y.rs", scalar="f16")


def test_generate_c_as_the_cli(cli, tmp_path):
    """generate_c writes the files `dyngen generate --lang c|cpp -o DIR` writes, byte for byte."""
    path = robot("puma560.yaml")
    for lang, cpp in [("c", False), ("cpp", True)]:
        ours, theirs = tmp_path / f"py-{lang}", tmp_path / f"cli-{lang}"
        ours.mkdir()
        written = dyngen.Model(path).generate_c(ours, cpp=cpp, module="arm")
        code, _, err = cli("generate", path, "--lang", lang, "--module", "arm", "-o", str(theirs))
        assert code == 0, err
        names = sorted(p.name for p in theirs.iterdir())
        assert sorted(os.path.basename(str(p)) for p in written) == names
        assert "arm.h" in names and "arm.c" in names and (("arm.hpp" in names) == cpp)
        for n in names:
            assert (ours / n).read_bytes() == (theirs / n).read_bytes(), n
    with pytest.raises(ValueError, match="C has no generics"):
        dyngen.Model(robot("planar2.yaml")).generate_c(tmp_path, scalar="generic")


def test_identify_as_the_cli(cli, cli_json, tmp_path):
    path = robot("puma560.yaml")
    data = tmp_path / "ex.csv"
    code, _, err = cli("excite", path, "--duration", "4", "--rate", "50", "--noise", "0.01",
                       "-o", data)
    assert code == 0, err
    x = np.loadtxt(data, delimiter=",", skiprows=1)
    n = 6
    q, qd, qdd, tau = (x[:, k * n:(k + 1) * n] for k in range(4))
    m = dyngen.Model(path)
    r = dyngen.identify(m, q, qd, qdd, tau)
    want = cli_json("identify", path, "--data", data)
    assert r.names == want["names"] == m.pib_names
    close(r.pib, want["pib"], rtol=1e-9)
    close(r.std_err, [math.inf if s is None else s for s in want["std_err"]], rtol=1e-6)
    assert abs(r.cond - want["cond"]) <= 1e-6 * want["cond"]
    assert abs(r.residual - want["residual"]) <= 1e-6 * max(1, want["residual"])
    # Noise-free torques from the model itself give its base parameters back.
    clean = dyngen.identify(m, q, qd, qdd, m.inverse_dynamics(q, qd, qdd))
    close(clean.pib, m.pib, rtol=1e-7)
    with pytest.raises(ValueError, match="shape"):
        dyngen.identify(m, q[:, :5], qd, qdd, tau)
    with pytest.raises(ValueError, match="too few samples"):
        dyngen.identify(m, q[:3], qd[:3], qdd[:3], tau[:3])


def test_sympy_closed_forms():
    sp = pytest.importorskip("sympy")
    m = dyngen.Model(robot("planar2.yaml"))
    e = m.sympy()
    S = {s.name: s for s in e["B"].free_symbols | e["g"].free_symbols}
    a1, l1, l2, m1, m2, I1, I2, g = (S[k] for k in "a1 l1 l2 m1 m2 I1 I2 g".split())
    q1, q2 = e["q"]
    b11 = I1 + m1 * l1**2 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * sp.cos(q2))
    assert sp.simplify(e["B"][0, 0] - b11) == 0
    assert sp.simplify(e["g"][1] - m2 * l2 * g * sp.cos(q1 + q2)) == 0
    # g = ∂U/∂q, symbolically.
    for i, qi in enumerate(e["q"]):
        assert sp.simplify(sp.diff(e["U"], qi) - e["g"][i]) == 0
    # Exact rationals: the PUMA 560's numbers as fractions, and its g at a state equals the
    # evaluated model.
    p = dyngen.Model(robot("puma560.yaml"))
    ps = p.sympy()
    assert any(isinstance(a, sp.Rational) and not isinstance(a, sp.Integer)
               for a in ps["g"][1].atoms(sp.Number))
    qv = [0.3, -0.2, 0.5, 0.1, 0.4, -0.6]
    gv = ps["g"].subs(dict(zip(ps["q"], qv))).evalf(30)
    close(np.array(gv, dtype=float).ravel(), p.gravity(qv), rtol=1e-12)
    # The printed symbols.
    raw = m.sympy(angles=False)
    assert {"c2"} <= {s.name for s in raw["B"].free_symbols}


def test_settings_of_a_urdf(cli_json):
    """tip, root, lock and gravity as the CLI's flags."""
    path = os.path.join(SHARED_URDF, "ur5_gripper.urdf")
    if not os.path.exists(path):
        pytest.skip("no ../shared/urdf")
    m = dyngen.Model(path, tip="tool0", lock={"wrist_3_joint": 0.1}, gravity=[0, 0, -9.7])
    assert m.n == 5 and "wrist_3_joint" not in m.joints
    q = np.array([0.1, -0.5, 0.7, 0.2, -0.3])
    d = cli_json("--tip", "tool0", "--lock", "wrist_3_joint=0.1", "--gravity", "0,0,-9.7",
                 "eval", path, f"--q={csv(q)}")
    close(m.gravity(q), d["g"])
    close(m.forward_kinematics(q), d["pose"])
    r = dyngen.Model(path, root="shoulder_link", tip="tool0")
    d = cli_json("--root", "shoulder_link", "--tip", "tool0", "eval", path,
                 f"--q={csv(np.zeros(r.n))}")
    assert r.joints == d["joints"]


# --- exceptions ---


def test_description_error_has_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nlinks:\n  - joint: revolute\n    a: [1\n")
    code, _, err = cli("eval", bad, "--q", "0")
    assert code == 1
    with pytest.raises(dyngen.DescriptionError) as e:
        dyngen.Model(bad)
    assert "error: " + str(e.value) + "\n" == err
    assert f"{bad}:4:" in str(e.value) and "help:" in str(e.value)
    # A wrong value in a valid YAML.
    bad.write_text(open(robot("puma560.yaml")).read().replace("mass: 17.4", "mass: -17.4"))
    code, _, err = cli("eval", bad, "--q", "0,0,0,0,0,0")
    with pytest.raises(dyngen.DescriptionError) as e:
        dyngen.Model(bad)
    assert "error: " + str(e.value) + "\n" == err
    # A URDF link that does not exist.
    with pytest.raises(dyngen.DescriptionError, match="nosuchlink"):
        dyngen.Model(robot("puma560.urdf"), tip="nosuchlink")


def test_file_and_value_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        dyngen.Model(tmp_path / "none.yaml")
    with pytest.raises(ValueError, match="no parameter `zz`"):
        dyngen.Model(robot("puma560.yaml"), params={"zz": 1})
    with pytest.raises(ValueError, match="not finite"):
        dyngen.Model(robot("puma560.yaml"), params={"g": float("nan")})
    with pytest.raises(ValueError, match="gravity"):
        dyngen.Model(robot("puma560.yaml"), gravity=[0, 0])


def test_shape_and_finite_errors():
    m = dyngen.Model(robot("puma560.yaml"))
    with pytest.raises(ValueError, match=r"`q` has 5 values but the robot has 6 joints"):
        m.gravity(np.zeros(5))
    with pytest.raises(ValueError, match=r"shape \(3, 6, 1\)"):
        m.gravity(np.zeros((3, 6, 1)))
    with pytest.raises(ValueError, match="same number of states"):
        m.inverse_dynamics(np.zeros((3, 6)), np.zeros((4, 6)), np.zeros((3, 6)))
    with pytest.raises(ValueError, match="same number of states"):
        m.coriolis(np.zeros((1, 6)), np.zeros(6))
    q = np.zeros((50, 6))
    q[41, 2] = np.nan
    with pytest.raises(ValueError, match=r"`q`: state 42 \(row 41\), entry 2 is NaN"):
        m.gravity(q)
    with pytest.raises(ValueError, match="is inf"):
        m.coriolis(np.zeros(6), [0, 0, 0, np.inf, 0, 0])
    with pytest.raises(ValueError, match="expected an array of numbers"):
        m.gravity("abc")
    with pytest.raises(ValueError, match="no function"):
        m.evaluate("nothing", np.zeros(6))
    with pytest.raises(ValueError, match="takes 3 arguments"):
        m.evaluate("inverse_dynamics", np.zeros(6))
    with pytest.raises(ValueError, match="needs a value for every symbol"):
        dyngen.Model(robot("planar2.yaml")).gravity([0, 0])
    with pytest.raises(TypeError):
        dyngen.identify("not a model", q, q, q, q)


def test_a_fixed_base_tree_against_cli_eval(cli_json):
    """A URDF tree without `tip` (the Allegro hand's four fingers): the model of the whole
    tree, as `dyngen eval` has it."""
    path = os.path.join(SHARED_URDF, "allegro_right_hand.urdf")
    if not os.path.exists(path):
        pytest.skip("no ../shared/urdf")
    m = dyngen.Model(path)
    assert m.n == 16
    q, qd, qdd, tau = states(m.n, 2, seed=2)
    for k in range(2):
        d = cli_json("eval", path, f"--q={csv(q[k])}", f"--qd={csv(qd[k])}",
                     f"--qdd={csv(qdd[k])}", f"--tau={csv(tau[k])}", "--derivatives",
                     "--friction")
        assert d["joints"] == m.joints
        close(m.inertia(q[k]), d["B"])
        close(m.coriolis(q[k], qd[k]), d["C"])
        close(m.gravity(q[k]), d["g"])
        close(m.inverse_dynamics(q[k], qd[k], qdd[k]), d["tau"])
        close(m.forward_dynamics(q[k], qd[k], tau[k]), d["qdd"], rtol=1e-8)
        close(m.jacobian(q[k]), d["J"])
        close(m.forward_kinematics(q[k]), d["pose"])
        close(m.base_regressor(q[k], qd[k], qdd[k]), d["Yb"])
        dq, dqd = m.inverse_dynamics_derivatives(q[k], qd[k], qdd[k])
        close(dq, d["dtau_dq"])
        close(dqd, d["dtau_dqd"])
    # The batch of a tree, as its states one by one.
    many = m.inverse_dynamics(q, qd, qdd)
    np.testing.assert_array_equal(many[1], m.inverse_dynamics(q[1], qd[1], qdd[1]))


def test_a_free_flyer_against_cli_eval(cli_json):
    """Solo-12 on a free-flyer (Pinocchio's q = [p, quaternion x y z w, joints], v with the
    base's 6 first), as `dyngen eval --floating` has it."""
    path = os.path.join(SHARED_URDF, "solo12.urdf")
    if not os.path.exists(path):
        pytest.skip("no ../shared/urdf")
    m = dyngen.Model(path, floating=True)
    assert (m.nq, m.nv, m.n, m.floating) == (19, 18, 18, True)
    rng = np.random.default_rng(4)
    q = rng.uniform(-1, 1, (5, 19))
    q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    v, a, t = (rng.uniform(-1, 1, (5, 18)) for _ in range(3))
    for k in range(2):
        d = cli_json("eval", path, "--floating", f"--q={csv(q[k])}", f"--qd={csv(v[k])}",
                     f"--qdd={csv(a[k])}", f"--tau={csv(t[k])}", "--derivatives",
                     "--friction")
        assert d["joints"] == m.joints
        close(m.inverse_dynamics(q[k], v[k], a[k]), d["tau"])
        close(m.inertia(q[k]), d["B"])
        close(m.coriolis(q[k], v[k]), d["C"])
        close(m.gravity(q[k]), d["g"])
        close(m.nonlinear_effects(q[k], v[k]), d["h"])
        close(m.forward_dynamics(q[k], v[k], t[k]), d["qdd"], rtol=1e-8)
        dq, dv = m.inverse_dynamics_derivatives(q[k], v[k], a[k])
        close(dq, d["dtau_dq"])
        close(dv, d["dtau_dqd"])
        fq, fv, minv = m.forward_dynamics_derivatives(q[k], v[k], t[k])
        close(fq, d["dqdd_dq"], rtol=1e-8)
        close(fv, d["dqdd_dqd"], rtol=1e-8)
        close(minv, np.linalg.inv(d["B"]), rtol=1e-8)
        close(m.inertia_inverse(q[k]), np.linalg.inv(d["B"]), rtol=1e-8)
    many = m.inverse_dynamics(q, v, a)
    np.testing.assert_array_equal(many[3], m.inverse_dynamics(q[3], v[3], a[3]))
    bad = q.copy()
    bad[2, 3:7] *= 2
    with pytest.raises(ValueError, match=r"state 3 \(row 2\), the base orientation"):
        m.gravity(bad)
    with pytest.raises(ValueError, match="19 configuration values"):
        m.gravity(q[0, :18])
    with pytest.raises(NotImplementedError, match="floating base"):
        m.jacobian(q[0])
    with pytest.raises(NotImplementedError, match="floating base"):
        m.pi


def test_a_free_flyer_prints_as_the_cli(cli):
    path = os.path.join(SHARED_URDF, "solo12.urdf")
    if not os.path.exists(path):
        pytest.skip("no ../shared/urdf")
    m = dyngen.Model(path, floating=True)
    code, out, err = cli("--floating", "print", path, "--only", "g,tau")
    assert code == 0, err
    with pytest.warns(UserWarning, match="floating base"):
        assert m.text(only=["g", "tau"]) == out


TREE_URDF = """<?xml version="1.0"?>
<robot name="fork">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="a1"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="a2"><inertial><origin xyz="0.05 0.02 0"/><mass value="0.5"/><inertia ixx="0.004" ixy="0.001" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="b1"><inertial><origin xyz="0 0.1 0.03"/><mass value="0.8"/><inertia ixx="0.01" ixy="0" ixz="0.002" iyy="0.01" iyz="0" izz="0.02"/></inertial></link>
  <joint name="ja1" type="revolute"><parent link="base"/><child link="a1"/><origin xyz="0.2 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="ja2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="jb1" type="prismatic"><parent link="base"/><child link="b1"/><origin xyz="-0.2 0 0.1" rpy="0 0.3 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
</robot>
"""


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_a_small_tree_against_cli_eval(cli_json, tmp_path, floating):
    """A tree (two branches, a prismatic joint) written here, so that CI covers trees and
    free-flyers without ../shared/urdf: fixed and on a free-flyer, against `dyngen eval`."""
    path = tmp_path / "fork.urdf"
    path.write_text(TREE_URDF)
    # (A point contact on the fixed tree's two-joint branch would be over-constrained.)
    contacts = ["a2"] if floating else []
    m = dyngen.Model(path, floating=floating, frames=["a2", "b1"], contacts=contacts)
    nq, nv = (10, 9) if floating else (3, 3)
    assert (m.nq, m.nv) == (nq, nv)
    rng = np.random.default_rng(8)
    q = rng.uniform(-1, 1, (3, nq))
    if floating:
        q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    v, a, t = (rng.uniform(-1, 1, (3, nv)) for _ in range(3))
    flag = ["--floating", "--contacts", "a2"] if floating else []
    flag += ["--frames", "a2,b1"]
    for k in range(3):
        d = cli_json("eval", path, *flag, f"--q={csv(q[k])}", f"--qd={csv(v[k])}",
                     f"--qdd={csv(a[k])}", f"--tau={csv(t[k])}", "--derivatives", "--friction")
        assert d["joints"] == m.joints
        close(m.inverse_dynamics(q[k], v[k], a[k]), d["tau"])
        close(m.inertia(q[k]), d["B"])
        close(m.coriolis(q[k], v[k]), d["C"])
        close(m.gravity(q[k]), d["g"])
        close(m.forward_dynamics(q[k], v[k], t[k]), d["qdd"], rtol=1e-8)
        dq, dv = m.inverse_dynamics_derivatives(q[k], v[k], a[k])
        close(dq, d["dtau_dq"])
        close(dv, d["dtau_dqd"])
        fq, fv, _ = m.forward_dynamics_derivatives(q[k], v[k], t[k])
        close(fq, d["dqdd_dq"], rtol=1e-8)
        close(fv, d["dqdd_dqd"], rtol=1e-8)
        fr = m.frames(q[k], v[k])
        for name in ("a2", "b1"):
            for key in ("pose", "J", "Jdot_qd"):
                close(fr[name][key], d["frames"][name][key])
        ce = m.centroidal(q[k], v[k])
        for key in ("com", "Jcom", "Ag", "dAg_v"):
            close(ce[key], d[key])
        if floating:
            cd = m.contact_dynamics(q[k], v[k], t[k])
            close(cd["qdd"], d["contacts"]["qdd"], rtol=1e-8)
            close(cd["forces"]["a2"], d["contacts"]["forces"]["a2"], rtol=1e-8)
    # Batched frames and centroidal quantities, as one state; qd left out is zero.
    fb, cb = m.frames(q, v), m.centroidal(q)
    assert fb["b1"]["J"].shape == (3, 6, nv) and cb["Ag"].shape == (3, 6, nv)
    np.testing.assert_array_equal(fb["b1"]["pose"][1], m.frames(q[1], v[1])["b1"]["pose"])
    np.testing.assert_array_equal(cb["dAg_v"], 0 * cb["dAg_v"])
    if floating:
        cds = m.contact_dynamics(q, v, t)
        assert cds["qdd"].shape == (3, nv) and cds["forces"]["a2"].shape == (3, 3)
        np.testing.assert_array_equal(cds["forces"]["a2"][2],
                                      m.contact_dynamics(q[2], v[2], t[2])["forces"]["a2"])
    else:
        with pytest.raises(ValueError, match="no contacts are named"):
            m.contact_dynamics(q, v, t)
    many = m.forward_dynamics(q, v, t)
    np.testing.assert_array_equal(many[2], m.forward_dynamics(q[2], v[2], t[2]))
