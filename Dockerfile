# syntax=docker/dockerfile:1
# One image for every LiftSim service (api, worker, migrate): see docker-compose.yml.

# --- stage 1: build the UI (Vite + TypeScript) --------------------------------------------
FROM node:20-bookworm-slim AS frontend
WORKDIR /src/frontend
COPY frontend/package.json frontend/package-lock.json ./
RUN npm ci --no-audit --no-fund --loglevel=error
COPY frontend/ ./
RUN npm run build

# --- stage 2: the Python runtime ----------------------------------------------------------
FROM python:3.11-slim AS runtime
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1
WORKDIR /app
# Dependencies are pinned (==) in pyproject.toml; wheels exist for casadi, numpy, scipy and
# psycopg[binary] on manylinux, so no compiler is needed to install them. The C compiler is
# for the engine: its functions are compiled to C here, at build time (`liftsim compile`,
# backend/liftsim/transcription/native.py), into LIFTSIM_COMPILED_DIR; a default solve then takes
# about 0.15 s instead of 0.4 s and a fine collocation grid ~3x less. Anything else the
# containers meet is compiled there in the background; without a compiler, interpreted, with
# the same results.
RUN apt-get update && apt-get install -y --no-install-recommends gcc libc6-dev && rm -rf /var/lib/apt/lists/*
COPY backend/ /app/backend/
RUN pip install /app/backend
COPY --from=frontend /src/frontend/dist /app/frontend/dist
ENV LIFTSIM_FRONTEND_DIST=/app/frontend/dist
ENV LIFTSIM_COMPILED_DIR=/app/compiled
RUN useradd --create-home --uid 10001 liftsim && mkdir -p /app/data /app/compiled && chown liftsim /app/data /app/compiled
USER liftsim
RUN liftsim compile --collocation
EXPOSE 8000
# Overridden per service in docker-compose.yml; the default is the API.
CMD ["liftsim", "serve", "--host", "0.0.0.0", "--port", "8000"]
