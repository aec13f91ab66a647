"""CasADi Functions compiled to C, once per machine: the same numbers, evaluated faster.

CasADi evaluates an SX Function by interpreting its list of instructions. The stage derivatives
of transcription/mapped.py, evaluated for every node at every Ipopt iteration, were most of the
time of a 160-node collocation solve; compiled to C (after merging common subexpressions), the
Hessian took 16× and the Jacobian 10× less CPU time there (docs/engine.md, "Speed"). A library
is kept in CACHE_DIR under the hash of the Functions it was made from (their serialised
expression graphs, the CasADi version and the compiler flags), so only the first process on a
machine to meet them pays the C compiler (~10 s of CPU for the collocation stages); any change
to the model or the constraints changes the hash, so a stale library is never loaded.

Without a C compiler (`cc`, or $CC), with LIFTSIM_COMPILE=0, or if the compiler fails, the
Functions are returned as given (interpreted): the same results, slower. LIFTSIM_COMPILED_DIR
moves the cache.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

CACHE_DIR = Path(os.environ.get("LIFTSIM_COMPILED_DIR", Path.home() / ".cache" / "liftsim" / "compiled"))
# no contraction into fused multiply-adds: the library computes what the interpreter computes
FLAGS = ["-O1", "-fPIC", "-shared", "-ffp-contract=off"]

log = logging.getLogger(__name__)


def compiled(name: str, fns: dict[str, ca.Function], differentiable: tuple[str, ...] = ()) -> dict[str, ca.Function]:
    """SX Functions `fns` from one compiled library (same names, inputs and outputs), or `fns`
    itself where nothing can be compiled. The library also holds the first-order reverse
    derivative of each Function named in `differentiable`, which CasADi finds by its name
    ("adj1_" + name): those can be differentiated once, the others not at all."""
    cc = shutil.which(os.environ.get("CC", "cc"))
    if cc is None or os.environ.get("LIFTSIM_COMPILE", "1") == "0":
        return fns
    key = [f.serialize() for f in fns.values()] + [ca.__version__, *FLAGS, *differentiable]
    library = CACHE_DIR / f"{name}_{hashlib.sha256(' '.join(key).encode()).hexdigest()[:24]}.so"
    if not library.exists():
        try:
            _compile(cc, _source(name, fns, differentiable), library)
        except (OSError, subprocess.SubprocessError) as exc:
            log.warning("compiling %s failed (%s); its Functions stay interpreted", name, exc)
            return fns
    return {k: ca.external(f.name(), str(library)) for k, f in fns.items()}


def _source(name: str, fns: dict[str, ca.Function], differentiable: tuple[str, ...]) -> str:
    gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    for k, f in fns.items():
        f = ca.Function(f.name(), f.sx_in(), f.call(f.sx_in()), {"cse": True})  # a quarter fewer instructions
        gen.add(f)
        if k in differentiable:
            gen.add(f.reverse(1))
    return gen.dump()


def _compile(cc: str, source: str, library: Path) -> None:
    """Compile in a private directory, then move into place (atomic: processes compiling the
    same source at once each write their own file, and the last rename wins)."""
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=library.parent) as tmp:
        c_file, so_file = Path(tmp) / "f.c", Path(tmp) / "f.so"
        c_file.write_text(source)
        subprocess.run([cc, *FLAGS, str(c_file), "-o", str(so_file), "-lm"], check=True, capture_output=True,
                       timeout=600)
        os.replace(so_file, library)
