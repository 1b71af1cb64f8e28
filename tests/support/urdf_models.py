"""Pinocchio models of example-robot-data's URDF robots, for the tests and benchmarks (not part
of the package): the robots' files, whole-robot imports, reduced models with grippers locked,
and the UR5 and Panda arm models the Pinocchio comparisons use."""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from symdyn.verify.pinocchio_twin import _pin

__all__ = [
    "urdf_model",
    "urdf_reduced_model",
    "configuration",
    "EXAMPLE_ROBOTS",
    "example_robot",
    "example_robot_data_dir",
    "example_robot_data_urdf",
    "ur5_urdf_model",
    "panda_arm_urdf_model",
    "PANDA_HAND_LINKS",
]

#: Links of example-robot-data's panda.urdf beyond the flange (panda_link8): the Franka hand.
PANDA_HAND_LINKS = ("panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger")


# -- URDF ------------------------------------------------------------------------------------------


def example_robot_data_dir() -> Path:
    """The ``robots`` folder of the example-robot-data package (pip ``example-robot-data``,
    installed by the ``pin`` wheels' cmeel prefix), or ``$EXAMPLE_ROBOT_DATA_DIR``."""
    env = os.environ.get("EXAMPLE_ROBOT_DATA_DIR")
    candidates = [Path(env)] if env else []
    try:
        from importlib.metadata import distribution

        dist = distribution("example-robot-data")
        candidates.append(Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    except Exception:  # noqa: BLE001 - not installed as a distribution
        pass
    try:  # older packaging: a Python module
        import example_robot_data  # type: ignore

        candidates.append(Path(example_robot_data.getModelPath("ur_description/urdf/ur5_robot.urdf")) / "robots")
    except Exception:  # noqa: BLE001
        pass
    import sys

    for entry in sys.path:
        candidates.append(Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots")
    for c in candidates:
        if c.is_dir():
            return c
    raise FileNotFoundError(
        "example-robot-data not found (pip install example-robot-data, or set EXAMPLE_ROBOT_DATA_DIR)"
    )


_URDFS = {
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",
}


#: whole robots of example-robot-data as ``symdyn import-urdf`` takes them:
#: name -> (URDF inside robots/, --base, --tip, --lock[, --drop]); every other joint below the base locked
EXAMPLE_ROBOTS = {
    "panda_arm": ("panda_description/urdf/panda.urdf", None, "panda_link8", {}, ("panda_hand",)),
    "panda_hand": ("panda_description/urdf/panda.urdf", None, "panda_link8", {}),
    "panda_tcp_open": ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp", {"panda_finger_joint1": 0.03}),
    "ur3": ("ur_description/urdf/ur3_robot.urdf", None, "tool0", {}),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", None, "tool0", {}),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", None, "tool0", {}),
    "kinova": ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector", {}),
    "z1": ("z1_description/urdf/z1.urdf", None, "link06", {"jointGripper": -0.5}),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", None, None, {}),
    "so100": ("so_arm_description/urdf/so100.urdf", None, "gripper", {}),
    "so101": ("so_arm_description/urdf/so101.urdf", None, "gripper_link", {}),
    "talos_left_arm": ("talos_data/robots/talos_left_arm.urdf", None, "arm_left_7_link", {}),
    "baxter_left_arm": ("baxter_description/urdf/baxter.urdf", "torso", "left_wrist", {}),
    "tiago_arm": ("tiago_description/robots/tiago.urdf", "torso_lift_link", "arm_tool_link", {}),
    # from the mobile base: the torso's prismatic lift moves too; a wheel locked off zero
    "tiago_torso_arm": ("tiago_description/robots/tiago.urdf", None, "arm_tool_link", {"wheel_left_joint": 0.3}),
    "tiago_pro_arm": ("tiago_pro_description/robots/tiago_pro.urdf", "torso_lift_link", "arm_left_tool_link", {}),
    "pr2_right_arm": ("pr2_description/urdf/pr2.urdf", "torso_lift_link", "r_gripper_palm_link", {}),
    "romeo_left_arm": ("romeo_description/urdf/romeo.urdf", "torso", "l_wrist", {}),
    "icub_left_arm": ("icub_description/robots/icub.urdf", "chest", "l_hand", {}),
    "icub_left_arm_bent": (
        "icub_description/robots/icub.urdf",
        "chest",
        "l_hand",
        {"torso_pitch": 0.4, "torso_yaw": -0.3},
    ),
    "b1_z1": ("b1_description/urdf/b1-z1.urdf", "link00", "link06", {}),
    "human_left_arm": ("human_description/robots/human.urdf", "middle_thorax", "left_hand", {}),
}


def example_robot(name: str, **kw):
    """(robot, import result, URDF path) of an :data:`EXAMPLE_ROBOTS` entry, imported whole
    (``kw`` goes to :func:`symdyn.importers.urdf.read_urdf`, e.g. ``drop``)."""
    from symdyn import load_robot
    from symdyn.importers.urdf import read_urdf

    rel, base, tip, lock, *drop = EXAMPLE_ROBOTS[name]
    path = example_robot_data_dir() / rel
    kw.setdefault("drop", list(drop[0]) if drop else [])
    res = read_urdf(path, base=base, tip=tip, lock=lock, name=kw.pop("name", name), **kw)
    return load_robot(res.text), res, path


_LEGS = {f"leg_{side}_{k}_joint": 0.0 for side in ("left", "right") for k in range(1, 7)}
#: kinematic trees of example-robot-data (issue 29), imported whole with ``import-urdf --tree``:
#: name -> (URDF under robots/, read_urdf arguments, the frame the speed benchmark times,
#: two joints on different branches or None)
EXAMPLE_TREES = {
    "allegro": (
        "allegro_hand_description/urdf/allegro_right_hand.urdf",
        {},
        "link_3.0_tip",
        ("joint_0.0", "joint_4.0"),
    ),
    "panda_tree": ("panda_description/urdf/panda.urdf", {"lock": {"panda_finger_joint1": 0.0}}, "panda_hand_tcp", None),
    "baxter": (
        "baxter_description/urdf/baxter.urdf",
        {"lock": {"l_gripper_l_finger_joint": 0.0, "r_gripper_l_finger_joint": 0.0}},
        "left_gripper",
        ("left_s0", "right_s0"),
    ),
    "talos_upper": (
        "talos_data/robots/talos_reduced.urdf",
        {"base": "base_link", "lock": _LEGS},
        "gripper_left_fingertip_1_link",
        ("arm_left_1_joint", "head_1_joint"),
    ),
}


def example_tree(name: str):
    """(robot, import result, the benchmark's frame) of an :data:`EXAMPLE_TREES` entry."""
    from symdyn import load_robot
    from symdyn.importers.urdf import read_urdf

    rel, kw, frame, _ = EXAMPLE_TREES[name]
    res = read_urdf(example_robot_data_dir() / rel, tree=True, name=name, **kw)
    return load_robot(res.text), res, frame


def example_robot_data_urdf(name: str) -> Path:
    """Path of an example-robot-data URDF: ``"ur5"`` or ``"panda"``, or a path inside ``robots/``."""
    rel = _URDFS.get(name, name)
    path = example_robot_data_dir() / rel
    if not path.is_file():
        raise FileNotFoundError(path)
    return path


def _exact_right_angle(x: float, tol: float) -> float:
    k = round(x / (math.pi / 2))
    return k * (math.pi / 2) if abs(x - k * (math.pi / 2)) <= tol else x


def _remove_links(root: ET.Element, links: set[str]) -> None:
    """Remove the links, the joints whose child they are, and transmission/gazebo elements."""
    for e in list(root):
        if e.tag == "link" and e.get("name") in links:
            root.remove(e)
        elif e.tag == "joint" and e.find("child") is not None and e.find("child").get("link") in links:
            root.remove(e)
        elif e.tag in ("transmission", "gazebo"):
            root.remove(e)


def urdf_model(
    path: str | os.PathLike, *, drop_links: Sequence[str] = (), exact_right_angles: bool = False, tol: float = 1e-9
):
    """``pinocchio.buildModelFromUrdf`` of ``path`` (fixed base; inertias of links on fixed
    joints merged into their parent joint by Pinocchio).

    drop_links: links removed from the URDF first, with every joint whose child they are
        (e.g. :data:`PANDA_HAND_LINKS`).
    exact_right_angles: replace every ``rpy`` angle within ``tol`` of a multiple of pi/2 by
        that multiple in double precision. Many URDFs round pi/2 (the UR5 of
        example-robot-data writes 1.57079632679, 4.9e-12 short), which alone makes them
        differ from an exact DH model at the 1e-11 level; with this option such a
        comparison can be made at round-off level.
    With either option the edited tree is parsed with ``pinocchio.buildModelFromXML``.
    """
    pin = _pin()
    if not drop_links and not exact_right_angles:
        return pin.buildModelFromUrdf(str(path))
    tree = ET.parse(str(path))
    root = tree.getroot()
    drop = set(drop_links)
    known = {e.get("name") for e in root.findall("link")}
    missing = drop - known
    if missing:
        raise KeyError(f"{path}: no links {sorted(missing)}")
    _remove_links(root, drop)
    if exact_right_angles:
        for origin in root.iter("origin"):
            rpy = origin.get("rpy")
            if rpy:
                origin.set("rpy", " ".join(repr(_exact_right_angle(float(x), tol)) for x in rpy.split()))
    return pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))


def urdf_reduced_model(
    path: str | os.PathLike, moving: Sequence[str], locked: Mapping[str, float] | None = None, drop: Sequence[str] = ()
):
    """Pinocchio's model of a whole URDF robot with every joint but ``moving`` locked
    (``pinocchio.buildReducedModel``): the reference for :func:`symdyn.importers.urdf.read_urdf`,
    built from the file by Pinocchio's own parser. ``locked`` gives joint values (default 0;
    continuous joints as angles). Joints that share a name with a link are renamed for
    Pinocchio (its reduction refuses such files). Returns the reduced model, whose joints are
    ``moving`` in order; :func:`configuration` maps joint angles to its configuration vector.
    ``drop``: links whose subtrees are removed from the file first (``--drop``)."""
    pin = _pin()
    root = ET.parse(str(path)).getroot()
    if drop:
        children: dict[str, list] = {}
        for j in root.findall("joint"):
            children.setdefault(j.find("parent").get("link"), []).append(j)
        gone, stack = set(), list(drop)
        while stack:
            link = stack.pop()
            gone.add(link)
            stack.extend(j.find("child").get("link") for j in children.get(link, []))
        _remove_links(root, gone)
    links = {e.get("name") for e in root.findall("link")}
    rename = {}
    for j in root.findall("joint"):
        if j.get("name") in links:
            rename[j.get("name")] = j.get("name") + "__joint"
            j.set("name", rename[j.get("name")])
    for m in root.iter("mimic"):
        if m.get("joint") in rename:
            m.set("joint", rename[m.get("joint")])
    back = {v: k for k, v in rename.items()}
    model = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    q = pin.neutral(model)
    locked = dict(locked or {})
    lock = []
    for jid in range(1, model.njoints):
        name = back.get(model.names[jid], model.names[jid])
        if name in moving:
            continue
        lock.append(jid)
        if name in locked:
            j = model.joints[jid]
            if j.nq == 1:
                q[j.idx_q] = locked[name]
            elif j.nq == 2:  # continuous: (cos, sin)
                q[j.idx_q], q[j.idx_q + 1] = math.cos(locked[name]), math.sin(locked[name])
    reduced = pin.buildReducedModel(model, lock, q)
    names = [back.get(reduced.names[i], reduced.names[i]) for i in range(1, reduced.njoints)]
    if names != list(moving):
        raise ValueError(f"{path}: the reduced model's joints {names} are not {list(moving)}")
    return reduced


def configuration(model, q) -> np.ndarray:
    """Pinocchio's configuration vector for one angle (or length) per joint: continuous joints
    (nq = 2) take (cos q, sin q)."""
    out = []
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        x = float(q[j.idx_v])
        out += [x] if j.nq == 1 else [math.cos(x), math.sin(x)]
    return np.array(out)


def ur5_urdf_model(exact_right_angles: bool = False):
    """example-robot-data's UR5 (ur5_robot.urdf): 6 joints; world = base_link; frame
    ``tool0`` is UR's flange (the frame {6} of UR's DH table). See :func:`urdf_model` for
    ``exact_right_angles``."""
    return urdf_model(example_robot_data_urdf("ur5"), exact_right_angles=exact_right_angles)


def panda_arm_urdf_model(with_hand: bool = False):
    """example-robot-data's Panda (panda.urdf). Without the hand (default): links
    :data:`PANDA_HAND_LINKS` dropped, leaving the 7-joint arm with its flange frame
    ``panda_link8``. With the hand: 9 joints (two prismatic fingers)."""
    path = example_robot_data_urdf("panda")
    return urdf_model(path) if with_hand else urdf_model(path, drop_links=PANDA_HAND_LINKS)


#: floating-base robots of example-robot-data (import-urdf --tree --floating): name -> (URDF inside robots/, the feet)
FLOATING_ROBOTS = {
    "solo12": ("solo_description/robots/solo12.urdf", ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")),
    "anymal": ("anymal_c_simple_description/urdf/anymal.urdf", ("LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT")),
    "talos": ("talos_data/robots/talos_reduced.urdf", ("left_sole_link", "right_sole_link")),
}


def floating_robot(name: str):
    """(robot, its feet frames) of a FLOATING_ROBOTS entry, imported whole with a floating base."""
    import symdyn
    from symdyn.importers.urdf import read_urdf

    path, feet = FLOATING_ROBOTS[name]
    res = read_urdf(example_robot_data_dir() / path, tree=True, floating=True, name=name, frames=list(feet))
    return symdyn.load_robot(res.text), feet
