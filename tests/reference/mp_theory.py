"""The paper's closed forms in mpmath, written from the equations of Meier & Raider (1976) directly.

Nothing here imports ``motorsel``.  Every function takes Python floats (converted exactly to ``mpf``)
and returns an ``mpf`` correct to at least :data:`DPS` significant digits: the working precision is
raised by the number of digits that the naive formula loses to cancellation (``ln cosh x`` for tiny
``x`` loses ``-2 log10 x`` digits, ``ln((e^{2G} + 1) / 2)`` loses ``-log10 G``), so no stable rewriting
of the formulas (which is what the code does) is needed here: the reference is the textbook formula.

Where the paper gives two routes to the same quantity, the reference takes the one the code does *not*
take (noted per function), so that an algebra slip in either would show up.
"""

from __future__ import annotations

from collections.abc import Callable

import mpmath as mp

DPS = 40
"""Target number of correct significant digits of every reference value."""


def _extra_digits(*xs: float | mp.mpf) -> int:
    """Digits lost to cancellation for arguments as small as ``min |x|`` (twice its decimal exponent)."""
    lost = 0
    for x in xs:
        ax = abs(mp.mpf(x))
        if ax == 0:
            raise ValueError("reference evaluated at 0: use the limit instead")
        if ax < 1:
            lost = max(lost, int(-2 * mp.log10(ax)) + 1)
    return lost + 10


def _wd(dps: int) -> mp.workdps:
    """A working precision of ``dps`` digits, never below the caller's (nested calls only ever add digits)."""
    return mp.workdps(max(int(dps), mp.mp.dps))


def mpf(x: float | mp.mpf) -> mp.mpf:
    """Exact conversion of a float (every float is a dyadic rational, so this is exact)."""
    return mp.mpf(x)


# ------------------------------------------------------------------------------------------------
# elementary functions (the code's numerics module)
# ------------------------------------------------------------------------------------------------


def ln_cosh(x: float | mp.mpf) -> mp.mpf:
    """``log(cosh(x))`` by the definition, at enough precision that nothing cancels."""
    with _wd(DPS + _extra_digits(x)):
        return +mp.log(mp.cosh(mpf(x)))


def ln_cosh_over_sq(x: float) -> mp.mpf:
    with _wd(DPS + _extra_digits(x)):
        x = mpf(x)
        return +(mp.log(mp.cosh(x)) / x**2)


def one_minus_tanh(x: float) -> mp.mpf:
    with _wd(DPS + 10 + int(2 * abs(x) / 2.3)):  # 1 - tanh x ~ 2 e^{-2x}: digits lost ~ 2x / ln 10
        return +(1 - mp.tanh(mpf(x)))


def sech_sq(x: float) -> mp.mpf:
    with _wd(DPS + 10):
        return +(mp.sech(mpf(x)) ** 2)


def tanh_over_x(x: float) -> mp.mpf:
    with _wd(DPS + 10):
        x = mpf(x)
        return +(mp.tanh(x) / x)


def expm1_over_x(x: float) -> mp.mpf:
    with _wd(DPS + _extra_digits(x)):
        x = mpf(x)
        return +((mp.exp(x) - 1) / x)


def expm1_minus_x_over_sq(x: float) -> mp.mpf:
    with _wd(DPS + 2 * _extra_digits(x)):
        x = mpf(x)
        return +((mp.exp(x) - 1 - x) / x**2)


def arccosh_exp(x: float) -> mp.mpf:
    with _wd(DPS + _extra_digits(x)):
        return +mp.acosh(mp.exp(mpf(x)))


def f_ratio(x: float) -> mp.mpf:
    """``Gamma tanh Gamma / ln cosh Gamma``."""
    with _wd(DPS + _extra_digits(x)):
        x = mpf(x)
        return +(x * mp.tanh(x) / mp.log(mp.cosh(x)))


def f_ratio_minus_one(x: float) -> mp.mpf:
    with _wd(DPS + _extra_digits(x) + 10):
        x = mpf(x)
        return +(x * mp.tanh(x) / mp.log(mp.cosh(x)) - 1)


def f_ratio_derivative(x: float) -> mp.mpf:
    """``d/dx (x tanh x / ln cosh x)`` by mpmath's numerical differentiation of the definition."""
    with _wd(DPS + 2 * _extra_digits(x) + 20):
        return +mp.diff(lambda t: t * mp.tanh(t) / mp.log(mp.cosh(t)), mpf(x))


# ------------------------------------------------------------------------------------------------
# the normalised move (Eqs. 12-27)
# ------------------------------------------------------------------------------------------------


def reversal_time(gam: float) -> mp.mpf:
    """Eq. 21, first form: ``alpha_r = ln((e^{2 Gamma} + 1) / 2) / (2 Gamma)`` (the code uses the second)."""
    with _wd(DPS + _extra_digits(gam)):
        g = mpf(gam)
        return +(mp.log((mp.exp(2 * g) + 1) / 2) / (2 * g))


def delta_over_gamma(gam: float) -> mp.mpf:
    """Eq. 25, first form: ``Delta / Gamma = 1 / (2 alpha_r - 1)``."""
    with _wd(DPS + 2 * _extra_digits(gam)):
        return +(1 / (2 * reversal_time(gam) - 1))


def delta(gam: float) -> mp.mpf:
    """``Delta = Gamma / (2 alpha_r - 1)`` (Eqs. 24/25; the code uses Eq. 26)."""
    with _wd(DPS + 2 * _extra_digits(gam)):
        return +(mpf(gam) * delta_over_gamma(gam))


def reversal_velocity(gam: float) -> mp.mpf:
    """Eq. 13 with Eq. 21 and 25: ``nu_r' = (Delta/Gamma)(1 - e^{-2 Gamma alpha_r})`` (the code uses Eq. 27)."""
    with _wd(DPS + 2 * _extra_digits(gam)):
        g = mpf(gam)
        return +(delta_over_gamma(gam) * (1 - mp.exp(-2 * g * reversal_time(gam))))


def velocity(alpha: float, gam: float) -> mp.mpf:
    """Normalised velocity, Eq. 12 before reversal, Eq. 17 (with ``nu_r'`` from Eq. 13) after it."""
    with _wd(2 * DPS + 2 * _extra_digits(gam)):
        g, a = mpf(gam), mpf(alpha)
        dg = delta_over_gamma(gam)
        ar = reversal_time(gam)
        if a <= ar:
            return +(dg * (1 - mp.exp(-2 * g * a)))
        vr = dg * (1 - mp.exp(-2 * g * ar))
        return +((vr + dg) * mp.exp(-2 * g * (a - ar)) - dg)


def position(alpha: float, gam: float) -> mp.mpf:
    """Normalised position, Eq. 14 before reversal, ``nu_r`` (Eq. 15) plus Eq. 19 after it."""
    with _wd(2 * DPS + 3 * _extra_digits(gam)):
        g, a = mpf(gam), mpf(alpha)
        dg = delta_over_gamma(gam)
        ar = reversal_time(gam)
        if a <= ar:
            return +(dg * (a - (1 - mp.exp(-2 * g * a)) / (2 * g)))
        vr = dg * (1 - mp.exp(-2 * g * ar))
        nr = dg * ar - vr / (2 * g)
        return +(nr + (vr + dg) * (1 - mp.exp(-2 * g * (a - ar))) / (2 * g) - dg * (a - ar))


# ------------------------------------------------------------------------------------------------
# normalised powers (Eqs. 32, 36, 39, 42, 46)
# ------------------------------------------------------------------------------------------------


def _gamma_ome(eta: float, tau_s: float, one_minus_eta: float | None) -> tuple[mp.mpf, mp.mpf]:
    e = mpf(eta)
    g = e * mpf(tau_s) / 2  # exact at any precision: a product of two floats and 1/2
    ome = 1 - e if one_minus_eta is None else mpf(one_minus_eta)
    return g, ome


def psi_m(eta: float, tau_s: float, one_minus_eta: float | None = None) -> mp.mpf:
    """Eq. 32: ``psi_m = Delta^2 / (16 (1 - eta) Gamma)`` with ``Delta`` from Eq. 24/25 (the code uses Eq. 36)."""
    with _wd(2 * DPS + 2 * _extra_digits(mpf(eta) * mpf(tau_s) / 2)):
        g, ome = _gamma_ome(eta, tau_s, one_minus_eta)
        d = g / (mp.log((mp.exp(2 * g) + 1) / 2) / g - 1)  # Gamma / (2 alpha_r - 1), Eq. 21 first form
        return +(d**2 / (16 * ome * g))


def psi_io(eta: float, tau_s: float, one_minus_eta: float | None = None) -> mp.mpf:
    """Eq. 39 as printed: ``Gamma^3 / (4 (1 - eta) ln^2 cosh Gamma)``."""
    with _wd(DPS + _extra_digits(mpf(eta) * mpf(tau_s) / 2)):
        g, ome = _gamma_ome(eta, tau_s, one_minus_eta)
        return +(g**3 / (4 * ome * mp.log(mp.cosh(g)) ** 2))


def psi_ir(eta: float, tau_s: float, one_minus_eta: float | None = None) -> mp.mpf:
    """Eq. 42 as printed: ``Gamma^3 (1 + tanh Gamma) / (4 (1 - eta) ln^2 cosh Gamma)``."""
    with _wd(DPS + _extra_digits(mpf(eta) * mpf(tau_s) / 2)):
        g, ome = _gamma_ome(eta, tau_s, one_minus_eta)
        return +(g**3 * (1 + mp.tanh(g)) / (4 * ome * mp.log(mp.cosh(g)) ** 2))


def psi_iav(eta: float, tau_s: float, one_minus_eta: float | None = None) -> mp.mpf:
    """Eq. 45: ``(4 psi_m / Gamma)(1 - e^{-2 Gamma alpha_r})`` with ``alpha_r`` from Eq. 21 (the code uses Eq. 46)."""
    with _wd(2 * DPS + 2 * _extra_digits(mpf(eta) * mpf(tau_s) / 2)):
        g, _ = _gamma_ome(eta, tau_s, one_minus_eta)
        return +(4 * psi_m(eta, tau_s, one_minus_eta) / g * (1 - mp.exp(-2 * g * reversal_time(g))))


PSI = {"rated": psi_io, "peak": psi_ir, "average": psi_iav}


# ------------------------------------------------------------------------------------------------
# moves in general (Eqs. 51, 52)
# ------------------------------------------------------------------------------------------------


def distance_in_time(move_time: float, eta: float, time_constant: float, load_no_load_speed: float) -> mp.mpf:
    """Eq. 51: ``N_ls = N_l_inf (2 T_m / eta) ln cosh(eta T_s / (2 T_m))``."""
    with _wd(DPS + _extra_digits(eta * move_time / time_constant / 2)):
        e, tm = mpf(eta), mpf(time_constant)
        return +(mpf(load_no_load_speed) * 2 * tm / e * mp.log(mp.cosh(e * mpf(move_time) / (2 * tm))))


def time_for_distance(distance: float, eta: float, time_constant: float, load_no_load_speed: float) -> mp.mpf:
    """Eq. 52: ``T_s = (2 T_m / eta) arccosh exp(eta N_ls / (2 T_m N_l_inf))``."""
    with _wd(DPS + _extra_digits(eta * distance / time_constant / load_no_load_speed)):
        e, tm = mpf(eta), mpf(time_constant)
        return +(2 * tm / e * mp.acosh(mp.exp(e * mpf(distance) / (2 * tm * mpf(load_no_load_speed)))))


# ------------------------------------------------------------------------------------------------
# the optimum, by minimising psi itself
# ------------------------------------------------------------------------------------------------


def optimum_eta(tau_s: float, objective: str, dps: int = 30) -> mp.mpf:
    """``eta`` minimising ``psi_objective(eta, tau_s)``, found from the psi function alone.

    A coarse scan of ``ln psi`` on a grid uniform in ``logit(eta)`` brackets the minimum; the root of
    ``d ln psi / d eta`` (mpmath's numerical derivative of the *psi formula*, not any closed-form
    optimality condition) is then found in that bracket by mpmath's Anderson-Bjorck method.
    """
    fn = {"rated": _ln_psi_io, "peak": _ln_psi_ir, "average": _ln_psi_iav}[objective]
    tau = mp.mpf(tau_s)
    with _wd(dps):
        # scan in x = ln(eta / (1 - eta))
        xs = [mp.mpf(-40) + k * mp.mpf(0.5) for k in range(161)]  # eta from 4e-18 to 1 - 1e-17
        vals = [fn(_eta_of(x), tau) for x in xs]
        k = min(range(len(vals)), key=vals.__getitem__)
        if k in (0, len(xs) - 1):
            raise RuntimeError(f"minimum of {objective} at tau_s={tau_s} not bracketed")

        def dfdx(x: mp.mpf) -> mp.mpf:
            return mp.diff(lambda y: fn(_eta_of(y), tau), x)

        x = mp.findroot(dfdx, (xs[k - 1], xs[k + 1]), solver="anderson", tol=mp.mpf(10) ** (-2 * dps + 8))
        return _eta_of(x)


def _eta_of(x: mp.mpf) -> mp.mpf:
    return 1 / (1 + mp.exp(-x))


def _ln_psi_io(eta: mp.mpf, tau: mp.mpf) -> mp.mpf:
    g = eta * tau / 2
    with _wd(mp.mp.dps + _extra_digits(g)):
        return 3 * mp.log(g) - mp.log(4 * (1 - eta)) - 2 * mp.log(mp.log(mp.cosh(g)))


def _ln_psi_ir(eta: mp.mpf, tau: mp.mpf) -> mp.mpf:
    g = eta * tau / 2
    with _wd(mp.mp.dps + _extra_digits(g)):
        return _ln_psi_io(eta, tau) + mp.log(1 + mp.tanh(g))


def _ln_psi_iav(eta: mp.mpf, tau: mp.mpf) -> mp.mpf:
    g = eta * tau / 2
    with _wd(mp.mp.dps + _extra_digits(g)):
        return _ln_psi_io(eta, tau) + mp.log(mp.tanh(g) / g)


def minimise_over_gamma(fn: Callable[[mp.mpf], mp.mpf], lo: float, hi: float, dps: int = 40) -> mp.mpf:
    """Root of ``d fn / d Gamma`` in ``[lo, hi]`` (a bracket of a smooth minimum), by mpmath."""
    with _wd(dps):
        return mp.findroot(lambda x: mp.diff(fn, x), (mp.mpf(lo), mp.mpf(hi)), solver="anderson")


def asymptotic_psi(gam: mp.mpf) -> dict[str, mp.mpf]:
    """``tau_s -> inf`` at fixed ``Gamma`` (``eta -> 0``): the psi's of Eqs. 39, 42, 46 with ``1 - eta = 1``."""
    pio = gam**3 / (4 * mp.log(mp.cosh(gam)) ** 2)
    return {"psi_io": pio, "psi_ir": pio * (1 + mp.tanh(gam)), "psi_iav": pio * mp.tanh(gam) / gam}


def rel(a: float | mp.mpf, b: mp.mpf) -> float:
    """Relative difference ``|a - b| / |b|`` as a float (``b`` is the reference)."""
    return float(abs(mp.mpf(float(a)) - b) / abs(b))


def g_condition(objective: str, gam: float) -> mp.mpf:
    """``-Gamma d ln A / d Gamma`` where ``psi = A(Gamma) / (1 - eta)``: at the optimum ``eta / (1 - eta)`` equals it.

    (``d ln psi / d eta = (Gamma / eta) (ln A)' + 1 / (1 - eta) = 0``.)  ``A`` is the psi formula with
    ``1 - eta = 1``; the derivative is mpmath's numerical one, so this shares nothing with the code's
    hand-derived ``g``.
    """
    with _wd(DPS + 2 * _extra_digits(gam) + 20):
        key = {"rated": "psi_io", "peak": "psi_ir", "average": "psi_iav"}[objective]

        def ln_a(x: mp.mpf) -> mp.mpf:
            with _wd(mp.mp.dps + _extra_digits(x)):
                return mp.log(asymptotic_psi(x)[key])

        g = mpf(gam)
        return +(-g * mp.diff(ln_a, g))


def g_condition_derivative(objective: str, gam: float) -> mp.mpf:
    """``d/dGamma`` of :func:`g_condition` (mpmath differentiation at enough digits for ``O(Gamma^3)`` values)."""
    with _wd(2 * DPS + 4 * _extra_digits(gam)):
        return +mp.diff(lambda y: g_condition(objective, y), mpf(gam))
