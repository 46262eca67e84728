"""gaitmix.export_resolved_urdf: published humanoid URDFs (scripts/fetch-robots.sh) made
loadable by MuJoCo's URDF import, which reads neither package:// URIs nor COLLADA meshes.

JVRC-1 names COLLADA files behind package://jvrc_description/, so MuJoCo cannot open it as
published; GR1T2 names binary STL files on relative paths. The exported copies compile with
MuJoCo's defaults (``MjSpec.from_file`` then ``compile``: no ``strippath`` or ``meshdir``
setting is needed, the mesh paths being absolute), with the visual meshes kept too
(``<compiler discardvisual="false"/>``; MuJoCo's URDF import discards them by default, and
setting ``spec.compiler.discardvisual`` after ``from_file`` is too late). The compiled model's
mass is the URDF's with ``spec.compiler.fusestatic = False``, as examples/mujoco_h6.py sets it
(measured, MuJoCo 4.1.0: with the default ``fusestatic``, the root link, which has no joint to
the world, is fused into the world body with every link fixed to it, and their mass is lost:
52.4 of JVRC-1's 62.4 kg, 50.5 of GR1T2's 54.5 kg).
"""

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import pytest

import gaitmix

ROOT = Path(__file__).resolve().parents[3]
PUBLISHED = ROOT / "target" / "published-robots"
ROBOTS = {
    "jvrc1": "jvrc/jvrc_description/urdf/jvrc1.urdf",
    "gr1t2": "gr1t2/fourier_robot_descriptions/assets/urdf/gr1t2.urdf",
}


def published(name: str) -> Path:
    p = PUBLISHED / ROBOTS[name]
    assert p.is_file(), f"{p} is missing: run `bash scripts/fetch-robots.sh` first (scripts/test.sh does)"
    return p


def urdf_mass(urdf: Path) -> float:
    root = ET.parse(urdf).getroot()
    return sum(float(m.get("value")) for m in root.iter("mass"))


def mesh_files(urdf: Path) -> list[str]:
    return [m.get("filename") for m in ET.parse(urdf).getroot().iter("mesh")]


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_exported_urdf_compiles_in_mujoco_with_the_urdf_mass(name, tmp_path):
    src = published(name)
    out = gaitmix.export_resolved_urdf(str(src), str(tmp_path / "out"))
    assert Path(out) == (tmp_path / "out" / src.name).resolve()
    files = mesh_files(Path(out))
    assert len(files) == len(mesh_files(src)) > 0
    for f in files:
        p = Path(f)
        assert p.is_absolute() and p.is_file() and p.suffix == ".stl", f
        assert p.parent == (tmp_path / "out" / "meshes").resolve(), f
    spec = mujoco.MjSpec.from_file(out)
    spec.compiler.fusestatic = False
    model = spec.compile()
    assert model.body_mass.sum() == pytest.approx(urdf_mass(src), abs=1e-6)
    assert model.nmesh > 0 or name == "gr1t2"  # GR1T2's collision shapes are cylinders


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_exported_visual_meshes_compile_too(name, tmp_path):
    """With MuJoCo told to keep the visual geoms, every exported STL is read."""
    out = Path(gaitmix.export_resolved_urdf(published(name), tmp_path / "out"))
    text = out.read_text()
    head = text.index(">", text.index("<robot")) + 1
    kept = tmp_path / "kept.urdf"
    kept.write_text(text[:head] + '<mujoco><compiler discardvisual="false"/></mujoco>' + text[head:])
    spec = mujoco.MjSpec.from_file(str(kept))
    spec.compiler.fusestatic = False
    model = spec.compile()
    assert model.nmesh == len(set(mesh_files(out))) == len(list((out.parent / "meshes").iterdir()))
    assert model.body_mass.sum() == pytest.approx(urdf_mass(out), abs=1e-6)


def test_published_jvrc1_does_not_compile_without_the_export():
    with pytest.raises(ValueError, match="package:"):
        mujoco.MjSpec.from_file(str(published("jvrc1"))).compile()


def test_a_missing_mesh_is_a_robot_error(tmp_path):
    urdf = tmp_path / "r.urdf"
    urdf.write_text('<robot name="r"><link name="base"><visual><geometry>'
                    '<mesh filename="package://nopkg/none.dae"/></geometry></visual></link></robot>')
    with pytest.raises(gaitmix.RobotError, match="link `base`"):
        gaitmix.export_resolved_urdf(str(urdf), str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()
    with pytest.raises(OSError):
        gaitmix.export_resolved_urdf(str(tmp_path / "none.urdf"), str(tmp_path / "out"))
