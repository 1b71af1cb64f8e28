"""Loading and validating descriptions: the model built, and every error's text and field path."""

import copy
import time

import pytest
import sympy as sp
import yaml

import symdyn
from symdyn import SymdynError, load_robot
from symdyn.description import inertia as I

BASE = {
    "symdyn": 1,
    "name": "test_arm",
    "convention": "modified_dh",
    "gravity": [0, "-g", 0],
    "parameters": {"l1": 0.5, "m1": {"value": 4.6, "runtime": True}, "I1": None, "g": 9.81},
    "links": [
        {
            "name": "upper",
            "joint": "revolute",
            "alpha": 0,
            "a": 0,
            "d": 0,
            "theta": 0,
            "mass": "m1",
            "com": ["l1", 0, 0],
            "inertia": {"ixx": 0.1, "iyy": 0.1, "izz": "I1"},
            "friction": {"viscous": 0.5, "coulomb": 0.1},
        },
        {
            "name": "fore",
            "joint": "prismatic",
            "alpha": "-pi/2",
            "a": "l1",
            "mass": 2,
            "com": [0, 0, 0.1],
            "inertia": {"box": {"x": 0.1, "y": 0.1, "z": "l1"}},
        },
    ],
    "tool": {"alpha": 0, "a": 0, "d": 0.1, "theta": 0},
    "task": {"frame": "tool", "components": ["vx", "vz"]},
}


def doc(**changes):
    """BASE with dotted-path changes; a value of ... deletes the key."""
    data = copy.deepcopy(BASE)
    for path, value in changes.items():
        keys = path.replace("]", "").replace("[", ".").split("__")
        target = data
        parts = [int(k) if k.isdigit() else k for k in ".".join(keys).split(".")]
        for k in parts[:-1]:
            target = target[k]
        if value is ...:
            del target[parts[-1]]
        else:
            target[parts[-1]] = value
    return yaml.safe_dump(data, sort_keys=False)


def error_of(text, **kw):
    with pytest.raises(SymdynError) as info:
        load_robot(text, **kw)
    return info.value


# -- the model ---------------------------------------------------------------


def test_base_document_builds_the_model():
    r = load_robot(doc())
    assert isinstance(r, symdyn.Robot)
    assert r.name == "test_arm" and r.dof == 2 and r.joint_types == ("revolute", "prismatic")
    assert [p.kind for p in r.parameters] == ["constant", "runtime", "symbolic", "constant"]
    assert r.parameter("m1").default == pytest.approx(4.6)
    assert r.parameter("l1").value == sp.Rational(1, 2)
    l1, m1, I1, g = (r.symbol(n) for n in ("l1", "m1", "I1", "g"))
    assert r.gravity == sp.ImmutableMatrix([0, -g, 0])
    up, fore = r.links
    assert up.mass == m1 and up.com == sp.ImmutableMatrix([l1, 0, 0])
    assert up.inertia == I.tensor(sp.Rational(1, 10), sp.Rational(1, 10), I1)
    assert up.friction.viscous == sp.Rational(1, 2)
    assert fore.dh.alpha == -sp.pi / 2 and fore.dh.a == l1
    assert fore.inertia == I.box(2, sp.Rational(1, 10), sp.Rational(1, 10), l1)
    assert r.tool.dh.d == sp.Rational(1, 10)
    assert r.task == symdyn.Task("tool", ("vx", "vz"))
    assert r.constants() == {l1: sp.Rational(1, 2), g: sp.Rational(981, 100)}
    assert r.numeric(r.total_mass) == pytest.approx(6.6)
    assert r.q == sp.symbols("q1 q2", real=True)
    assert r.warnings == ()
    assert len(r.sha256) == 64


def test_model_is_frozen():
    r = load_robot(doc())
    with pytest.raises(AttributeError):
        r.name = "other"
    with pytest.raises(AttributeError):
        r.links[0].mass = 3


def test_defaults():
    text = "symdyn: 1\nname: a\nlinks:\n  - {joint: revolute, mass: 1}\n"
    r = load_robot(text)
    assert r.convention == "modified_dh" and r.links[0].name == "link1"
    assert r.gravity == sp.zeros(3, 1) and r.links[0].inertia == sp.zeros(3, 3)
    assert r.links[0].com == sp.zeros(3, 1) and r.tool is None and r.task is None


def test_products_of_inertia_are_tensor_elements():
    r = load_robot(doc(**{"links.0.inertia": {"ixx": 2, "iyy": 2, "izz": 2, "ixy": -0.5, "iyz": 0.25}}))
    T = r.links[0].inertia
    assert T[0, 1] == T[1, 0] == sp.Rational(-1, 2) and T[1, 2] == sp.Rational(1, 4) and T[0, 2] == 0


@pytest.mark.parametrize(
    "spec, expected",
    [
        ("point", I.point()),
        ({"box": {"x": 0.2, "y": 0.1, "z": 0.3}}, I.box(2, sp.Rational(1, 5), sp.Rational(1, 10), sp.Rational(3, 10))),
        (
            {"cylinder": {"radius": 0.1, "length": 0.5, "axis": "x"}},
            I.cylinder(2, sp.Rational(1, 10), sp.Rational(1, 2), "x"),
        ),
        ({"cylinder": {"radius": 0.1, "length": 0.5}}, I.cylinder(2, sp.Rational(1, 10), sp.Rational(1, 2), "z")),
        ({"rod": {"length": 0.5, "axis": "y"}}, I.rod(2, sp.Rational(1, 2), "y")),
        ({"sphere": {"radius": 0.1}}, I.sphere(2, sp.Rational(1, 10))),
    ],
)
def test_primitives_use_the_link_mass(spec, expected):
    r = load_robot(doc(**{"links.1.inertia": spec}))
    assert r.links[1].inertia == expected


def test_degrees_convert_alpha_and_theta():
    r = load_robot(doc(units={"angle": "deg"}, **{"links.1.alpha": -90, "links.0.theta": 30}))
    assert r.links[1].dh.alpha == -sp.pi / 2 and r.links[0].dh.theta == sp.pi / 6
    assert r.angle_unit == "deg"


def test_parameter_value_expression_of_earlier_constants():
    params = {"L": 2, "half": "L/2", "ang": "pi/3"}
    r = load_robot(doc(parameters={**BASE["parameters"], **params}))
    assert r.parameter("half").value == 1 and r.parameter("ang").value == sp.pi / 3


def test_load_from_path_text_bytes_and_mapping(tmp_path):
    f = tmp_path / "arm.yaml"
    f.write_text(doc())
    for source in (f, str(f), doc(), doc().encode(), yaml.safe_load(doc())):
        assert load_robot(source).name == "test_arm"
    assert load_robot(f).source == str(f)


def test_shipped_robots_load_without_warnings():
    from pathlib import Path

    files = sorted((Path(__file__).resolve().parents[2] / "robots").glob("*.yaml"))
    assert len(files) >= 6
    for f in files:
        r = load_robot(f, strict=True)
        assert r.name == f.stem


# -- errors: text and field path ------------------------------------------------


def test_yaml_syntax_error_has_line_number():
    text = "symdyn: 1\nname: x\nlinks:\n  - joint: [revolute\n  - mass: 1\n"
    e = error_of(text)
    assert str(e).startswith("<string>: line ") and "YAML syntax error" in str(e)
    assert e.line is not None and e.line >= 4


def test_error_names_the_file(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_text(doc(**{"links.1.inertia": {"ixx": [1, 2], "iyy": 1, "izz": 1}}))
    assert str(error_of(f)) == f"{f}: links[1].inertia.ixx: must be a number or expression, got [1, 2]"


def test_file_not_found():
    assert str(error_of("missing/robot.yaml")) == "missing/robot.yaml: file not found"


@pytest.mark.parametrize("text", ["", "   \n", "# only a comment\n"])
def test_empty_file(text):
    assert "empty file" in str(error_of(text))


@pytest.mark.parametrize(
    "changes, expected",
    [
        ({"symdyn": ...}, "<string>: symdyn: missing required field (the schema version: write 'symdyn: 1' first)"),
        ({"symdyn": 2}, "<string>: symdyn: unsupported schema version 2 (this symdyn reads version 1)"),
        ({"symdyn": "one"}, "<string>: symdyn: unsupported schema version 'one' (this symdyn reads version 1)"),
        ({"name": ...}, "<string>: name: missing required field"),
        ({"links": ...}, "<string>: links: missing required field"),
        ({"links.0.joint": ...}, "<string>: links[0].joint: missing required field"),
        ({"links.1.mass": ...}, "<string>: links[1].mass: missing required field"),
        ({"links.0.inertia": {"ixx": 1, "iyy": 1}}, "<string>: links[0].inertia.izz: missing required field"),
        ({"task.components": ...}, "<string>: task.components: missing required field"),
        (
            {"masss": 1},
            (
                "<string>: masss: unknown key 'masss' (allowed: symdyn, name, convention, units, tolerance, gravity, "
                "parameters, base, links, tool, task, frames)"
            ),
        ),
        ({"gravty": [0, 0, 0]}, "<string>: gravty: unknown key 'gravty' (did you mean 'gravity'?)"),
        ({"links.0.masss": 1}, "<string>: links[0].masss: unknown key 'masss' (did you mean 'mass'?)"),
        (
            {"links.1.inertia": {"ixx": 1, "iyy": 1, "izz": 1, "ixz_": 0}},
            "<string>: links[1].inertia.ixz_: unknown key 'ixz_' (did you mean 'ixz'?)",
        ),
        (
            {"links.0.friction": {"viscus": 1}},
            "<string>: links[0].friction.viscus: unknown key 'viscus' (did you mean 'viscous'?)",
        ),
        ({"tool": {"alpah": 0}}, "<string>: tool.alpah: unknown key 'alpah' (did you mean 'alpha'?)"),
        (
            {"task": {"frame": "tool", "component": ["vx", "vz"]}},
            "<string>: task.component: unknown key 'component' (did you mean 'components'?)",
        ),
        ({"units": {"angles": "deg"}}, "<string>: units.angles: unknown key 'angles' (did you mean 'angle'?)"),
        (
            {"parameters.m1": {"value": 1, "runtim": True}},
            "<string>: parameters.m1.runtim: unknown key 'runtim' (did you mean 'runtime'?)",
        ),
        (
            {"links.1.inertia": {"box": {"x": 1, "y": 1, "zz": 1}}},
            "<string>: links[1].inertia.box.zz: unknown key 'zz' (did you mean 'z'?)",
        ),
        (
            {"name": "Planar-2R"},
            (
                "<string>: name: must match [a-z_][a-z0-9_]* (lower case, digits, underscores; it is the C prefix), "
                "got 'Planar-2R'"
            ),
        ),
        (
            {"name": "2r"},
            (
                "<string>: name: must match [a-z_][a-z0-9_]* (lower case, digits, underscores; it is the C prefix), "
                "got '2r'"
            ),
        ),
        ({"name": "int"}, "<string>: name: cannot be used as the robot name: 'int' is a C/C++ keyword"),
        (
            {"convention": "dh"},
            "<string>: convention: unknown convention 'dh' (allowed: modified_dh, standard_dh, urdf)",
        ),
        (
            {"links.0.joint": "spherical"},
            "<string>: links[0].joint: unknown joint type 'spherical' (allowed: revolute, prismatic)",
        ),
        (
            {"links.1.inertia": {"ixx": [1, 2], "iyy": 1, "izz": 1}},
            "<string>: links[1].inertia.ixx: must be a number or expression, got [1, 2]",
        ),
        ({"links.0.d": True}, "<string>: links[0].d: must be a number or expression, got true"),
        ({"links.0.d": None}, "<string>: links[0].d: must be a number or expression, got null"),
        ({"links.0.d": ""}, "<string>: links[0].d: must be a number or expression, got an empty string"),
        ({"links.0.a": "l1 +"}, "<string>: links[0].a: invalid expression 'l1 +': unexpected end of expression"),
        (
            {"links.0.a": "2 l1"},
            "<string>: links[0].a: invalid expression '2 l1': expected an operator before 'l1' (at position 3)",
        ),
        (
            {"links.0.a": "l2"},
            (
                "<string>: links[0].a: invalid expression 'l2': undeclared symbol 'l2' (did you mean 'l1'?); declare "
                "it under 'parameters'"
            ),
        ),
        (
            {"links.0.com": ["q1", 0, 0]},
            (
                "<string>: links[0].com[0]: invalid expression 'q1': 'q1' is a joint variable; descriptions may not "
                "use joint variables"
            ),
        ),
        (
            {"links.0.a": "l1.real"},
            "<string>: links[0].a: invalid expression 'l1.real': attribute access is not allowed (at position 3)",
        ),
        (
            {"links.0.a": "exp(l1)"},
            (
                "<string>: links[0].a: invalid expression 'exp(l1)': call of 'exp' is not allowed (allowed functions: "
                "cos, sin, sqrt, tan) (at position 1)"
            ),
        ),
        (
            {"links.0.a": "__import__('os').system('ls')"},
            (
                "<string>: links[0].a: invalid expression \"__import__('os').system('ls')\": forbidden name "
                "'__import__' (at position 1)"
            ),
        ),
        (
            {"links.0.a": "lambda: 0"},
            "<string>: links[0].a: invalid expression 'lambda: 0': lambda expressions are not allowed (at position 1)",
        ),
        (
            {"links.0.a": "l1[0]"},
            "<string>: links[0].a: invalid expression 'l1[0]': subscripts are not allowed (at position 3)",
        ),
        (
            {"links.0.a": "2**99999999"},
            (
                "<string>: links[0].a: invalid expression '2**99999999': exponent 99999999 too large (at most 64) (at "
                "position 2)"
            ),
        ),
        (
            {"links.1.mass": 0, "links.1.inertia": {"ixx": 1, "iyy": 1, "izz": 1}},
            "<string>: links[1].inertia: a massless link (mass 0) must have a zero inertia tensor",
        ),
        ({"links.1.mass": -2}, "<string>: links[1].mass: mass must not be negative, got -2"),
        ({"links.1.mass": "l1 - 1"}, "<string>: links[1].mass: mass must not be negative, got -0.5"),
        (
            {"parameters.m1": {"value": -1, "runtime": True}},
            "<string>: links[0].mass: mass must not be negative, got -1",
        ),
        (
            {"links.1.armature": -0.1},
            "<string>: links[1].armature: armature (reflected rotor inertia) must be non-negative, got -0.1",
        ),
        ({"links.1.armature": [1]}, "<string>: links[1].armature: must be a number or expression, got [1]"),
        (
            {"links.0.friction": {"coulomb": 0.1, "coulomb_negative": -0.2}},
            "<string>: links[0].friction.coulomb_negative: friction coefficient must be non-negative, got -0.2",
        ),
        (
            {"links.0.friction": {"coulomb_negativ": 0.2}},
            (
                "<string>: links[0].friction.coulomb_negativ: unknown key 'coulomb_negativ' (did you mean "
                "'coulomb_negative'?)"
            ),
        ),
        (
            {"links.1.inertia": {"ixx": 1, "iyy": 1, "izz": 1, "ixy": 2}},
            "<string>: links[1].inertia: inertia tensor is not positive semidefinite (principal moments -1, 1, 3)",
        ),
        (
            {"links.1.inertia": {"ixx": -1, "iyy": 1, "izz": 1}},
            "<string>: links[1].inertia: inertia tensor is not positive semidefinite (principal moments -1, 1, 1)",
        ),
        ({"links.0.com": [1, 0]}, "<string>: links[0].com: must have length 3, got 2 items"),
        ({"gravity": [0, 0, -9.81, 0]}, "<string>: gravity: must have length 3, got 4 items"),
        ({"gravity": "down"}, "<string>: gravity: must be a list of 3 numbers or expressions, got 'down'"),
        ({"links.1.name": "upper"}, "<string>: links[1].name: duplicate link name 'upper' (also links[0])"),
        (
            {"parameters.q1": 1},
            "<string>: parameters.q1: parameter name 'q1' is reserved for joint variables (q1.., qd1.., qdd1..)",
        ),
        (
            {"parameters.qdd7": 1},
            "<string>: parameters.qdd7: parameter name 'qdd7' is reserved for joint variables (q1.., qd1.., qdd1..)",
        ),
        (
            {"parameters.sin": 1},
            "<string>: parameters.sin: parameter name 'sin' is not allowed: 'sin' is a function name",
        ),
        ({"parameters.pi": 3}, "<string>: parameters.pi: parameter name 'pi' is not allowed: 'pi' is a function name"),
        (
            {"parameters.double": 3},
            "<string>: parameters.double: parameter name 'double' is not allowed: 'double' is a C/C++ keyword",
        ),
        (
            {"parameters.lambda": 3},
            "<string>: parameters.lambda: parameter name 'lambda' is not allowed: 'lambda' is a Python keyword",
        ),
        (
            {"parameters.2x": 3},
            (
                "<string>: parameters.2x: invalid parameter name '2x' (letters, digits and underscores, starting with "
                "a letter)"
            ),
        ),
        ({"links": []}, "<string>: links: a robot needs at least one link"),
        ({"links": "none"}, "<string>: links: must be a list of links, got 'none'"),
        (
            {"task.components": ["vx", "up"]},
            "<string>: task.components[1]: unknown component 'up' (allowed: vx, vy, vz, wx, wy, wz)",
        ),
        ({"task.components": ["vx", "vx"]}, "<string>: task.components[1]: component 'vx' repeated"),
        (
            {"task.components": ["vx", "vy", "vz"]},
            "<string>: task.components: needs exactly 2 components (one per joint), got 3",
        ),
        ({"task.frame": "world"}, "<string>: task.frame: unknown task frame 'world' (allowed: tool, base)"),
        ({"links.1.inertia": {"box": {"x": 1, "y": 1}}}, "<string>: links[1].inertia.box.z: missing required field"),
        (
            {"links.1.inertia": {"box": {"x": 1, "y": 0, "z": 1}}},
            "<string>: links[1].inertia.box.y: dimension must be positive, got 0",
        ),
        (
            {"links.1.inertia": {"cylinder": {"radius": -0.1, "length": 1}}},
            "<string>: links[1].inertia.cylinder.radius: dimension must be positive, got -0.1",
        ),
        (
            {"links.1.inertia": {"cylinder": {"radius": 0.1}}},
            "<string>: links[1].inertia.cylinder.length: missing required field",
        ),
        (
            {"links.1.inertia": {"rod": {"length": 1, "axis": "w"}}},
            "<string>: links[1].inertia.rod.axis: must be one of x, y, z, got 'w'",
        ),
        ({"links.1.inertia": {"sphere": {}}}, "<string>: links[1].inertia.sphere.radius: missing required field"),
        (
            {"links.1.inertia": "disk"},
            (
                "<string>: links[1].inertia: unknown inertia primitive 'disk' (allowed: point, box, cylinder, rod, "
                "sphere, or the keys ixx, iyy, izz, ixy, ixz, iyz)"
            ),
        ),
        (
            {"links.1.inertia": [1, 1, 1, 0, 0, 0]},
            (
                "<string>: links[1].inertia: must be a mapping {ixx, iyy, izz, ixy, ixz, iyz} or a primitive, not a "
                "list (element orders differ between tools)"
            ),
        ),
        (
            {"links.1.inertia": {"box": {"x": 1, "y": 1, "z": 1}, "ixx": 1}},
            "<string>: links[1].inertia: give either one primitive or the six elements, not both (found box, ixx)",
        ),
        (
            {"links.0.friction": {"viscous": -1}},
            "<string>: links[0].friction.viscous: friction coefficient must be non-negative, got -1",
        ),
        ({"units": {"angle": "grad"}}, "<string>: units.angle: unknown angle unit 'grad' (allowed: rad, deg)"),
        (
            {"parameters.m1": {"runtime": False}},
            "<string>: parameters.m1.value: missing required field (or write null for a symbolic parameter)",
        ),
        (
            {"parameters.m1": {"value": 1, "runtime": "yes"}},
            "<string>: parameters.m1.runtime: must be true or false, got 'yes'",
        ),
        (
            {"parameters.k": "m1*2"},
            (
                "<string>: parameters.k: value 'm1*2' must be a number or an expression of constant parameters "
                "declared before it"
            ),
        ),
        ({"links.0.a": float("nan")}, "<string>: links[0].a: must be finite, got nan"),
        ({"links.0.a": float("inf")}, "<string>: links[0].a: must be finite, got inf"),
    ],
)
def test_error_message_and_path(changes, expected):
    assert str(error_of(doc(**changes))) == expected


def test_runtime_parameter_without_value_is_symbolic():
    r = load_robot(doc(**{"parameters.m1": {"value": None, "runtime": True}}))
    assert r.parameter("m1").kind == "symbolic"


def test_duplicate_parameter_name_is_a_duplicate_key():
    text = doc().replace("  l1: 0.5\n", "  l1: 0.5\n  l1: 0.6\n")
    assert str(error_of(text)) == "<string>: parameters.l1: duplicate key 'l1'"


def test_duplicate_key_anywhere():
    text = doc().replace("  mass: 2\n", "  mass: 2\n  mass: 3\n")
    assert str(error_of(text)) == "<string>: links[1].mass: duplicate key 'mass'"


def test_top_level_not_a_mapping():
    assert str(error_of("- 1\n- 2\n")) == "<string>: must be a mapping of robot description fields, got [1, 2]"


def test_mass_checked_with_runtime_default_but_not_symbolic():
    assert load_robot(doc(**{"links.1.mass": "I1"})).links[1].mass == sp.Symbol("I1", real=True)


# -- hostile YAML -----------------------------------------------------------------


@pytest.mark.parametrize(
    "text, fragment",
    [
        (
            "!!python/object/apply:os.system ['echo hi']\n",
            "YAML tags are not allowed (found !!python/object/apply:os.system)",
        ),
        ("symdyn: !!python/name:os.system 1\n", "YAML tags are not allowed"),
        ("symdyn: !custom 1\n", "YAML tags are not allowed (found !custom)"),
        ("symdyn: 2001-12-14\n", "unsupported YAML value of type !!timestamp"),
        ("a: &x [1]\nb: {<<: *x}\n", "merge keys"),
        ("? [1, 2]\n: 3\n", "keys must be names"),
    ],
)
def test_hostile_yaml_refused(text, fragment):
    assert fragment in str(error_of(text))


def test_billion_laughs_is_bounded():
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 10):
        prev = f"*a{i - 1}"
        lines.append(f"a{i}: &a{i} [{', '.join([prev] * 10)}]")
    start = time.perf_counter()
    e = error_of("\n".join(lines) + "\n")
    assert "document too large" in str(e)
    assert time.perf_counter() - start < 5


def test_non_utf8_bytes():
    e = error_of(b"symdyn: 1\nname: \xff\xfe\n")
    assert str(e) == "<string>: line 2: not valid UTF-8 text (byte 0xff)"


def test_huge_file_refused():
    assert "file too large" in str(error_of("#" * (2 << 20) + "\n"))


def test_deeply_nested_yaml():
    assert "nested too deeply" in str(error_of("a: " + "[" * 2000 + "]" * 2000 + "\n"))


# -- warnings ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "changes, expected",
    [
        (
            {"links.1.inertia": {"ixx": 1, "iyy": 1, "izz": 3}},
            (
                "<string>: links[1].inertia: warning: principal moments 1, 1, 3 violate the triangle inequality (no "
                "rigid body has them)"
            ),
        ),
        (
            {"links.0.theta": 90},
            "<string>: links[0].theta: warning: angle 90 rad is larger than 2*pi: degrees? (set 'units: {angle: deg}')",
        ),
        (
            {"links.1.alpha": -180},
            (
                "<string>: links[1].alpha: warning: angle -180 rad is larger than 2*pi: degrees? (set 'units: {angle: "
                "deg}')"
            ),
        ),
        ({"links.1.a": 250}, "<string>: links[1].a: warning: length 250 m is longer than 10 m: millimetres or inches?"),
        (
            {"links.0.com": [0, 12, 0]},
            "<string>: links[0].com[1]: warning: length 12 m is longer than 10 m: millimetres or inches?",
        ),
        ({"tool.d": 100}, "<string>: tool.d: warning: length 100 m is longer than 10 m: millimetres or inches?"),
    ],
)
def test_warnings_and_strict(changes, expected):
    r = load_robot(doc(**changes))
    assert [str(w) for w in r.warnings] == [expected]
    e = error_of(doc(**changes), strict=True)
    assert str(e) == expected.replace("warning: ", "")


def test_no_warning_for_two_pi_or_degree_files():
    assert load_robot(doc(**{"links.0.theta": "2*pi"})).warnings == ()
    assert load_robot(doc(units={"angle": "deg"}, **{"links.0.theta": 90, "links.1.alpha": -90})).warnings == ()


def test_pi_in_a_degree_file_warns():
    (w,) = load_robot(doc(units={"angle": "deg"})).warnings
    assert str(w) == "<string>: links[1].alpha: warning: angle '-pi/2' contains pi in a file whose angles are degrees"


# -- review findings: values that only go wrong once constants are put in ----------------------


@pytest.mark.parametrize(
    "changes, expected",
    [
        (
            {"parameters.a0": 0, "links.1.inertia": {"ixx": "1/a0", "iyy": 1, "izz": 1}},
            "<string>: links[1].inertia.ixx: not finite with the declared parameter values (division by zero?)",
        ),
        (
            {"parameters.a0": 0, "parameters.b0": "1/a0"},
            "<string>: parameters.b0: not finite with the declared parameter values (division by zero?)",
        ),
        (
            {"parameters.a0": 0, "links.1.mass": "1/a0"},
            "<string>: links[1].mass: not finite with the declared parameter values (division by zero?)",
        ),
        (
            {"links.1.mass": "(-8)**(1/3)"},
            (
                "<string>: links[1].mass: not real with the declared parameter values (square root or power of a "
                "negative number?)"
            ),
        ),
        (
            {"parameters.a0": -1, "links.0.com": ["sqrt(a0)", 0, 0]},
            (
                "<string>: links[0].com[0]: not real with the declared parameter values (square root or power of a "
                "negative number?)"
            ),
        ),
        (
            {"name": "t\n"},
            (
                "<string>: name: must match [a-z_][a-z0-9_]* (lower case, digits, underscores; it is the C prefix), "
                "got 't\\n'"
            ),
        ),
        ({"symdyn": 1.0}, "<string>: symdyn: unsupported schema version 1.0 (this symdyn reads version 1)"),
    ],
)
def test_values_checked_after_substitution(changes, expected):
    params = dict(BASE["parameters"])
    other = {}
    for k, v in changes.items():
        if k.startswith("parameters."):
            params[k.split(".", 1)[1]] = v
        else:
            other[k] = v
    assert str(error_of(doc(parameters=params, **other))) == expected


def test_link_and_parameter_names_cannot_end_in_newline():
    with pytest.raises(SymdynError) as info:
        load_robot(doc(**{"links.0.name": "a\n"}))
    assert "invalid link name" in str(info.value)
    with pytest.raises(SymdynError):
        load_robot(doc(parameters={**BASE["parameters"], "q1\n": 1}))


def test_symbolic_angles_in_degree_files_are_radians():
    r = load_robot(
        doc(
            units={"angle": "deg"},
            parameters={**BASE["parameters"], "th": None},
            **{"links.0.theta": "th", "links.1.alpha": -90},
        )
    )
    assert r.links[0].dh.theta == r.symbol("th") and r.links[1].dh.alpha == -sp.pi / 2


def test_expansion_bound_keeps_attribute_access_fast():
    names = {f"p{k}": None for k in range(8)}
    text = yaml.safe_dump(
        {
            "symdyn": 1,
            "name": "big",
            "parameters": names,
            "links": [{"joint": "revolute", "mass": "(" + "+".join(names) + ")**64", "com": [1, 0, 0]}],
        }
    )
    start = time.perf_counter()
    d = symdyn.derive(load_robot(text))
    d.M
    assert time.perf_counter() - start < 10


def test_task_singular_everywhere_is_an_error():
    text = yaml.safe_dump(
        {
            "symdyn": 1,
            "name": "two",
            "links": [
                {"joint": "revolute", "mass": 1, "com": [0.3, 0, 0]},
                {"joint": "revolute", "a": 0.3, "mass": 1, "com": [0.3, 0, 0]},
            ],
            "tool": {"a": 0.3},
            "task": {"frame": "tool", "components": ["wx", "vz"]},
        }
    )
    with pytest.raises(
        SymdynError,
        match=r"task.components: the task Jacobian \(wx, vz in the tool frame\) is singular at every configuration",
    ):
        symdyn.derive(load_robot(text))
