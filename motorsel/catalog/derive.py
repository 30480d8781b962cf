"""Values the datasheet implies but does not print, each marked derived with the formula used.

Only relations of the ideal linear DC motor that the printed values determine are used; nothing is filled
that the data does not imply.  A printed value is never overwritten.

- stall torque ``Q_mo = k_t * V / R`` (torque constant, nominal voltage, terminal resistance; the MGDB files)
- stall current ``I_stall = V / R``
- no-load speed ``N_m_inf = k_n * V`` from a printed speed constant (when the speed itself is missing)
"""

from __future__ import annotations

from motorsel.catalog.records import FieldValue


def _given(fields: dict[str, FieldValue], name: str) -> float | None:
    fv = fields.get(name)
    if fv is None or not isinstance(fv.value, float):
        return None
    return fv.value


def _missing(fields: dict[str, FieldValue], name: str) -> bool:
    fv = fields.get(name)
    return fv is None or fv.value is None


def derive(table: str, fields: dict[str, FieldValue], aux: dict[str, float]) -> list[str]:
    """Add the derived values of one row to ``fields`` (in place).

    Parameters
    ----------
    table : {"motor", "gearhead"}
        Which table the row belongs to.
    fields : dict of str to FieldValue
        The row's printed fields, SI.  Derived values are added with ``derived=True`` and a ``note``.
    aux : dict of str to float
        Auxiliary printed quantities, SI (``speed_constant`` [rad/s/V]).

    Returns
    -------
    list of str
        The names of the fields derived.
    """
    if table != "motor":
        return []
    done: list[str] = []
    voltage = _given(fields, "nominal_voltage")
    resistance = _given(fields, "terminal_resistance")
    k_t = _given(fields, "torque_constant")
    if _missing(fields, "stall_torque") and None not in (voltage, resistance, k_t):
        assert voltage is not None and resistance is not None and k_t is not None
        fields["stall_torque"] = FieldValue(
            k_t * voltage / resistance, "", "", "", derived=True, note="k_t*V/R (torque constant, nominal voltage, R)"
        )
        done.append("stall_torque")
    if _missing(fields, "stall_current") and voltage is not None and resistance is not None:
        fields["stall_current"] = FieldValue(
            voltage / resistance, "", "", "", derived=True, note="V/R (nominal voltage, terminal resistance)"
        )
        done.append("stall_current")
    k_n = aux.get("speed_constant")
    if _missing(fields, "no_load_speed") and k_n is not None and voltage is not None:
        fields["no_load_speed"] = FieldValue(
            k_n * voltage, "", "", "", derived=True, note="k_n*V (speed constant, nominal voltage)"
        )
        done.append("no_load_speed")
    return done
