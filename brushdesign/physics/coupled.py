"""The body on its brushes: a two-mass model of one brush set in the stick phase.

While the tips stick to the floor, the body (its share ``M_s`` of the robot mass
for this set) rides on the brush, which acts as a spring along the brush normal
``n = (-sin a, cos a)``: ``K = 3 E I / l^3`` (``E I`` of the whole set).  The
brush has a mass of its own, and its own bending mode.  Both are kept in a
lumped chain along the normal::

    tip (pinned) --k_b-- brush mass m_2 --k_a-- body m_1 = M_s   <- F cos(a) sin(w t)

with ``k_b = K / r``, ``k_a = K / (1 - r)``, ``m_2 = M_b / (2 r)`` and
``r = 34/35``.  The three numbers are fixed by three facts, not fitted:

* the springs in series give ``1 / K``: the static bend is exactly the
  cantilever's (Notomista et al. 2019, arXiv 1902.10830, equation "vertdisp");
* with a massless body the chain is the brush alone, ``sqrt(k_b / m_2) =
  sqrt(6 E I / (M_b l^3))``, the brush's own mode ``sqrt(k_th / I_th)`` with
  ``k_th = 3 E I / l`` and ``I_th = M_b l^2 / 2``;
* with a heavy body the brush adds ``m_2 r^2 = (17/35) M_b`` to it, Rayleigh's
  correction for a spring's own mass.

Damping is Rayleigh damping ``C = alpha M + beta K`` with both undamped modes
given the material's damping ratio.  The brush angle is the body's displacement
over the length, ``theta = X_1 / l``.  Every function works on floats, numpy
arrays and CasADi expressions alike.
"""

from __future__ import annotations

from brushdesign.physics.mathns import namespace

#: Share of the series compliance on the tip side of the brush mass (see the module doc).
SPLIT = 34.0 / 35.0
#: Rayleigh's share of a spring's own mass that moves with the mass it carries.
RAYLEIGH_MASS = 17.0 / 35.0


def chain(body_mass, brush_mass, spring):
    """Masses and springs of the chain: ``(m_1, m_2, k_a, k_b)`` [kg, kg, N/m, N/m].

    Parameters
    ----------
    body_mass : float  [kg]   the set's share of the robot mass
    brush_mass : float  [kg]  free-length mass of the set's bristles
    spring : float  [N/m]     ``K = 3 E I / l^3`` of the set
    """
    return body_mass, brush_mass / (2.0 * SPLIT), spring / (1.0 - SPLIT), spring / SPLIT


def modes(body_mass, brush_mass, spring):
    """Undamped modes of the chain, ``(w_1, w_2)`` [rad/s], ``w_1 < w_2``.

    ``m_1 m_2 l^2 - (k_a m_2 + (k_a + k_b) m_1) l + k_a k_b = 0`` for ``l = w^2``;
    the smaller root is written as ``2 c / (b + sqrt(b^2 - 4 a c))`` so it does not
    cancel when the body is much heavier than the brush.

    Examples
    --------
    A heavy body: the first mode is ``sqrt(K / (M + 17/35 M_b))``.

    >>> w1, w2 = modes(1.0, 1e-3, 100.0)
    >>> round(float(w1), 4), round(float((100.0 / (1.0 + 17 / 35 * 1e-3)) ** 0.5), 4)
    (9.9976, 9.9976)
    """
    ns = namespace(body_mass, brush_mass, spring)
    m1, m2, ka, kb = chain(body_mass, brush_mass, spring)
    a = m1 * m2
    b = ka * m2 + (ka + kb) * m1
    c = ka * kb
    root = ns.sqrt(b**2 - 4.0 * a * c)
    return ns.sqrt(2.0 * c / (b + root)), ns.sqrt((b + root) / (2.0 * a))


def body_mode_rayleigh(body_mass, brush_mass, spring):
    """``w_b = sqrt(K / (M_s + (17/35) M_b))`` [rad/s], Rayleigh's estimate of the first mode."""
    ns = namespace(body_mass, brush_mass, spring)
    return ns.sqrt(spring / (body_mass + RAYLEIGH_MASS * brush_mass))


def response(omega, body_mass, brush_mass, spring, damping_ratio):
    """Steady complex amplitude of the body per unit normal force, ``H = X_1 / (F cos a)``.

    Solves ``(K - w^2 M + i w C) x = [f, 0]`` for the chain, written out in real
    and imaginary parts (CasADi has no complex numbers).

    Returns
    -------
    (re, im) : the real and imaginary part of ``H`` [m/N]; ``|H| K -> 1`` as ``w -> 0``.

    Examples
    --------
    >>> re, im = response(1e-6, 1.0, 1e-3, 100.0, 0.02)
    >>> round(float(re) * 100.0, 9), abs(float(im)) < 1e-9
    (1.0, True)
    """
    m1, m2, ka, kb = chain(body_mass, brush_mass, spring)
    w1, w2 = modes(body_mass, brush_mass, spring)
    alpha = 2.0 * damping_ratio * w1 * w2 / (w1 + w2)
    beta = 2.0 * damping_ratio / (w1 + w2)
    w2_ = omega**2
    # dynamic stiffness Z = [[z11, z12], [z12, z22]], each re + i im
    r11, i11 = ka - w2_ * m1, omega * (alpha * m1 + beta * ka)
    r12, i12 = -ka, -omega * beta * ka
    r22, i22 = ka + kb - w2_ * m2, omega * (alpha * m2 + beta * (ka + kb))
    # det = z11 z22 - z12^2
    det_re = r11 * r22 - i11 * i22 - (r12**2 - i12**2)
    det_im = r11 * i22 + i11 * r22 - 2.0 * r12 * i12
    # X_1 = z22 / det
    scale = det_re**2 + det_im**2
    return (r22 * det_re + i22 * det_im) / scale, (i22 * det_re - r22 * det_im) / scale


def gain(omega, body_mass, brush_mass, spring, damping_ratio):
    """Dynamic over static bend, ``|X_1| K / (F cos a)`` [-] (1 as ``w -> 0``)."""
    ns = namespace(omega, body_mass, brush_mass, spring, damping_ratio)
    re, im = response(omega, body_mass, brush_mass, spring, damping_ratio)
    return spring * ns.sqrt(re**2 + im**2)


def tip_forces(force, omega, inclination, body_mass, brush_mass, spring, damping_ratio):
    """Phasors of the floor's force on the tips during the stick phase [N].

    With the tips pinned and the brush mass neglected here, the floor accelerates
    the body: ``T = M_s a_x`` along the floor and ``N = M_s g - F(t) + M_s a_z``
    normal to it, the body moving along ``n = (-sin a, cos a)``.  With
    ``F(t) = F sin(w t)`` and body acceleration ``A = -w^2 X_1``:

    Returns
    -------
    (t_re, t_im, n_re, n_im) : the oscillating parts of ``T`` and ``N``
        (``N(t) = M_s g + Re(N e^{i w t})``).
    """
    ns = namespace(force, omega, inclination, body_mass, brush_mass, spring, damping_ratio)
    re, im = response(omega, body_mass, brush_mass, spring, damping_ratio)
    normal = force * ns.cos(inclination)
    acc_re, acc_im = -(omega**2) * normal * re, -(omega**2) * normal * im
    sin_a, cos_a = ns.sin(inclination), ns.cos(inclination)
    t_re, t_im = -body_mass * sin_a * acc_re, -body_mass * sin_a * acc_im
    n_re, n_im = -force + body_mass * cos_a * acc_re, body_mass * cos_a * acc_im
    return t_re, t_im, n_re, n_im


def slip_ratio(
    force, omega, inclination, body_mass, brush_mass, spring, damping_ratio, friction, gravity
):
    """Largest ``|T(t)| - mu (N(t) - M_s g)`` over the friction hold ``mu M_s g`` [-].

    The tips slip once in a cycle when ``|T| > mu N`` at some instant, i.e. when
    this ratio exceeds 1.  ``max_t |T +- mu N_dyn| = sqrt(|T|^2 + mu^2 |N|^2 +
    2 mu |Re(T conj(N))|)`` for the two phasors.

    Examples
    --------
    Far below the first mode the tips hardly slip (``T ~ F sin a cos a s^2``):

    >>> round(float(slip_ratio(0.01, 1.0, 0.7, 0.03, 1e-4, 100.0, 0.02, 0.6, 9.81)), 4)
    0.034
    """
    ns = namespace(
        force, omega, inclination, body_mass, brush_mass, spring, damping_ratio, friction
    )
    t_re, t_im, n_re, n_im = tip_forces(
        force, omega, inclination, body_mass, brush_mass, spring, damping_ratio
    )
    cross = ns.abs(t_re * n_re + t_im * n_im)
    peak = ns.sqrt(t_re**2 + t_im**2 + friction**2 * (n_re**2 + n_im**2) + 2.0 * friction * cross)
    return peak / (friction * body_mass * gravity)


def contact_ratio(force, omega, inclination, body_mass, brush_mass, spring, damping_ratio, gravity):
    """``|N_dyn| / (M_s g)`` [-]: above 1 the floor's normal force turns negative (tips lift)."""
    ns = namespace(force, omega, inclination, body_mass, brush_mass, spring, damping_ratio)
    _, _, n_re, n_im = tip_forces(
        force, omega, inclination, body_mass, brush_mass, spring, damping_ratio
    )
    return ns.sqrt(n_re**2 + n_im**2) / (body_mass * gravity)


def resonance_band(damping_ratio, fraction=0.9):
    """Half-width of the band ``|w / w_b - 1|`` where the amplification is >= ``fraction`` of
    its peak, for a damped oscillator of damping ratio ``zeta`` [-].

    ``A(s) = 1 / sqrt((1 - s^2)^2 + (2 zeta s)^2)`` peaks at ``s^2 = 1 - 2 zeta^2``;
    ``A >= f A_peak`` for ``s^2 = 1 - 2 zeta^2 +- 2 zeta sqrt(1 - zeta^2) sqrt(1/f^2 - 1)``.
    The narrower side is returned, so the whole band ``1 +- tolerance`` qualifies.

    Examples
    --------
    >>> round(float(resonance_band(0.02)), 5)
    0.00924
    """
    ns = namespace(damping_ratio, fraction)
    zeta = damping_ratio
    width = 2.0 * zeta * ns.sqrt(1.0 - zeta**2) * ns.sqrt(1.0 / fraction**2 - 1.0)
    upper = ns.sqrt(1.0 - 2.0 * zeta**2 + width) - 1.0
    lower = 1.0 - ns.sqrt(ns.maximum(1.0 - 2.0 * zeta**2 - width, 0.0))
    return ns.minimum(upper, lower)
