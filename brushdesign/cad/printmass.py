"""The mass of a printed part at the print settings (infill, walls, material density).

An FDM slicer prints each part as a shell of solid material around sparse
infill: ``perimeters`` extrusion lines on every side wall (and around every
hole), ``top_layers`` solid layers under every upward face and
``bottom_layers`` over every downward face; the rest is infill at the
``infill`` fraction.  The shell volume is estimated from the mesh's surface:

    V_shell = A_side * perimeters * w + A_up * top_layers * h + A_down * bottom_layers * h

(``w`` the spacing of neighbouring extrusion lines, ``1.125 nozzle - h (1 -
pi/4)`` in PrusaSlicer's flow model; ``h`` the layer height; a face counts as
up/down when its normal is within 60 deg of vertical), capped at the part's volume, and

    m = density * (V_shell + infill * (V - V_shell)).

Where walls meet at edges the shells overlap and the estimate counts them
twice; the tests measure it against PrusaSlicer's own filament estimate at the
same settings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from brushdesign.cad import units
from brushdesign.spec.model import Cad

#: Extrusion width, in nozzle diameters (PrusaSlicer's automatic width).
EXTRUSION_FACTOR = 1.125
#: |n_z| above which a face is printed as top or bottom layers (cos 60 deg).
FLAT_NORMAL = 0.5


@dataclass(frozen=True)
class PrintedMass:
    """The printed mass of one part (SI).

    Attributes
    ----------
    volume : float [m^3]        solid volume of the mesh
    shell_volume : float [m^3]  estimated solid shell
    mass : float [kg]           at the print settings
    solid_mass : float [kg]     if printed 100 % solid
    centroid : ndarray (3,) [m] centre of the solid volume, in the mesh frame
    """

    volume: float
    shell_volume: float
    mass: float
    solid_mass: float
    centroid: np.ndarray


def printed_mass(mesh_mm: trimesh.Trimesh, cad: Cad) -> PrintedMass:
    """Printed mass of a millimetre mesh at the spec's print settings."""
    normal_z = mesh_mm.face_normals[:, 2]
    area = mesh_mm.area_faces
    up = float(area[normal_z >= FLAT_NORMAL].sum())
    down = float(area[normal_z <= -FLAT_NORMAL].sum())
    side = float(area.sum()) - up - down
    layer = units.to_millimetres(cad.layer_height)
    # neighbouring lines overlap by h (1 - pi/4): the spacing of PrusaSlicer's flow model
    width = EXTRUSION_FACTOR * units.to_millimetres(cad.nozzle) - layer * (1.0 - np.pi / 4.0)
    shell_mm3 = (
        side * cad.perimeters * width + (up * cad.top_layers + down * cad.bottom_layers) * layer
    )
    volume_mm3 = float(mesh_mm.volume)
    shell_mm3 = min(shell_mm3, volume_mm3)
    volume = units.volume_from_cubic_millimetres(volume_mm3)
    shell = units.volume_from_cubic_millimetres(shell_mm3)
    mass = cad.density * (shell + cad.infill * (volume - shell))
    return PrintedMass(
        volume=volume,
        shell_volume=shell,
        mass=mass,
        solid_mass=cad.density * volume,
        centroid=units.lengths_from_millimetres(mesh_mm.center_mass),
    )
