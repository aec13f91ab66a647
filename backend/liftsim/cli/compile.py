"""`liftsim compile`: compile the engine's per-call Functions to C before any solve needs them.

A solve that meets a missing library hands it to a background compile and runs interpreted
(transcription/native.py); this command compiles them in the foreground instead, for the default
and the seed preset, the result evaluation and the collocation stages, so that the first solve
on a machine (or in a container) is already the fast one. `make setup` and the Docker build run
it. Exit 0 when everything is compiled (or was), 1 when no C compiler works: the engine then runs
interpreted, with the same results.
"""

from __future__ import annotations

import os
import shutil
import sys
import time


def compile_command(args) -> int:
    if shutil.which(os.environ.get("CC", "cc")) is None:
        print("liftsim compile: no C compiler here (cc, or $CC); the engine runs interpreted", file=sys.stderr)
        return 1
    os.environ["LIFTSIM_COMPILE"] = "wait"
    from liftsim import result, solve
    from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK, parse_task
    from liftsim.transcription import native

    t0 = time.perf_counter()
    before = set(native.CACHE_DIR.glob("*.so"))
    keys = sorted({solve.structure_key(parse_task(t)) for t in (SEED_TASK, SEED_PRESET_TASK)})
    if args.collocation:
        keys.append("collocation/40/weighted")
    for key in keys:
        solve.prepare(key)
    result._evaluator()
    made = sorted(set(native.CACHE_DIR.glob("*.so")) - before)
    have = sorted(native.CACHE_DIR.glob("*.so"))
    if not have:
        print(f"liftsim compile: {os.environ.get('CC', 'cc')} compiled nothing (see the warnings above); "
              "the engine runs interpreted", file=sys.stderr)
        return 1
    print(f"liftsim compile: {len(made)} libraries compiled, {len(have)} in {native.CACHE_DIR} "
          f"({time.perf_counter() - t0:.1f} s; structures {', '.join(keys)})")
    return 0
