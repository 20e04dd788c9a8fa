"""The MJCF file of a design: it loads, and its masses and stiffnesses are the design's."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import mujoco
import pytest

from brushdesign.sim.mjcf import mjcf_xml, robot_model
from brushdesign.sim.run import settled_mjcf
from brushdesign.spec import Design
from brushdesign.spec.loader import parse_spec

from .conftest import STRONG

#: The bristle of STRONG, written out again here.
E, D, N, L, DENSITY = 2.5e9, 0.2e-3, 40, 5.7e-3, 1140.0


@pytest.fixture(scope="module")
def loaded(tmp_path_factory, strong_design):
    _, _, xml = settled_mjcf(strong_design)
    path = tmp_path_factory.mktemp("mjcf") / "robot.xml"
    path.write_text(xml)
    return mujoco.MjModel.from_xml_path(str(path)), xml


def test_loads_from_file_with_robot_and_keyframe(loaded):
    """Reference: MuJoCo's own XML compiler (MjModel.from_xml_path)."""
    m, _ = loaded
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "robot") == 1
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "run") == 0
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE


def test_total_mass_is_the_spec_mass(loaded):
    """Reference: the spec's robot mass, 60 g; MuJoCo's compiled subtree mass within 1 %."""
    m, _ = loaded
    robot = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "robot")
    assert m.body_subtreemass[robot] == pytest.approx(0.060, rel=0.01)


def test_hinge_stiffness_is_n_3EI_over_l(loaded):
    """Reference: closed-form cantilever torque stiffness n 3 E I / l with
    I = pi d^4 / 64, from E, d, n, l written out in this test; each set's links add up
    to the set's stiffness, and each set is split into two equal tufts."""
    m, _ = loaded
    second_moment = math.pi * D**4 / 64.0
    per_set = N * 3.0 * E * second_moment / L
    sets: dict[str, list[float]] = {}
    for j in range(m.njnt):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name.startswith("brush"):
            sets.setdefault(name.split("_")[0], []).append(float(m.jnt_stiffness[j]))
    assert sorted(sets) == ["brush0", "brush1"]
    for stiffnesses in sets.values():
        assert sum(stiffnesses) == pytest.approx(per_set, rel=0.01)
        assert stiffnesses == pytest.approx([per_set / 2] * 2, rel=0.01)


def test_brush_mass_matches_the_bristles(loaded):
    """Reference: closed-form bristle mass n rho (pi d^2 / 4) l per set."""
    m, _ = loaded
    per_set = N * DENSITY * math.pi * D**2 / 4 * L
    links = [
        b
        for b in range(m.nbody)
        if mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b).startswith("brush")
    ]
    assert sum(m.body_mass[b] for b in links) == pytest.approx(2 * per_set, rel=1e-6)


def test_settings_are_explained_and_keyframe_reads_back(loaded):
    """Reference: the XML text itself (comments and the key's numbers, parsed back)."""
    m, xml = loaded
    assert "solref" in xml and "why" in xml.lower()
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    key = ET.fromstring(xml).find("keyframe/key")
    qpos = [float(x) for x in key.get("qpos").split()]
    assert qpos == pytest.approx(list(m.key_qpos[0]), rel=1e-12, abs=1e-15)  # quaternion normalised
    assert m.key_ctrl[0] == pytest.approx([1000.0, 1000.0])


def test_same_design_same_bytes(strong_design):
    """Reference: a second build of the same design (determinism)."""
    assert settled_mjcf(strong_design)[2] == settled_mjcf(strong_design)[2]


@pytest.mark.parametrize(
    "layout, extra, links",
    [
        ("single", "", 4),
        ("holonomic", "", 3),
    ],
)
def test_other_layouts_stand(layout, extra, links):
    """Reference: MuJoCo's compiler and the spec mass (single: four tufts, holonomic:
    three rods)."""
    text = STRONG.replace("layout: differential", f"layout: {layout}{extra}").replace(
        "  track_width: 40 mm\n", ""
    )
    model = robot_model(Design.from_spec(parse_spec(text)))
    assert len(model.links) == links
    m = mujoco.MjModel.from_xml_string(mjcf_xml(model))
    assert m.body_subtreemass[1] == pytest.approx(0.060, rel=0.01)
