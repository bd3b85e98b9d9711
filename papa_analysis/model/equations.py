"""Equations (1)-(6) of the PAPA model as small, pure, vectorised functions.

Every function works elementwise on numpy arrays (broadcasting) and on plain floats, and is
written so that :mod:`numba` compiles it unchanged (``register_jitable``: a plain Python
function when called from Python, inlined when called from compiled code), so the
simulator's per-frame loop calls these very functions. Called from Python, each checks that
its arguments are numbers (:func:`papa_analysis.inputs.check_numbers`) and raises
:class:`~papa_analysis.errors.InputError` naming the one that is not; compiled, the check
is compiled away (:func:`papa_analysis.jit.python_only`), so the hot path pays nothing.
The parameter dataclasses of :mod:`papa_analysis.model.params` validate the gains.

Sign conventions (design notes, section 5): a decision variable ``x > 0`` means *act*
(pick up, pass). The decision rate ``x' = -alpha + x - x^3`` is the negative gradient of
the potential ``V(x) = alpha x - x^2/2 + x^4/4``, so a positive drive ``alpha`` favours
``x < 0`` (do not act).

References
----------
Lamb, M., et al. (2017). To pass or not to pass: Modeling the movement and affordance
dynamics of a pick and place task. Frontiers in Psychology 8, 1061.
Fajen, B. R., & Warren, W. H. (2003). Behavioral dynamics of steering, obstacle avoidance,
and route selection. J. Exp. Psychol. Hum. Percept. Perform. 29, 343-362.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable
from numpy.typing import ArrayLike

from papa_analysis.inputs import check_numbers
from papa_analysis.jit import python_only

#: The equations' argument check: runs when called from Python, vanishes when compiled.
check_argument = python_only(check_numbers)


@register_jitable
def wrap_angle(angle: ArrayLike) -> ArrayLike:
    """Wrap an angle to ``[-pi, pi)``.

    Parameters
    ----------
    angle : float or array
        Angle(s) in radians.

    Returns
    -------
    float or array
        The equivalent angle(s) in ``[-pi, pi)``.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> round(float(wrap_angle(3 * np.pi / 2)), 6)
    -1.570796
    """
    angle = check_argument(angle, "wrap_angle: angle")
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


@register_jitable
def heading_acceleration(
    phi: ArrayLike,
    dphi: ArrayLike,
    theta_g: ArrayLike,
    d_g: ArrayLike,
    b_g: float,
    k_g: float,
    c1: float,
    c2: float,
) -> ArrayLike:
    """Equation (1): angular acceleration of the hand's heading.

    ``phi'' = -b_g phi' - k_g wrap(phi - theta_g) (exp(-c1 d_g) + c2)``; the heading error is
    wrapped so the hand always turns the short way.

    Parameters
    ----------
    phi, dphi : float or array
        Heading (rad) and its rate (rad/s).
    theta_g : float or array
        Bearing of the goal from the hand (rad).
    d_g : float or array
        Distance to the goal (m).
    b_g, k_g, c1, c2 : float
        Damping (1/s), stiffness (1/s^2), distance decay (1/m) and offset of equation (1).

    Returns
    -------
    float or array
        ``phi''`` in rad/s^2.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> round(float(heading_acceleration(0.5, 0.0, 0.0, 0.0, 3.25, 7.5, 0.4, 0.4)), 6)
    -5.25
    """
    phi = check_argument(phi, "heading_acceleration: phi")
    dphi = check_argument(dphi, "heading_acceleration: dphi")
    theta_g = check_argument(theta_g, "heading_acceleration: theta_g")
    d_g = check_argument(d_g, "heading_acceleration: d_g")
    b_g = check_argument(b_g, "heading_acceleration: b_g")
    k_g = check_argument(k_g, "heading_acceleration: k_g")
    c1 = check_argument(c1, "heading_acceleration: c1")
    c2 = check_argument(c2, "heading_acceleration: c2")
    return -b_g * dphi - k_g * wrap_angle(phi - theta_g) * (np.exp(-c1 * d_g) + c2)


@register_jitable
def speed_acceleration(
    v: ArrayLike, dv: ArrayLike, d_g: ArrayLike, v_max: float, b_v: float, k_v: float
) -> ArrayLike:
    """Equation (2): rate of change of the hand's acceleration along its heading.

    ``v'' = -b_v v' - k_v (v - V_max (1 - exp(-d_g)))`` with ``d_g`` in metres.

    Parameters
    ----------
    v, dv : float or array
        Speed (m/s) and its rate (m/s^2).
    d_g : float or array
        Distance to the goal (m).
    v_max : float
        ``V_max`` (m/s).
    b_v, k_v : float
        Damping (1/s) and stiffness (1/s^2).

    Returns
    -------
    float or array
        ``v''`` in m/s^3.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> round(float(speed_acceleration(0.0, 0.0, 1.0, 3.0, 10.0, 40.0)), 6)
    75.854467
    """
    v = check_argument(v, "speed_acceleration: v")
    dv = check_argument(dv, "speed_acceleration: dv")
    d_g = check_argument(d_g, "speed_acceleration: d_g")
    v_max = check_argument(v_max, "speed_acceleration: v_max")
    b_v = check_argument(b_v, "speed_acceleration: b_v")
    k_v = check_argument(k_v, "speed_acceleration: k_v")
    return -b_v * dv - k_v * (v - v_max * (1.0 - np.exp(-d_g)))


@register_jitable
def decision_rate(x: ArrayLike, alpha: ArrayLike) -> ArrayLike:
    """Equations (3) and (5): ``x' = -alpha + x - x^3``.

    Parameters
    ----------
    x : float or array
        Decision state (``x > 0``: act).
    alpha : float or array
        Drive, from :func:`pass_drive` or :func:`pickup_drive`.

    Returns
    -------
    float or array
        ``x'``.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> decision_rate(0.5, 0.1)
    0.275
    """
    x = check_argument(x, "decision_rate: x")
    alpha = check_argument(alpha, "decision_rate: alpha")
    return -alpha + x - x * x * x


@register_jitable
def pass_drive(
    d_gs: ArrayLike, reach: ArrayLike, sigma_s: ArrayLike, delta_s: ArrayLike
) -> ArrayLike:
    """Equation (4): the pass drive ``alpha_s = (sigma_s - d_gs / R_s) delta_s``.

    A target far from the holder's rest position (relative to its reach) makes ``alpha_s``
    negative, so ``x_pass`` settles positive: pass.

    Parameters
    ----------
    d_gs : float or array
        Distance from the holder's rest position to the target (m).
    reach : float or array
        The holder's reach ``R_s`` (m).
    sigma_s, delta_s : float or array
        Threshold and gain of equation (4).

    Returns
    -------
    float or array
        ``alpha_s``.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> round(float(pass_drive(0.9, 0.6, 1.4, 4.0)), 6)
    -0.4
    """
    d_gs = check_argument(d_gs, "pass_drive: d_gs")
    reach = check_argument(reach, "pass_drive: reach")
    sigma_s = check_argument(sigma_s, "pass_drive: sigma_s")
    delta_s = check_argument(delta_s, "pass_drive: delta_s")
    return (sigma_s - d_gs / reach) * delta_s


@register_jitable
def pickup_drive(
    d_i: ArrayLike,
    reach_i: ArrayLike,
    delta_i: ArrayLike,
    d_c: ArrayLike,
    reach_c: ArrayLike,
    delta_c: ArrayLike,
    sigma: float,
) -> ArrayLike:
    """Equation (6): the pick-up drive of actor ``i`` against its coactor ``c``.

    ``alpha_p,i = sigma ((d_i / R_i) delta_i - (d_c / R_c) delta_c)``: positive when ``i`` is
    farther from the disc in reach-normalised, height-scaled terms, so ``x_pickup`` settles
    negative (do not pick up).

    Parameters
    ----------
    d_i, d_c : float or array
        Hand-to-disc distance of the actor and of its coactor (m).
    reach_i, reach_c : float or array
        Their reaches (m).
    delta_i, delta_c : float or array
        Their height scalings.
    sigma : float
        Task-space scaling (2.8 in the paper).

    Returns
    -------
    float or array
        ``alpha_p,i``.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a number or an array of
        numbers.

    Examples
    --------
    >>> round(float(pickup_drive(0.3, 0.6, 1.0, 0.6, 0.6, 1.0, 2.8)), 6)
    -1.4
    """
    d_i = check_argument(d_i, "pickup_drive: d_i")
    reach_i = check_argument(reach_i, "pickup_drive: reach_i")
    delta_i = check_argument(delta_i, "pickup_drive: delta_i")
    d_c = check_argument(d_c, "pickup_drive: d_c")
    reach_c = check_argument(reach_c, "pickup_drive: reach_c")
    delta_c = check_argument(delta_c, "pickup_drive: delta_c")
    sigma = check_argument(sigma, "pickup_drive: sigma")
    return sigma * ((d_i / reach_i) * delta_i - (d_c / reach_c) * delta_c)
