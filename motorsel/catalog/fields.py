"""Canonical catalogue fields: motorsel's names, their physical dimension and SI unit.

This is the contract between the importer (vendor columns -> canonical fields), the database (one column
per field, SI), the exporter (``field [unit]`` headers) and the engine.  Every value stored is SI; the
``si_unit`` here is the unit the motorsel CSV format writes in its headers.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Field:
    """One canonical field."""

    name: str
    dimension: str  # a key of motorsel.units.DIMENSIONS, "dimensionless" or "text"
    si_unit: str  # pint-parsable SI unit, "" for dimensionless and text fields
    description: str
    required: bool = False


def _f(name: str, dimension: str, si_unit: str, description: str, required: bool = False) -> Field:
    return Field(name, dimension, si_unit, description, required)


MOTOR_FIELDS: tuple[Field, ...] = (
    _f("vendor", "text", "", "manufacturer", True),
    _f("part_number", "text", "", "vendor's part number (unique per vendor)", True),
    _f("name", "text", "", "product name"),
    _f("kind", "text", "", "dc or bldc"),
    _f("nominal_voltage", "voltage", "V", "nominal (rated) terminal voltage V_n"),
    _f("no_load_speed", "angular_velocity", "rad/s", "no-load speed at nominal voltage N_m_inf"),
    _f("stall_torque", "torque", "N*m", "stall torque at nominal voltage Q_mo"),
    _f("rotor_inertia", "inertia", "kg*m**2", "rotor inertia I_m"),
    _f("terminal_resistance", "resistance", "ohm", "terminal resistance R_m"),
    _f("torque_constant", "torque_constant", "N*m/A", "torque constant k_t"),
    _f("no_load_current", "current", "A", "no-load current"),
    _f("stall_current", "current", "A", "stall (starting) current at nominal voltage"),
    _f("max_speed", "angular_velocity", "rad/s", "maximum permissible speed"),
    _f("mechanical_time_constant", "time", "s", "datasheet mechanical time constant"),
    _f("terminal_inductance", "inductance", "H", "terminal inductance"),
    _f("nominal_torque", "torque", "N*m", "nominal (max. continuous) torque"),
    _f("nominal_current", "current", "A", "nominal (max. continuous) current"),
    _f("thermal_resistance_winding_housing", "thermal_resistance", "K/W", "thermal resistance winding-housing"),
    _f("thermal_resistance_housing_ambient", "thermal_resistance", "K/W", "thermal resistance housing-ambient"),
    _f("max_winding_temperature", "temperature", "K", "maximum winding temperature (stored in kelvin)"),
    _f("thermal_time_constant_winding", "time", "s", "thermal time constant of the winding"),
    _f("mass", "mass", "kg", "motor mass"),
    _f("price", "dimensionless", "", "unit price (currency in price_currency)"),
    _f("price_currency", "text", "", "ISO currency of price"),
)

GEARHEAD_FIELDS: tuple[Field, ...] = (
    _f("vendor", "text", "", "manufacturer", True),
    _f("part_number", "text", "", "vendor's part number (unique per vendor)", True),
    _f("name", "text", "", "product name"),
    _f("kind", "text", "", "planetary, spur, koaxdrive, cycloid, harmonic"),
    _f("stages", "dimensionless", "", "number of stages"),
    _f("ratio", "dimensionless", "", "reduction ratio, input speed / output speed", True),
    _f("inertia", "inertia", "kg*m**2", "mass moment of inertia at the gearhead input"),
    _f("efficiency", "dimensionless", "", "efficiency (0..1)"),
    _f("max_intermittent_torque", "torque", "N*m", "maximum intermittent output torque"),
    _f("max_continuous_torque", "torque", "N*m", "maximum continuous output torque"),
    _f("mass", "mass", "kg", "gearhead mass"),
)

MOTOR_FIELD_NAMES = tuple(f.name for f in MOTOR_FIELDS)
GEARHEAD_FIELD_NAMES = tuple(f.name for f in GEARHEAD_FIELDS)
MOTOR_FIELD = {f.name: f for f in MOTOR_FIELDS}
GEARHEAD_FIELD = {f.name: f for f in GEARHEAD_FIELDS}
