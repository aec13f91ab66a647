"""measurement summaries: what listings and quotas read, computed at upload

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-21

Existing rows get their summary computed here from their stored recording (one row at a time,
so the migration's memory stays that of the largest recording); a recording that no longer
passes validation is summarised with the reason.
"""

import sqlalchemy as sa
from alembic import op

revision = "0003"
down_revision = "0002"
branch_labels = None
depends_on = None

_COLUMNS = ("source", "n_samples", "duration_s", "data_bytes", "summary")


def upgrade() -> None:
    with op.batch_alter_table("measurements") as batch:
        batch.add_column(sa.Column("source", sa.Text(), nullable=True))
        batch.add_column(sa.Column("n_samples", sa.Integer(), nullable=True))
        batch.add_column(sa.Column("duration_s", sa.Float(), nullable=True))
        batch.add_column(sa.Column("data_bytes", sa.Integer(), nullable=True))
        batch.add_column(sa.Column("summary", sa.JSON(), nullable=True))
    _fill_summaries()
    with op.batch_alter_table("measurements") as batch:
        for name, kind in (("n_samples", sa.Integer()), ("duration_s", sa.Float()), ("data_bytes", sa.Integer()),
                           ("summary", sa.JSON())):
            batch.alter_column(name, existing_type=kind, nullable=False)


def _fill_summaries() -> None:
    from pydantic import ValidationError

    from liftsim.db.measurements import summary_columns
    from liftsim.measure.format import MeasuredLift
    from liftsim.measure.summary import measurement_summary, unreadable_summary

    conn = op.get_bind()
    table = sa.table("measurements", sa.column("id", sa.String), sa.column("data", sa.JSON),
                     *(sa.column(c) for c in _COLUMNS[:-1]), sa.column("summary", sa.JSON))
    ids = [r[0] for r in conn.execute(sa.select(table.c.id))]
    for row_id in ids:
        data = conn.execute(sa.select(table.c.data).where(table.c.id == row_id)).scalar_one()
        try:
            values = summary_columns(data, measurement_summary(MeasuredLift.model_validate(data)))
        except (ValidationError, ValueError) as exc:
            reason = str(exc).splitlines()[-1] if str(exc) else type(exc).__name__
            values = summary_columns(data, unreadable_summary(reason))
        conn.execute(sa.update(table).where(table.c.id == row_id).values(**values))


def downgrade() -> None:
    with op.batch_alter_table("measurements") as batch:
        for name in reversed(_COLUMNS):
            batch.drop_column(name)
