"""calibrations: a calibration's request; jobs gain their kind and their calibration

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-28

Existing jobs are task solves (kind "solve", the column's server default).
"""

import sqlalchemy as sa
from alembic import op

revision = "0004"
down_revision = "0003"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "calibrations",
        sa.Column("id", sa.String(36), primary_key=True),
        sa.Column("owner", sa.String(100), nullable=False),
        sa.Column("spec", sa.JSON(), nullable=False),
        sa.Column("created_at", sa.DateTime(), nullable=False),
    )
    op.create_index("ix_calibrations_owner", "calibrations", ["owner"])
    with op.batch_alter_table("jobs") as batch:
        batch.add_column(sa.Column("kind", sa.String(24), nullable=False, server_default="solve"))
        batch.add_column(sa.Column("calibration_id", sa.String(36), nullable=True))
        batch.create_foreign_key("fk_jobs_calibration_id", "calibrations", ["calibration_id"], ["id"],
                                 ondelete="SET NULL")
        batch.create_index("ix_jobs_calibration_id", ["calibration_id"])


def downgrade() -> None:
    with op.batch_alter_table("jobs") as batch:
        batch.drop_index("ix_jobs_calibration_id")
        batch.drop_constraint("fk_jobs_calibration_id", type_="foreignkey")
        batch.drop_column("calibration_id")
        batch.drop_column("kind")
    op.drop_index("ix_calibrations_owner", table_name="calibrations")
    op.drop_table("calibrations")
