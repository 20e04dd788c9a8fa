"""Every OSQP settings dictionary the controllers use, in one table.

``loop`` is the per-step MPC of both layouts (plain and offset-free): eps 1e-5
in scaled units (1e-5 of the speed limit), no polishing, no over-relaxation
(``alpha`` 1: warm-started from the shifted plan, ADMM then meets the tolerance
in about 4 iterations on the holonomic QP and 8 on the differential drive's,
against about 8 and 30 with OSQP's 1.6), the termination test every 4
iterations and a rho update only after 40, so an ordinary step costs no
refactorization while a hard one still adapts rho.

``check`` is the solver compared against OSQP's generated C code (generated
and Python alike): cold start, tolerances far below the 1e-6 agreement
required, rho updated every 25 iterations (the differential drive's generated
solver, with matrix updates, refactorizes).  ``holonomic-check`` keeps a fixed
rho instead: the generated solver of the vector-update mode cannot
refactorize, so Python keeps the same fixed rho, chosen for these QPs.

Examples
--------
>>> osqp_settings("loop")["eps_abs"]
1e-05
>>> osqp_settings("holonomic-check")["rho"]
10.0
"""

from __future__ import annotations

from types import MappingProxyType

_LOOP = {
    "eps_abs": 1e-5,
    "eps_rel": 1e-5,
    "max_iter": 4000,
    "polishing": False,
    "verbose": False,
    "warm_starting": True,
    "alpha": 1.0,
    "check_termination": 4,
    "adaptive_rho_interval": 40,
}
_CHECK = {
    "eps_abs": 1e-8,
    "eps_rel": 1e-8,
    "max_iter": 50000,
    "polishing": False,
    "verbose": False,
    "warm_starting": False,
    "alpha": 1.6,
    "adaptive_rho": True,
    "adaptive_rho_interval": 25,
    "check_termination": 5,
    "eps_prim_inf": 1e-12,
    "eps_dual_inf": 1e-12,
}

#: name -> OSQP settings (read-only; :func:`osqp_settings` returns a copy).
OSQP_SETTINGS = MappingProxyType(
    {
        "loop": MappingProxyType(_LOOP),
        "check": MappingProxyType(_CHECK),
        "holonomic-check": MappingProxyType({**_CHECK, "adaptive_rho": False, "rho": 10.0}),
    }
)


def osqp_settings(name: str) -> dict:
    """A fresh copy of the settings ``name`` of :data:`OSQP_SETTINGS`."""
    return dict(OSQP_SETTINGS[name])
