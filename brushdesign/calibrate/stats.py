"""Statistics of a weighted least-squares fit from its Jacobian at the optimum.

The parameters are log factors ``q`` on the spec's values, so the columns of the
weighted Jacobian ``J = d r / d q`` (``r`` the residuals over their standard
deviations) are relative sensitivities and its singular values compare across
parameters.  With ``J = U S V^T``:

* the covariance of ``q`` is ``s^2 V S^-2 V^T`` over the determined directions,
  ``s^2 = 1`` when the data give their standard deviations (scaled by the reduced
  chi-square only when it is implausibly large) and ``RSS / (n - p)`` otherwise;
* a direction ``v_j`` is determined by the data when its 95 % half-width
  ``k s / S_j`` is below one (the data fix that combination to better than a
  factor ``e``).  The other directions are the null space: along them the
  speeds do not change (in the quasi-static range ``v`` depends on ``m r / (E I)``
  only, so the modulus and the unbalance move together);
* a parameter is identifiable when its unit vector lies in the determined
  space; otherwise only combinations ``prod value_k^a_k`` with ``a`` in the
  determined space are, and those are reported instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Largest 95 % half-width of a determined direction, in log factor.
DETERMINED_HALF_WIDTH = 1.0
#: Singular values below this share of the largest are zero whatever the noise.
RANK_RTOL = 1e-9
#: |standardized residual| above this marks an outlier.
OUTLIER_Z = 3.0


@dataclass(frozen=True)
class FitStatistics:
    """Everything derived from ``J`` and ``r`` at the optimum.

    Attributes
    ----------
    covariance : (p, p) array   of the log factors over the determined directions
    quantile : float            two-sided 95 % quantile (normal or Student t)
    sigma_scale : float         ``s``: 1 for known standard deviations, else estimated
    singular_values : (p,) array  of ``J``, descending
    determined : (p, p) array   orthonormal basis of the determined directions (columns)
    null : (p, p) array         basis of the undetermined ones (columns)
    identifiable : (p,) bool array
    standardized : (n,) array   residuals over ``s sqrt(1 - h_ii)``
    chi_square : float          ``r . r``
    dof : int                   ``n - rank``
    note : str                  how ``s`` was obtained
    """

    covariance: np.ndarray
    quantile: float
    sigma_scale: float
    singular_values: np.ndarray
    determined: np.ndarray
    null: np.ndarray
    identifiable: np.ndarray
    standardized: np.ndarray
    chi_square: float
    dof: int
    note: str

    @property
    def condition_number(self) -> float | None:
        """Largest over smallest singular value (None when one is zero)."""
        s = self.singular_values
        return float(s[0] / s[-1]) if s.size and s[-1] > 0 else None


def fit_statistics(jacobian: np.ndarray, residuals: np.ndarray, known_sigma: bool) -> FitStatistics:
    """Covariance, identifiability and standardized residuals (see the module docstring).

    Parameters
    ----------
    jacobian : (n, p) array   ``d r / d q`` of the weighted residuals
    residuals : (n,) array    weighted residuals at the optimum
    known_sigma : bool        the weights are the runs' standard deviations

    Examples
    --------
    Two parameters that enter only through their difference: one direction only.

    >>> J = np.array([[1.0, -1.0], [2.0, -2.0], [3.0, -3.0]])
    >>> st = fit_statistics(J, np.array([0.1, -0.1, 0.05]), known_sigma=True)
    >>> st.identifiable.tolist(), st.null.shape[1]
    ([False, False], 1)
    """
    from scipy import stats as sps

    n, p = jacobian.shape
    _, s, vt = np.linalg.svd(jacobian, full_matrices=True) if n else (None, np.zeros(p), np.eye(p))
    s = np.concatenate([s, np.zeros(p - s.size)]) if s.size < p else s[:p]
    v = vt.T
    rank = int(np.sum(s > RANK_RTOL * max(float(s[0]) if s.size else 0.0, 1e-300)))
    chi2 = float(residuals @ residuals)
    dof = n - rank
    if known_sigma:
        scale2, note = 1.0, "from the runs' velocity_std"
        if dof > 0 and chi2 > sps.chi2.ppf(0.99, dof):
            scale2 = chi2 / dof
            note = (
                f"from the runs' velocity_std scaled by sqrt(chi^2 / dof) = "
                f"{math.sqrt(scale2):.3g}: the scatter exceeds the stated uncertainties"
            )
        quantile = float(sps.norm.ppf(0.975)) if scale2 == 1.0 else float(sps.t.ppf(0.975, dof))
    else:
        scale2 = chi2 / dof if dof > 0 else math.inf
        quantile = float(sps.t.ppf(0.975, dof)) if dof > 0 else math.inf
        note = (
            f"a constant relative error, estimated from the scatter about the fit ({dof} "
            "degrees of freedom)"
        )
    sigma = math.sqrt(scale2)
    determined_mask = np.zeros(p, dtype=bool)
    for j in range(rank):
        determined_mask[j] = quantile * sigma / s[j] < DETERMINED_HALF_WIDTH
    basis, null = v[:, determined_mask], v[:, ~determined_mask]
    inverse = np.zeros(p)
    inverse[determined_mask] = 1.0 / s[determined_mask] ** 2
    covariance = scale2 * (v * inverse) @ v.T
    identifiable = np.linalg.norm(null, axis=1) < 1e-6 if null.size else np.ones(p, dtype=bool)
    projector = jacobian @ (v * inverse) @ v.T @ jacobian.T if n else np.zeros((0, 0))
    leverage = np.clip(np.diag(projector), 0.0, 1.0 - 1e-12) if n else np.zeros(0)
    standardized = (
        residuals / (sigma * np.sqrt(1.0 - leverage)) if math.isfinite(sigma) else (np.zeros(n))
    )
    return FitStatistics(
        covariance, quantile, sigma, s, basis, null, identifiable, standardized, chi2, dof, note
    )


def combination_vectors(stats: FitStatistics) -> list[np.ndarray]:
    """Exponent vectors of the combinations the data determine among the parameters that
    are not identifiable one by one.

    Each vector is scaled so its largest exponent is 1 (and rounded to halves when
    it is that close), positive on the first parameter it involves.
    """
    p = stats.identifiable.size
    if stats.identifiable.all() or stats.determined.shape[1] == 0:
        return []
    projector = stats.determined @ stats.determined.T
    keep = ~stats.identifiable
    block = projector[np.ix_(keep, keep)]
    eigenvalues, eigenvectors = np.linalg.eigh(block)
    out = []
    for value, vector in zip(eigenvalues, eigenvectors.T, strict=True):
        if value < 1.0 - 1e-6:
            continue
        full = np.zeros(p)
        full[keep] = vector
        full /= full[np.argmax(np.abs(full))]
        rounded = np.round(full * 2.0) / 2.0
        if np.max(np.abs(rounded - full)) < 1e-3:
            full = rounded
        first = full[np.nonzero(np.abs(full) > 1e-9)[0][0]]
        out.append(full * math.copysign(1.0, first))
    return out


def correlation(stats: FitStatistics) -> np.ndarray:
    """Correlation of the log factors.

    Along undetermined directions the data allow any value; the correlation is
    taken in the limit of a very wide spread there, so two parameters that move
    together show ``+1`` (not the artefact of a pseudo-inverse).
    """
    covariance = stats.covariance.copy()
    if stats.null.size:
        spread = 1e6 * max(float(np.max(np.diag(covariance), initial=0.0)), 1.0)
        covariance = covariance + spread * stats.null @ stats.null.T
    sd = np.sqrt(np.clip(np.diag(covariance), 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        corr = covariance / np.outer(sd, sd)
    corr[~np.isfinite(corr)] = 0.0
    np.fill_diagonal(corr, 1.0)
    return np.clip(corr, -1.0, 1.0)
