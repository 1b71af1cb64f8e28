"""Kinematics: link frames and tool frame in both conventions against the numeric twin."""

import numpy as np
import pytest
from support.shared import ALL_ROBOTS, dynamics, ev, parameter_values, random_states, rel_err, robot, tolerance, twin

from symdyn.kinematics.frames import chain_of
from symdyn.verify import numeric_ne as NE


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_transforms_match_numeric_twin(name):
    d = dynamics(name)
    values = parameter_values(robot(name))
    chain = twin(name, values)
    q, _, _ = random_states(d.dof, 10, seed=2)
    for i, T in enumerate(d.transforms):
        got = ev(d, T, values, q)
        if i < d.dof:
            want = np.array([NE.link_transforms(chain, a)[i] for a in q])
        else:
            want = np.array([NE.tool_transform(chain, a) for a in q])
        assert rel_err(got, want) < tolerance(name)


def test_standard_dh_joint_frames_put_the_axis_on_z():
    # joint i of a standard-DH robot moves about z_{i-1}: the joint-frame step must rotate about its Z
    # (the description's frames, as kinematics builds them: no derivation needed)
    frames = chain_of(robot("spatial_3dof_std")).frames
    assert frames[0].pre == frames[0].pre.eye(4)
    assert frames[1].pre != frames[1].pre.eye(4)  # Tx(a_1) Rx(alpha_1) of the previous link
