"""The robot as built: mass closure, assembly drawings, build steps, catalogue BOM.

Reads the ``mass`` and ``build`` keys of design.json and the ``assembly``,
``plates`` and ``bom`` keys of parts.json (SI); the drawings place the STL
meshes (millimetres) and the components (boxes or cylinders of their
catalogue size) at their assembly placements, once assembled and once
exploded (each part lifted by its rank), in the same plotly 3D view as the
parts preview.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import plotly.graph_objects as go

from brushdesign.formats.parts import PartsFile
from brushdesign.report import parts3d
from brushdesign.report.runs import number
from brushdesign.report.style import SERIES, new_figure

#: Most triangles drawn per part in the assembly drawings (they repeat the preview's meshes).
ASSEMBLY_FACES = 2500
#: Lift between exploded parts [mm].
EXPLODE_MM = 25.0
_GREY = "#8c8c8c"


def mass_rows(document: dict) -> list[tuple[str, str]]:
    """Rows of the mass closure table ([] when design.json has no ``mass``)."""
    mass = document.get("mass")
    if not isinstance(mass, dict):
        return []
    used, built = number(mass.get("used_kg")), number(mass.get("built_kg"))
    rows = [
        ("mass used by the physics", "not given" if used is None else f"{used * 1e3:.4g} g"),
        (
            "source",
            "the spec's robot.mass"
            if mass.get("source") == "spec"
            else "the built mass (spec without robot.mass)",
        ),
        (
            "built mass (printed parts + components + bristles)",
            "not built" if built is None else f"{built * 1e3:.4g} g",
        ),
    ]
    diff, tol = number(mass.get("relative_difference")), number(mass.get("tolerance"))
    if diff is not None:
        rows.append(
            (
                "difference",
                f"{100 * diff:+.3g} %" + ("" if tol is None else f" (tolerance {100 * tol:.3g} %)"),
            )
        )
    if mass.get("iterations") is not None:
        rows.append(("optimize-and-build rounds", str(mass.get("iterations"))))
    if mass.get("closes") is not None:
        rows.append(
            ("mass closure", "met" if mass.get("closes") else "NOT met (constraint mass_closure)")
        )
        if (
            mass.get("source") == "spec"
            and used is not None
            and built is not None
            and built > used
            and not mass.get("closes")
        ):
            rows.append(
                (
                    "printed parts",
                    "heavier than the spec's robot.mass: the physics "
                    "assumed a lighter robot than the one built",
                )
            )
    return rows


def _box(centre: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    vertices = centre + corners * size
    faces = np.array(
        [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ]
    )
    return vertices, faces


def _component_size_mm(component: dict) -> np.ndarray:
    size = [number(v) or 0.0 for v in component.get("size_m") or [0, 0, 0]][:3]
    length, width, height = (1e3 * v for v in (size + [0.0, 0.0, 0.0])[:3])
    if component.get("shape") == "coin" and component.get("kind") != "motor":
        return np.array([width, width, length])  # a coin cell lies flat
    if component.get("shape") in ("cylinder", "coin"):  # motors: axle along x
        return np.array([length, width, width])
    return np.array([length, width, height])


def assembly_figure(
    assembly: Mapping[str, Any], rows: list[dict], exploded: bool
) -> go.Figure | None:
    """The robot assembled (or exploded) in the robot frame [mm]; None without meshes."""
    meshes = {}
    for row in rows:
        mesh = parts3d.load_mesh(row["path"]) if row["path"] is not None else None
        if mesh is not None:
            meshes[row["name"]] = parts3d.decimate(*mesh, max_faces=ASSEMBLY_FACES)
    if not meshes:
        return None
    title = (
        "Exploded view (mm): parts lifted in assembly order"
        if exploded
        else "Assembled robot (mm): parts, components and floor contacts"
    )
    fig = new_figure(title, height=520)
    names = [p.get("name") for p in assembly.get("parts", []) if isinstance(p, dict)]
    order = {name: rank for rank, name in enumerate(dict.fromkeys(names))}
    for placed in assembly.get("parts", []):
        name = placed.get("name") if isinstance(placed, dict) else None
        if name not in meshes:
            continue
        vertices, faces = meshes[name]
        offset = np.array(
            [1e3 * (number(v) or 0.0) for v in placed["placement"].get("translation_m", [0, 0, 0])]
        )
        centre = np.array(
            [
                0.5 * (vertices[:, 0].min() + vertices[:, 0].max()),
                0.5 * (vertices[:, 1].min() + vertices[:, 1].max()),
                vertices[:, 2].min(),
            ]
        )
        lift = EXPLODE_MM * order[name] if exploded else 0.0
        v = vertices - centre + offset + np.array([0.0, 0.0, lift])
        fig.add_trace(
            go.Mesh3d(
                x=np.round(v[:, 0], 3),
                y=np.round(v[:, 1], 3),
                z=np.round(v[:, 2], 3),
                i=faces[:, 0].astype(np.int32),
                j=faces[:, 1].astype(np.int32),
                k=faces[:, 2].astype(np.int32),
                name=f"{name} {placed.get('copy', '')}",
                color=SERIES[order[name] % len(SERIES)],
                opacity=0.55 if not exploded else 1.0,
                flatshading=True,
                hovertemplate=f"{name}<extra></extra>",
                showlegend=True,
            )
        )
    top_lift = EXPLODE_MM * len(order) if exploded else 0.0
    for component in assembly.get("components", []):
        if not isinstance(component, dict) or component.get("kind") == "bristles":
            continue
        position = np.array(
            [
                1e3 * (number(v) or 0.0)
                for v in component["placement"].get("translation_m", [0, 0, 0])
            ]
        )
        vertices, faces = _box(
            position + np.array([0.0, 0.0, top_lift]), _component_size_mm(component)
        )
        fig.add_trace(
            go.Mesh3d(
                x=vertices[:, 0],
                y=vertices[:, 1],
                z=vertices[:, 2],
                i=faces[:, 0],
                j=faces[:, 1],
                k=faces[:, 2],
                name=str(component.get("name")),
                color=_GREY,
                opacity=0.8,
                flatshading=True,
                showlegend=True,
                hovertemplate=f"{component.get('name')}<extra></extra>",
            )
        )
    contacts = np.array(
        [
            [1e3 * (number(a) or 0.0), 1e3 * (number(b) or 0.0)]
            for a, b in assembly.get("contacts_m", [])
        ]
    ).reshape(-1, 2)
    com = [1e3 * (number(v) or 0.0) for v in assembly.get("center_of_mass_m", [0, 0, 0])]
    if len(contacts):
        fig.add_trace(
            go.Scatter3d(
                x=contacts[:, 0],
                y=contacts[:, 1],
                z=np.zeros(len(contacts)),
                mode="markers",
                marker=dict(size=3, color="black"),
                name="floor contacts",
            )
        )
    if not exploded:
        fig.add_trace(
            go.Scatter3d(
                x=[com[0], com[0]],
                y=[com[1], com[1]],
                z=[com[2], 0.0],
                mode="lines+markers",
                marker=dict(size=4, color="red"),
                line=dict(color="red"),
                name="centre of mass",
            )
        )
    fig.update_layout(
        scene=dict(
            aspectmode="data", xaxis_title="x [mm]", yaxis_title="y [mm]", zaxis_title="z [mm]"
        ),
        margin=dict(l=0, r=0, t=56, b=0),
    )
    return fig


def build_context(document: dict, parts: PartsFile | None, rows: list[dict]) -> dict:
    """Everything the 'robot as built' block shows."""
    build = document.get("build") if isinstance(document.get("build"), dict) else {}
    context: dict = {
        "mass_rows": mass_rows(document),
        "failure": "",
        "steps": [],
        "figures": [],
        "stance": [],
        "bom": None,
        "plates": [],
    }
    if build.get("status") == "not buildable":
        context["failure"] = str(build.get("message", "the parts cannot be built"))
    if parts is None:
        return context
    assembly = parts.assembly
    if assembly is not None:
        context["steps"] = [str(s) for s in assembly.get("steps", [])]
        margin = number(assembly.get("stance_margin_m"))
        chosen = assembly.get("chosen_components") or {}
        context["stance"] = [
            ("floor contacts", str(len(assembly.get("contacts_m", [])))),
            (
                "centre of mass inside the support polygon by",
                ""
                if margin is None
                else f"{margin * 1e3:.3g} mm (at least "
                f"{1e3 * (number(assembly.get('min_stance_margin_m')) or 0):.3g} mm)",
            ),
        ] + [
            (
                f"{kind}",
                f"{c.get('name')}"
                + ("" if c.get("given") else " (default for this size and layout)"),
            )
            for kind, c in chosen.items()
            if isinstance(c, dict)
        ]
        for exploded in (False, True):
            fig = assembly_figure(assembly, rows, exploded)
            if fig is not None:
                context["figures"].append(
                    {
                        "id": "fig-exploded" if exploded else "fig-assembled",
                        "figure": fig,
                        "caption": "Drag to rotate.",
                    }
                )
    context["plates"] = [
        (str(p.get("file")), len(p.get("parts", [])), number(p.get("print_time_s")))
        for p in parts.plates
    ]
    if parts.bom is not None:
        context["bom"] = dict(parts.bom)
    return context
