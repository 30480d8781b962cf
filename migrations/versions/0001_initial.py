"""Initial schema: import batches, motors, gearheads, compatibility.

Revision ID: 0001
Revises:
Create Date: 2026-12-13
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0001"
down_revision: str | None = None
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

MOTOR_FLOATS = (
    "nominal_voltage",
    "no_load_speed",
    "stall_torque",
    "rotor_inertia",
    "terminal_resistance",
    "torque_constant",
    "no_load_current",
    "stall_current",
    "max_speed",
    "mechanical_time_constant",
    "terminal_inductance",
    "nominal_torque",
    "nominal_current",
    "thermal_resistance_winding_housing",
    "thermal_resistance_housing_ambient",
    "max_winding_temperature",
    "mass",
    "price",
)
GEARHEAD_FLOATS = (
    "stages",
    "ratio",
    "inertia",
    "efficiency",
    "max_intermittent_torque",
    "max_continuous_torque",
    "mass",
)


def upgrade() -> None:
    op.create_table(
        "import_batches",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("file_name", sa.String(1000), nullable=False),
        sa.Column("sha256", sa.String(64), nullable=False),
        sa.Column("profile", sa.String(1000), nullable=False),
        sa.Column("table_kind", sa.String(20), nullable=False),
        sa.Column("imported_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("n_rows", sa.Integer(), nullable=False),
        sa.Column("n_inserted", sa.Integer(), nullable=False),
        sa.Column("n_updated", sa.Integer(), nullable=False),
        sa.Column("n_unchanged", sa.Integer(), nullable=False),
        sa.Column("n_rejected", sa.Integer(), nullable=False),
        sa.Column("n_pairs", sa.Integer(), nullable=False),
        sa.Column("summary", sa.JSON(), nullable=False),
        sa.PrimaryKeyConstraint("id", name="pk_import_batches"),
    )
    op.create_index("ix_import_batches_sha256", "import_batches", ["sha256"])

    op.create_table(
        "motors",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("vendor", sa.String(100), nullable=False),
        sa.Column("part_number", sa.String(200), nullable=False),
        sa.Column("name", sa.String(500), nullable=True),
        sa.Column("kind", sa.String(20), nullable=True),
        *[sa.Column(name, sa.Float(), nullable=True) for name in MOTOR_FLOATS],
        sa.Column("price_currency", sa.String(10), nullable=True),
        sa.Column("batch_id", sa.Integer(), nullable=False),
        sa.Column("line", sa.Integer(), nullable=False),
        sa.Column("row_key", sa.String(200), nullable=True),
        sa.Column("flagged", sa.Boolean(), nullable=False),
        sa.Column("derived", sa.JSON(), nullable=False),
        sa.Column("sources", sa.JSON(), nullable=False),
        sa.Column("checks", sa.JSON(), nullable=False),
        sa.Column("extra", sa.JSON(), nullable=False),
        sa.ForeignKeyConstraint(["batch_id"], ["import_batches.id"], name="fk_motors_batch_id_import_batches"),
        sa.PrimaryKeyConstraint("id", name="pk_motors"),
        sa.UniqueConstraint("vendor", "part_number", name="uq_motors_vendor_part_number"),
    )
    op.create_index("ix_motors_batch_id", "motors", ["batch_id"])
    op.create_index("ix_motors_row_key", "motors", ["row_key"])

    op.create_table(
        "gearheads",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("vendor", sa.String(100), nullable=False),
        sa.Column("part_number", sa.String(200), nullable=False),
        sa.Column("name", sa.String(500), nullable=True),
        sa.Column("kind", sa.String(20), nullable=True),
        *[sa.Column(name, sa.Float(), nullable=True) for name in GEARHEAD_FLOATS],
        sa.Column("batch_id", sa.Integer(), nullable=False),
        sa.Column("line", sa.Integer(), nullable=False),
        sa.Column("row_key", sa.String(200), nullable=True),
        sa.Column("derived", sa.JSON(), nullable=False),
        sa.Column("sources", sa.JSON(), nullable=False),
        sa.Column("extra", sa.JSON(), nullable=False),
        sa.ForeignKeyConstraint(["batch_id"], ["import_batches.id"], name="fk_gearheads_batch_id_import_batches"),
        sa.PrimaryKeyConstraint("id", name="pk_gearheads"),
        sa.UniqueConstraint("vendor", "part_number", name="uq_gearheads_vendor_part_number"),
    )
    op.create_index("ix_gearheads_batch_id", "gearheads", ["batch_id"])
    op.create_index("ix_gearheads_row_key", "gearheads", ["row_key"])

    op.create_table(
        "compatibility",
        sa.Column("motor_id", sa.Integer(), nullable=False),
        sa.Column("gearhead_id", sa.Integer(), nullable=False),
        sa.Column("batch_id", sa.Integer(), nullable=False),
        sa.Column("line", sa.Integer(), nullable=False),
        sa.ForeignKeyConstraint(
            ["motor_id"], ["motors.id"], name="fk_compatibility_motor_id_motors", ondelete="CASCADE"
        ),
        sa.ForeignKeyConstraint(
            ["gearhead_id"], ["gearheads.id"], name="fk_compatibility_gearhead_id_gearheads", ondelete="CASCADE"
        ),
        sa.ForeignKeyConstraint(["batch_id"], ["import_batches.id"], name="fk_compatibility_batch_id_import_batches"),
        sa.PrimaryKeyConstraint("motor_id", "gearhead_id", name="pk_compatibility"),
    )
    op.create_index("ix_compatibility_gearhead_id", "compatibility", ["gearhead_id"])
    op.create_index("ix_compatibility_batch_id", "compatibility", ["batch_id"])


def downgrade() -> None:
    op.drop_table("compatibility")
    op.drop_table("gearheads")
    op.drop_table("motors")
    op.drop_table("import_batches")
