"""Written outputs: files, determinism, 3MF units, the CLI and the output guard."""

from __future__ import annotations

import json
import math
import zipfile

import pytest
import trimesh

from brushdesign.cad import write_parts
from brushdesign.cli import main
from brushdesign.io import OutputDir

DIFFDRIVE_SETS = [
    "--set",
    "brush.length=6mm",
    "--set",
    "brush.inclination=45deg",
    "--set",
    "motor.speed=10000rpm",
]


def test_same_input_same_bytes(tmp_path, head_design):
    first = write_parts(head_design.spec, OutputDir(tmp_path / "a"), slice_with_slicer=False)
    write_parts(head_design.spec, OutputDir(tmp_path / "b"), slice_with_slicer=False)
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "b").iterdir())
    assert {"parts.json", "parts.3mf", "brush-mount.stl", "body.stl"} <= set(names)
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    assert json.loads((tmp_path / "a" / "parts.json").read_text()) == first


def test_stl_is_millimetres_and_matches_parts_json(tmp_path, paper_design):
    summary = write_parts(paper_design.spec, OutputDir(tmp_path), slice_with_slicer=False)
    for entry in summary["parts"]:
        mesh = trimesh.load_mesh(tmp_path / entry["file"], file_type="stl")
        assert mesh.is_watertight
        size_mm = [v * 1e3 for v in entry["bounding_box_m"]["size"]]
        assert list(mesh.extents) == pytest.approx(size_mm, abs=1e-3)
        assert mesh.volume * 1e-9 == pytest.approx(entry["volume_m3"], rel=1e-5)
        assert entry["solid_mass_kg"] == pytest.approx(entry["volume_m3"] * 1240.0)
        assert 0 < entry["mass_kg"] <= entry["solid_mass_kg"]  # printed at 20 % infill
    total = math.fsum(e["mass_kg"] * e["quantity"] for e in summary["parts"])
    assert summary["total_mass_kg"] == pytest.approx(total)


def test_3mf_holds_every_copy_in_millimetres(tmp_path, paper_design):
    summary = write_parts(paper_design.spec, OutputDir(tmp_path), slice_with_slicer=False)
    with zipfile.ZipFile(tmp_path / "parts.3mf") as archive:
        model = archive.read("3D/3dmodel.model").decode()
        assert all(info.date_time == (1980, 1, 1, 0, 0, 0) for info in archive.infolist())
    assert 'unit="millimeter"' in model
    scene = trimesh.load(tmp_path / "parts.3mf", file_type="3mf")
    assert len(scene.graph.nodes_geometry) == sum(e["quantity"] for e in summary["parts"])


def test_cli_writes_default_folder(tmp_path, monkeypatch, specs_dir):
    monkeypatch.chdir(tmp_path)
    spec = str(specs_dir / "toothbrush-diffdrive.yaml")
    assert main(["cad", spec, *DIFFDRIVE_SETS, "--no-slice"]) == 0
    folder = tmp_path / "cad" / "toothbrush-diffdrive"
    data = json.loads((folder / "parts.json").read_text())
    assert [p["name"] for p in data["parts"]] == ["body", "brush-mount"]
    assert data["units"]["mesh_files"] == "millimetre"


def test_cli_refuses_foreign_files_and_free_variables(tmp_path, specs_dir, capsys):
    spec = str(specs_dir / "toothbrush-diffdrive.yaml")
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["cad", spec, *DIFFDRIVE_SETS, "-o", str(tmp_path), "--no-slice"]) == 2
    assert "did not write" in capsys.readouterr().err
    assert main(["cad", spec, *DIFFDRIVE_SETS, "-o", str(tmp_path), "--force", "--no-slice"]) == 0
    assert (tmp_path / "notes.txt").read_text() == "mine"
    assert main(["cad", spec, "-o", str(tmp_path / "x"), "--no-slice"]) == 2
    assert "brush.length" in capsys.readouterr().err
