"""What each output key means: the JSON candidates' keys, a real axis's, each direction's move's, and the
symbols they use.  ``docs/output.md`` lists the same texts (a test keeps the two equal) and the spreadsheet
export writes them as its ``glossary`` sheet.  Values are SI (:data:`motorsel.rank_result.UNITS`).
"""

from __future__ import annotations

__all__ = ["CYCLE_MOVE_TEXT", "CYCLE_TEXT", "DIRECTION_TEXT", "KEY_TEXT", "SYMBOLS"]

#: Key -> meaning, for every key of :data:`~motorsel.rank_result.CANDIDATE_KEYS` and
#: :data:`~motorsel.rank_result.AXIS_KEYS`, in their order.
KEY_TEXT: dict[str, str] = {
    "rank": "position in the ranking of every coupling (as with --expand), 1 = best; empty (null) for a rejected "
    "candidate",
    "vendor": "motor vendor",
    "part_number": "motor part number",
    "coupling": "gear (an ideal gear at the best ratio, not a part), gearhead (a catalogue gearhead) or direct",
    "gearhead_vendor": "gearhead vendor (gearhead coupling only)",
    "gearhead_part_number": "gearhead part number (gearhead coupling only)",
    "gear_ratio": "gear ratio G, motor angle / load angle (1 for direct coupling)",
    "eta": "inertia ratio eta = G^2 I_m / (I_l + G^2 I_m) (paper Eq. 7)",
    "eta_opt": "the objective's optimum inertia ratio at tau_s",
    "fit": "psi(eta) / psi(eta_opt) >= 1: how far the coupling's ratio is from the optimum",
    "T_m": "motor time constant I_m N_m_inf / Q_mo, rotor + gearhead inertia, without series resistance (Eq. 28)",
    "tau_s": "normalised move time T_s / T_m (Eq. 30)",
    "P_m": "rated power of the motor Q_mo N_m_inf / 4 at nominal voltage (Eq. 29), the datasheet's at 25 degC "
    "(T_m, tau_s and the psi's are at the winding resistance the move was solved at)",
    "P_l": "load power 8 N_ls^2 I_l / T_s^3 (Eq. 31), the same for every candidate",
    "psi_m": "P_m / P_l needed: the move needs k^2 P_m = psi_m P_l (Eqs. 32, 36)",
    "psi_io": "stall input power / P_l (Eq. 39)",
    "psi_ir": "peak input power, just after torque reversal, / P_l (Eq. 42)",
    "psi_iav": "average input power over the move / P_l (Eq. 46)",
    "rho": "series resistance over motor resistance R_e / R_m (Eq. 55)",
    "series_resistance": "series resistance R_e",
    "voltage": "supply voltage k (1 + rho) V_n",
    "voltage_fraction": "voltage scale k: the share of the nominal voltage the motor runs at",
    "stall_current": "current at stall at the operating voltage, k V_n / R_m",
    "peak_current": "peak current, just after torque reversal",
    "peak_speed": "peak motor shaft speed, at torque reversal",
    "peak_torque": "peak torque the gear transmits to the load (gear output), just after torque reversal",
    "input_power_stall": "electrical input power U I at stall",
    "input_power_peak": "peak electrical input power, voltage x peak current",
    "input_power_avg": "average electrical input power over the move",
    "motor_dissipation_avg": "average heat in the motor (over the cycle with a dwell)",
    "min_move_time": ("shortest move over the distance within every limit, with this ratio and series resistance; "
                      "with a dwell at the winding temperature of its own cycle (the same rests), docs/drives.md"),
    "winding_temperature_rise": "peak winding temperature above ambient at the end of a move",
    "voltage_limit": "the supply voltage limit: voltage_max, or (1 + rho) V_n without it",
    "current_limit": "the drive's current limit current_max; empty (null) when not given",
    "speed_limit": "the motor's max speed; empty (null) when the catalogue lacks it (not checked)",
    "torque_limit": "the gearhead's max intermittent output torque; empty (null) for other couplings or unknown",
    "dissipation_limit": "the motor's thermal limit (T_max - T_amb) / (R_wh + R_ha); empty (null) without a dwell "
    "or the thermal data",
    "winding_rise_limit": "T_max - T_amb, the winding's allowed rise; empty (null) without the thermal data",
    "gearhead_rms_torque": "a gearhead's RMS output torque over the cycle (the moves, and with a dwell the torque "
    "it transmits holding the load at rest); 0 for other couplings",
    "gearhead_continuous_limit": "the gearhead's max continuous output torque, the limit of gearhead_rms_torque; "
    "empty (null) for other couplings, where not given, or without a dwell",
    "gearhead_input_speed": "a gearhead's peak input speed (the motor's peak speed), checked with the motor's "
    "against speed_limit; 0 for other couplings",
    "feasible": "true when every checked limit holds with the required margin ([rank] margin, --margin)",
    "reasons": "why the candidate is rejected, with the values (\"margin 4.24% < 10% on ...\": within every limit "
    "but short of the required margin); empty when feasible",
    "margin": "least relative headroom (limit - value) / limit over the checked limits: >= 0 when feasible",
    "binding_limit": "the checked limit with the least headroom (the one margin is of): supply voltage, peak "
    "current, peak speed, gearhead peak torque, average motor dissipation or winding temperature rise",
    "unchecked": "limits the catalogue lacks the data to check (shown, not passed)",
    "name": "motor name in the catalogue",
    "gearhead_kind": "gearhead kind in the catalogue (planetary, spur...; gearhead coupling only)",
    "required_rated_power": "rated power the motor itself needs, k^2 P_m = psi_m P_l / (1 + rho)",
    "mass": "motor mass, plus the gearhead's for a gearhead coupling; empty (null) if unknown",
    "price": "motor unit price in price_currency; the catalogue has no gearhead prices: empty (null) for a "
    "gearhead coupling, and when unknown",
    "price_currency": "ISO 4217 code of price as the catalogue gives it (EUR...); empty (null) without a price or "
    "when the catalogue gives no currency",
    "required_ratio": "the ratio the motor needs: its ideal gear's (the free gear the objective picks in [coupling] "
    "ratio), evaluated for every motor; empty (null) for non-physical data",
    "motor_rank": "the place of the candidate's motor in the ranking by motor (one row per motor, its best "
    "coupling); empty (null) when the motor has no feasible coupling",
    "best_of_motor": "true for the motor's best coupling, the row the table shows without --expand: its best "
    "feasible one, or for a motor with none (--include-infeasible) its closest to feasible",
    "more_couplings": "how many other couplings of the same standing the motor has (the table's \"+N more\"): "
    "feasible ones, or for a motor with none feasible its rejected ones",
    "load_torque": "real axis: the constant load torque at the motor shaft through the lossy chain",
    "reflected_inertia": "real axis: load + mechanism inertia at the motor shaft",
    "inertia_ratio": "real axis: reflected inertia / the motor's own (rotor + gearhead input)",
    "gear_efficiency": "real axis: forward gearhead efficiency used",
    "mechanism_efficiency": "real axis: forward mechanism efficiency used",
    "peak_force": "real axis: largest force the mechanism delivers to the load (a torque on a rotary load)",
    "peak_linear_speed": "real axis: peak load speed (an angular speed on a rotary load)",
    "holding_current": "real axis: current holding the load at rest after the move",
    "energy_returned": "real axis: energy fed back to the supply per move (the largest of its directions or a "
                       "cycle's moves, each on its own: up/down and cycle give each)",
    "energy_in": "real axis: net energy drawn from the supply per move (the largest of its directions or a cycle's "
                 "moves, each on its own, so it and energy_returned can come from different moves; a cycle's "
                 "energy_in is the energy drawn, not net)",
    "eta_opt_unloaded": "real axis: the paper's optimum inertia ratio (no load torque, lossless), for comparison",
    "gear_ratio_unloaded": "real axis: the paper's optimum gear ratio (no load torque, lossless), for comparison",
    "load_share": "real axis: share of the peak motor torque that goes to the constant load",
    "drive_mode": "the drive: voltage (the paper's +U then -U, current_max a check) or servo (current-limited: "
    "current_max shapes the move)",
    "profile": "the move every candidate makes: optimal (the time-optimal move on its own speed-torque line) or a "
    "prescribed triangle, trapezoid or s-curve",
    "rms_current": "RMS motor current over the cycle (moves and dwell at the holding current)",
    "rms_torque": "RMS motor torque over the cycle, k_t times rms_current",
    "continuous_current": "the motor's max continuous current at the ambient: the smaller of the datasheet's "
    "nominal current and the copper balance at the hot winding, derated for the ambient (docs/drives.md); "
    "0 if not known",
    "continuous_torque_utilisation": "rms_current / continuous_current (1 = at the continuous rating; 0 if not known)",
    "peak_torque_utilisation": "peak current / the drive's current_max (0 without one)",
    "winding_temperature": "steady mean winding temperature of the repeated cycle, with the resistance following "
    "it (0 if not known; infinite: thermal runaway)",
    "resistance_hot": "winding resistance at winding_temperature (0 if not known)",
    "current_limited_time": "servo drive: time per move at the current limit, the longest of its directions or a "
                            "cycle's moves (0 for the voltage drive)",
    "winding_resistance": "the winding resistance the move was solved at: with a dwell, R at the temperature the "
    "cycle's own heat gives the winding (at most the max winding temperature; 155 degC where the datasheet gives "
    "none), iterated to 0.01 K; a fixed [duty] winding_temperature's; R_25 for a single move (docs/drives.md)",
}

#: Key -> meaning of each direction's move (``up`` / ``down`` of ``direction = "both"``; columns ``up.voltage``...).
DIRECTION_TEXT: dict[str, str] = {
    "voltage": "supply voltage of this direction's move",
    "peak_current": "peak current of this direction's move",
    "peak_speed": "peak motor speed of this direction's move",
    "energy_in": "net energy drawn from the supply by this direction's move",
    "energy_returned": "energy fed back to the supply by this direction's move",
    "copper_loss": "heat in the winding resistance during this direction's move",
    "holding_current": "current holding the load at rest after this direction's move",
    "load_torque": "constant load torque at the motor shaft in this direction",
}


#: Key -> meaning of a duty cycle's ``cycle`` object (:data:`~motorsel.rank_keys.CYCLE_KEYS`).
CYCLE_TEXT: dict[str, str] = {
    "period": "the cycle's period: every move's time and every rest",
    "peak_winding_temperature": "highest winding temperature in the cycle's periodic steady state (null if the "
    "datasheet lacks the winding's thermal data)",
    "energy_in": "energy drawn from the supply per cycle (the positive part of U i; rests: holding)",
    "energy_returned": "energy fed back to the supply per cycle (braking, lowering)",
    "energy_copper": "heat in the winding per cycle",
    "energy_series": "heat in the series resistor per cycle (0 without one)",
    "energy_load": "work done on the load per cycle against gravity and the process force (negative: the load gives "
    "energy back)",
    "energy_losses": "friction, viscous, gearhead and mechanism losses per cycle: the balance's remainder",
    "shunt_energy": "energy per cycle the drive's shunt must dump: every return without bus_capacitance, else what the "
    "capacitor cannot take below bus_voltage_max",
    "shunt_power": "shunt_energy over the period: the shunt's continuous rating",
    "bus_voltage_peak": "bus voltage after the largest return with bus_capacitance (null without it)",
    "bus_over_voltage": "true where the returns pass bus_voltage_max without a shunt",
    "binding_move": "the move (1 = first) nearest a limit of its own: supply, current, speed or gearhead torque",
    "moves": "each move's own values (the keys below)",
}

#: Key -> meaning of each move of a duty cycle (``cycle.moves[i]``, :data:`~motorsel.rank_keys.CYCLE_MOVE_KEYS`).
CYCLE_MOVE_TEXT: dict[str, str] = {
    "move_time": "this move's time",
    "dwell": "the rest after this move",
    "voltage": "supply voltage of this move",
    "peak_current": "peak current of this move",
    "peak_speed": "peak motor speed of this move",
    "holding_current": "current holding the load at rest after this move",
    "load_torque": "constant load torque at the motor shaft during this move",
    "energy_in": "energy drawn from the supply by this move and its rest",
    "energy_returned": "energy fed back to the supply by this move",
    "energy_copper": "heat in the winding during this move and its rest",
    "energy_series": "heat in the series resistor during this move and its rest",
    "energy_load": "work done on the load by this move against gravity and the process force",
    "energy_losses": "friction, viscous, gearhead and mechanism losses of this move",
}

#: The symbols the texts above use.
SYMBOLS: dict[str, str] = {
    "G": "gear ratio, motor angle / load angle",
    "I_m": "motor inertia (rotor + gearhead input)",
    "I_l": "load inertia",
    "N_ls": "move distance at the load",
    "T_s": "move time",
    "N_m_inf": "motor no-load speed",
    "Q_mo": "motor stall torque",
    "V_n": "motor nominal voltage",
    "R_m": "motor terminal resistance",
    "R_e": "series resistance",
    "k": "voltage scale: the operating voltage over (1 + rho) V_n",
    "psi": "a power over P_l (the paper's normalised powers)",
    "T_max": "the motor's max winding temperature",
    "T_amb": "ambient temperature ([duty] ambient)",
    "R_wh, R_ha": "thermal resistances winding-housing and housing-ambient",
    "Eq.": "equation of the paper (docs/paper.md)",
}
