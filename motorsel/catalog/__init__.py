"""The motor and gearhead catalogue: vendor CSV import, SQL storage, and loading into engine arrays."""
