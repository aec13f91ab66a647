# LiftSim on PostgreSQL: `docker compose up -d --scale worker=4` (docs/deploy.md).
# The API is published on the host's loopback only; put a TLS proxy in front to expose it.
# Set LIFTSIM_API_KEYS (name:key,name:key) in the environment or an .env file before exposing it.
name: liftsim

x-liftsim-env: &liftsim-env
  LIFTSIM_DATABASE_URL: postgresql+psycopg://${POSTGRES_USER:-liftsim}:${POSTGRES_PASSWORD:-liftsim}@db:5432/${POSTGRES_DB:-liftsim}
  LIFTSIM_API_KEYS: ${LIFTSIM_API_KEYS:-}

services:
  db:
    image: postgres:16
    restart: unless-stopped
    environment:
      POSTGRES_USER: ${POSTGRES_USER:-liftsim}
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-liftsim}
      POSTGRES_DB: ${POSTGRES_DB:-liftsim}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U $${POSTGRES_USER} -d $${POSTGRES_DB}"]
      interval: 5s
      timeout: 5s
      retries: 10
      start_period: 10s

  # One-shot: applies the Alembic migrations, then exits 0; api and worker wait for it.
  migrate:
    build: .
    image: liftsim:latest
    command: ["liftsim", "migrate"]
    environment: *liftsim-env
    restart: "no"
    depends_on:
      db:
        condition: service_healthy

  api:
    image: liftsim:latest
    command: ["liftsim", "serve", "--host", "0.0.0.0", "--port", "8000"]
    environment: *liftsim-env
    ports:
      - "127.0.0.1:8000:8000"
    restart: unless-stopped
    stop_grace_period: 30s
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health', timeout=4)"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 15s
    depends_on:
      db:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully

  # Scalable: `docker compose up -d --scale worker=4`. No container_name, no published port.
  # SIGTERM lets the current solve finish (or hands the job back); the grace period covers
  # the solver's wall-time limit so a normal stop never SIGKILLs a solve.
  worker:
    image: liftsim:latest
    command: ["liftsim", "worker"]
    environment:
      <<: *liftsim-env
      # Finish the current solve on SIGTERM (its wall-time limit is 300 s), then exit.
      LIFTSIM_SHUTDOWN_GRACE_S: "330"
    # One solve uses one core (Ipopt is single-threaded here): cap each worker at one, and it
    # runs niced (LIFTSIM_WORKER_NICE, default 10), so workers on the API's host cannot starve it.
    cpus: 1.0
    restart: unless-stopped
    stop_signal: SIGTERM
    stop_grace_period: 6m
    depends_on:
      db:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully

volumes:
  pgdata:
