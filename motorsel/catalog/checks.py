"""Consistency checks of one motor's datasheet values (stored and reported; failures flag the motor).

Each check compares a printed value with what other printed values imply for an ideal linear DC motor:

``time_constant``  the paper's ``T_m = I_m * N_m_inf / Q_mo`` against the datasheet's mechanical time constant
``power``          ``Q_mo * N_m_inf`` against ``V**2 / R``
``back_emf``       ``k_t * N_m_inf`` against ``V``

``ratio = value / expected``.  A check passes when ``1/(1+tol) <= ratio <= 1+tol``.  The tolerances come from
the measured distributions over the bundled catalogues (``catalogs/README.md`` gives the percentiles).  A check
whose inputs are missing, or whose inputs are themselves derived from the compared quantity, is "not checked"
(``passed=None``), never passed.  The checks never raise or overflow, whatever the floats: products are
formed with ``*`` (which gives ``inf``, not an OverflowError like ``**``) and a non-finite result is "not
checked".  The importer's physical ranges (:data:`motorsel.catalog.fields.RANGES`) keep every accepted value
far from that.
"""

from __future__ import annotations

import math

from motorsel.catalog.records import CheckResult, FieldValue

#: relative tolerance of each check (see catalogs/README.md for the justification)
TOLERANCES: dict[str, float] = {"time_constant": 0.20, "power": 0.20, "back_emf": 0.20}
CHECK_NAMES = tuple(TOLERANCES)


def _value(fields: dict[str, FieldValue], name: str) -> tuple[float | None, bool]:
    fv = fields.get(name)
    if fv is None or not isinstance(fv.value, float):
        return None, False
    return fv.value, fv.derived


def _result(name: str, value: float | None, expected: float | None, what: str) -> CheckResult:
    if value is None or expected is None or not (expected > 0 and value > 0):
        return CheckResult(name, value, expected, None, None, f"not checked: {what}")
    ratio = value / expected
    if not (math.isfinite(value) and math.isfinite(expected) and math.isfinite(ratio) and ratio > 0):
        # only values outside the import ranges (fields.RANGES) get here, e.g. from a database written before them
        return CheckResult(name, None, None, None, None, f"not checked: {what} is out of the range of floats")
    tol = TOLERANCES[name]
    passed = 1.0 / (1.0 + tol) <= ratio <= 1.0 + tol
    pct = (ratio - 1.0) * 100.0
    verdict = "ok" if passed else "FAILED"
    return CheckResult(name, value, expected, ratio, passed, f"{verdict}: {what} ratio {ratio:.4g} ({pct:+.1f} %, "
                       f"tolerance {tol * 100:.0f} %)")  # fmt: skip


def run_checks(fields: dict[str, FieldValue]) -> list[CheckResult]:
    """Run every consistency check on one motor's SI fields.

    Parameters
    ----------
    fields : dict of str to FieldValue
        Canonical motor fields (SI), derived values included.

    Returns
    -------
    list of CheckResult
        One result per check, in :data:`CHECK_NAMES` order.
    """
    inertia, _ = _value(fields, "rotor_inertia")  # kg m^2
    speed, speed_derived = _value(fields, "no_load_speed")  # rad/s
    torque, torque_derived = _value(fields, "stall_torque")  # N m
    t_m, _ = _value(fields, "mechanical_time_constant")  # s
    voltage, _ = _value(fields, "nominal_voltage")  # V
    resistance, _ = _value(fields, "terminal_resistance")  # ohm
    k_t, _ = _value(fields, "torque_constant")  # N m / A
    return check_values(inertia, speed, speed_derived, torque, torque_derived, t_m, voltage, resistance, k_t)


def check_values(
    inertia: float | None,
    speed: float | None,
    speed_derived: bool,
    torque: float | None,
    torque_derived: bool,
    t_m: float | None,
    voltage: float | None,
    resistance: float | None,
    k_t: float | None,
) -> list[CheckResult]:
    """:func:`run_checks` of the values themselves (None = not given; ``*_derived``: motorsel derived the value)."""
    out = []
    # 1. T_m = I_m N / Q_mo
    if torque_derived:
        out.append(CheckResult("time_constant", t_m, None, None, None, "not checked: stall torque is derived"))
    else:
        expected = inertia * speed / torque if None not in (inertia, speed, torque) and torque else None
        out.append(_result("time_constant", t_m, expected, "datasheet T_m / (I_m*N_m_inf/Q_mo)"))
    # 2. Q_mo N against V^2/R
    if torque_derived or speed_derived:
        out.append(CheckResult("power", None, None, None, None,
                               "not checked: stall torque or no-load speed is derived from V, R, k_t"))  # fmt: skip
    else:
        value = torque * speed if None not in (torque, speed) else None
        expected = voltage * voltage / resistance if None not in (voltage, resistance) and resistance else None
        out.append(_result("power", value, expected, "Q_mo*N_m_inf / (V^2/R)"))
    # 3. k_t N against V
    if speed_derived:
        out.append(CheckResult("back_emf", None, voltage, None, None, "not checked: no-load speed is derived"))
    else:
        value = k_t * speed if None not in (k_t, speed) else None
        out.append(_result("back_emf", value, voltage, "k_t*N_m_inf / V"))
    for result in out:  # (v - v is 0.0 exactly for a finite v: NaN for NaN and the infinities)
        if result.value is not None and result.value - result.value != 0.0:
            result.value = None
        if result.expected is not None and result.expected - result.expected != 0.0:
            result.expected = None
        if result.ratio is not None and result.ratio - result.ratio != 0.0:
            result.ratio = None
    return out


_TOLERANCE_TEXT = {name: f"{tol * 100:.0f}" for name, tol in TOLERANCES.items()}
_WHAT = {"time_constant": "datasheet T_m / (I_m*N_m_inf/Q_mo)", "power": "Q_mo*N_m_inf / (V^2/R)",
         "back_emf": "k_t*N_m_inf / V"}  # fmt: skip


def _plain_json(name: str, value: float, expected: float) -> tuple[str, bool] | None:
    """One check's stored JSON and whether it passed, when :func:`_result` makes it with every number finite."""
    if not (expected > 0 and value > 0):
        return None
    ratio = value / expected
    if not (math.isfinite(value) and math.isfinite(expected) and math.isfinite(ratio) and ratio > 0):
        return None
    tol = TOLERANCES[name]
    passed = 1.0 / (1.0 + tol) <= ratio <= 1.0 + tol
    pct = (ratio - 1.0) * 100.0
    return (
        f'{{"name":"{name}","value":{value!r},"expected":{expected!r},"ratio":{ratio!r},"passed":'
        f'{"true" if passed else "false"},"message":"{"ok" if passed else "FAILED"}: {_WHAT[name]} ratio '
        f'{ratio:.4g} ({pct:+.1f} %, tolerance {_TOLERANCE_TEXT[name]} %)"}}'
    ), passed


def plain_checks_json(
    inertia: float | None,
    speed: float | None,
    torque: float | None,
    t_m: float | None,
    voltage: float | None,
    resistance: float | None,
    k_t: float | None,
) -> tuple[str, bool] | None:
    """The stored JSON of :func:`check_values` (nothing derived) and whether a check failed, written directly when
    all three checks are made with finite numbers (the common case), else None (``tests/test_import_fast.py``
    compares it with ``checks_json(check_values(...))`` of :mod:`motorsel.catalog.store_rows`)."""
    if None in (inertia, speed, torque, t_m, voltage, resistance, k_t) or not torque or not resistance:
        return None
    assert inertia is not None and speed is not None and torque is not None and t_m is not None
    assert voltage is not None and resistance is not None and k_t is not None
    one = _plain_json("time_constant", t_m, inertia * speed / torque)
    two = _plain_json("power", torque * speed, voltage * voltage / resistance)
    three = _plain_json("back_emf", k_t * speed, voltage)
    if one is None or two is None or three is None:
        return None
    return f"[{one[0]},{two[0]},{three[0]}]", not (one[1] and two[1] and three[1])
