"""All LiftSim settings in one place (environment prefix ``LIFTSIM_``).

Every switch the engine, the API, the workers and the command line read lives here, so one
environment configures a whole deployment (e.g. ``LIFTSIM_DATABASE_URL=postgresql+psycopg://...``);
nothing else in the package reads the environment (tests/test_settings.py). docs/settings.md
lists them all, generated from this class (`python -m liftsim.settings --write docs/settings.md`).

The engine's own switches are `EngineSettings`, which `Settings` extends: the engine
(transcription/native.py) reads those alone, so a bad service setting does not stop a solve, and
this module imports nothing of LiftSim (any layer may read it).
"""

from __future__ import annotations

import os
import sys
from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import AliasChoices, Field, field_validator, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

# backend/liftsim/settings.py -> repository root (editable install / source checkout).
_REPO_ROOT = Path(__file__).resolve().parents[2]
ENV_PREFIX = "LIFTSIM_"


class EngineSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix=ENV_PREFIX, extra="ignore", populate_by_name=True)

    compile: Literal["1", "0", "wait"] = Field(
        "1", description='compile the engine\'s CasADi Functions to C: "1" (a missing library in the background '
                         'where a solve must not wait), "0" (never: interpreted, same results, slower), "wait" '
                         '(always in the calling process)')
    compiled_dir: Path = Field(Path.home() / ".cache" / "liftsim" / "compiled",
                               description="where the compiled libraries are kept, one per hash of their Functions")
    cc: str = Field("cc", validation_alias=AliasChoices("CC"),
                    description="the C compiler for those libraries (the usual CC variable, without the prefix)")
    blas_threads: int = Field(1, ge=1, validation_alias=AliasChoices("OPENBLAS_NUM_THREADS"),
                              description="threads of the OpenBLAS that Ipopt's MUMPS uses (the usual variable, "
                                          "without the prefix); on these small systems a second one only spends CPU")


class Settings(EngineSettings):
    model_config = SettingsConfigDict(env_prefix=ENV_PREFIX, extra="ignore", populate_by_name=True)

    log_level: Literal["DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL"] = Field(
        "INFO", description="logging level of `liftsim serve`, `worker`, `run` and `migrate`")
    database_url: str = Field(
        "sqlite:///./data/liftsim.db",
        description="SQLAlchemy URL; sqlite:///path (single host) or postgresql+psycopg://... (scale-out)",
    )
    api_keys: str = Field("", description='"name:key,name:key"; empty = open local mode (owner "local")')
    host: str = Field("127.0.0.1", description="address `liftsim serve` and `run` listen on (`--host`)")
    port: int = Field(8000, ge=0, le=65535, description="port `liftsim serve` and `run` listen on (`--port`)")

    # Queue / worker
    lease_seconds: float = Field(30.0, gt=0, description="a running job is re-claimable this long after its last heartbeat")
    heartbeat_seconds: float = Field(5.0, gt=0, description="how often a worker renews its lease (must be < lease)")
    max_attempts: int = Field(3, ge=1, description="claims per job before it is failed for good")
    solve_wall_time_s: float = Field(300.0, gt=0, description="hard wall-clock limit per solve, enforced by the worker")
    poll_seconds: float = Field(0.5, gt=0, description="idle worker's sleep between claim attempts")
    progress_min_interval_s: float = Field(0.25, ge=0, description="throttle for progress writes to the job row")
    shutdown_grace_s: float = Field(20.0, ge=0, description="SIGTERM: finish the current job within this, else hand it back")
    worker_nice: int = Field(10, ge=0, le=19, description="`liftsim worker` lowers its CPU priority by this (Unix "
                             "nice), so solving on the API's host cannot starve the API; 0 keeps it")
    solver_idle: bool = Field(False, description="the workers' solver processes run under SCHED_IDLE (Linux): they get a "
                              "CPU only when nothing else on the host wants it, the API's requests first")
    warm_up: bool = Field(True, description="solver child builds the seed task's solver before taking jobs")
    solve_function: str = Field(
        "liftsim.solve:solve_task",
        description="module:function the solver child calls; only tests point it elsewhere (fault injection)",
    )

    # Limits
    max_queued_per_user: int = Field(200, ge=1, description="queued jobs per owner before POST /jobs answers 429")
    retry_after_s: int = Field(10, ge=1, description="Retry-After sent with 429")
    max_body_bytes: int = Field(1_000_000, ge=1024, description="request bodies above this answer 413")
    max_streams_per_user: int = Field(300, ge=1, description="open event streams per owner per API process before "
                                      "GET .../events answers 429")
    max_sweep_points: int = Field(200, ge=1, description="largest sweep grid accepted")
    max_measurements_per_user: int = Field(200, ge=1, description="stored measurements per owner before an upload "
                                           "answers 429")
    max_measurement_bytes_per_user: int = Field(200_000_000, ge=1, description="stored measurement data per owner "
                                                "(bytes of compact JSON) before an upload answers 413")

    max_heavy_requests_per_user: int = Field(4, ge=1, description="recording data, feasibility and compare requests of one owner in "
                                             "progress at once per API process before one more answers 429")
    heavy_workers: int = Field(2, ge=1, description="processes computing feasibility and compare answers (api/heavy.py)")
    max_queued_solves_per_user: int = Field(50_000, ge=1, description="solves of one owner's queued and running work "
                                            "(a job or sweep point: 1; a calibration: its declared inner solves) "
                                            "before a submission answers 429")
    max_job_bytes_per_user: int = Field(500_000_000, ge=1, description="bytes kept for one owner's jobs (tasks, "
                                        "results, scenes) and calibrations before a submission answers 413")

    # Upload parsing (api/parsing.py): worker processes, each parse within a time and memory budget
    upload_parse_workers: int = Field(2, ge=1, description="processes parsing uploaded recordings")
    upload_parse_timeout_s: float = Field(10.0, gt=0, description="longest parse of one upload before it is refused (422)")
    upload_parse_memory_mb: int = Field(1024, ge=0, description="memory one parse may add to its worker (0: no limit)")
    max_c3d_cells: int = Field(10_000_000, ge=1, description="declared C3D frames x markers read at most")

    # `liftsim run`
    workers: int = Field(2, ge=0, description="worker processes started by `liftsim run`")
    frontend_dist: str = Field(str(_REPO_ROOT / "frontend" / "dist"), description="built UI served at /")
    status_read: Literal["loop", "thread"] = Field(
        "loop", description="where `GET /jobs/{id}` runs its one query on SQLite: on the event loop, with a connection "
                            "of its own (no hand-off to a thread and back), or in the thread pool (PostgreSQL: always)")
    server_loop: Literal["auto", "asyncio", "uvloop"] = Field(
        "auto", description="event loop of `liftsim serve` (uvicorn's --loop; auto: uvloop where installed)")
    server_http: Literal["auto", "h11", "httptools"] = Field(
        "auto", description="HTTP parser of `liftsim serve` (uvicorn's --http; auto: httptools where installed)")
    server_timing: bool = Field(False, description="every API response carries a Server-Timing header (where its time "
                                "went: waiting, the database, the body; api/timing.py), for bench/bench_open_loop.py")
    secret_key: str = Field("", description="signs scene URLs; derived from the API keys when empty")

    @model_validator(mode="after")
    def _heartbeat_within_lease(self) -> "Settings":
        if self.heartbeat_seconds >= self.lease_seconds:
            raise ValueError(f"heartbeat_seconds ({self.heartbeat_seconds}) must be smaller than lease_seconds "
                             f"({self.lease_seconds}), or every running job would look abandoned")
        return self

    @field_validator("log_level", mode="before")
    @classmethod
    def _upper(cls, value):
        return value.upper() if isinstance(value, str) else value

    def api_key_pairs(self) -> list[tuple[str, str]]:
        """Parse ``name:key,name:key``; raises ValueError naming the bad entry."""
        pairs = []
        for raw in self.api_keys.split(","):
            entry = raw.strip()
            if not entry:
                continue
            name, sep, key = entry.partition(":")
            if not sep or not name.strip() or not key.strip():
                raise ValueError(f"LIFTSIM_API_KEYS entry {entry.split(':')[0]!r} is not of the form name:key")
            pairs.append((name.strip(), key.strip()))
        return pairs


def limit_blas_threads() -> None:
    """Hand `blas_threads` to OpenBLAS, which reads OPENBLAS_NUM_THREADS once, when CasADi first
    loads its Ipopt plugin (at the first `nlpsol`): the engine calls this before it builds one.
    OpenBLAS would otherwise start a thread per core that does no useful work on systems of a few
    hundred rows (bench/bench_blas_threads.py) but takes CPU from the other processes of the host."""
    os.environ["OPENBLAS_NUM_THREADS"] = str(EngineSettings().blas_threads)


@lru_cache
def get_settings() -> Settings:
    return Settings()


def env_name(name: str, field) -> str:
    """The environment variable that sets field `name`."""
    alias = field.validation_alias
    if isinstance(alias, AliasChoices):
        return str(alias.choices[0])
    return str(alias) if alias else ENV_PREFIX + name.upper()


def settings_table() -> str:
    """Every setting as a Markdown table: environment variable, default, what it does."""
    rows = ["| Environment variable | Default | What it does |", "|---|---|---|"]
    home = str(Path.home())
    engine = list(EngineSettings.model_fields)  # the service's settings first, then the engine's
    for name in [n for n in Settings.model_fields if n not in engine] + engine:
        field = Settings.model_fields[name]
        default = str(field.default).replace(str(_REPO_ROOT), "<checkout>").replace(home, "~") or "(empty)"
        rows.append(f"| `{env_name(name, field)}` | `{default}` | {field.description} |".replace("`(empty)`", "(empty)"))
    return "\n".join(rows) + "\n"


BEGIN, END = "<!-- settings table: begin (python -m liftsim.settings --write docs/settings.md) -->", \
    "<!-- settings table: end -->"


def with_table(doc: str) -> str:
    """`doc` with the text between BEGIN and END replaced by `settings_table()`."""
    head, _, rest = doc.partition(BEGIN)
    _, _, tail = rest.partition(END)
    return f"{head}{BEGIN}\n{settings_table()}{END}{tail}"


if __name__ == "__main__":
    if sys.argv[1:2] == ["--write"]:
        path = Path(sys.argv[2])
        path.write_text(with_table(path.read_text()))
    else:
        sys.stdout.write(settings_table())
