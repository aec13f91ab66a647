"""Write a bench script's figures as a Markdown file under docs/figures/ (the docs link these
files; no figure of theirs is typed by hand). One header says which script and which
arguments made it, when, and the load average (times under load are indicative)."""

from __future__ import annotations

import contextlib
import io
import os
import sys
import time
from pathlib import Path

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"


def table(head: list[str], rows: list[list[object]]) -> list[str]:
    """A Markdown table: '|' in a cell becomes '/'."""
    cell = lambda v: str(v).replace("|", "/")  # noqa: E731
    return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]


def write(out: str | Path, title: str, about: str, lines: list[str], elapsed_s: float | None = None) -> Path:
    """docs/figures/<name>.md: a title, what made it, then `lines` (Markdown)."""
    out = Path(out)
    script = Path(sys.argv[0]).name
    args = " ".join(a for a in sys.argv[1:])
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    made = (f"Made by `bench/{script}{' ' + args if args else ''}` on {time.strftime('%Y-%m-%d', time.gmtime())}"
            + ("" if elapsed_s is None else f" in {elapsed_s:.0f} s" if elapsed_s < 120 else f" in {elapsed_s / 60:.0f} min") + f" (load average {load}).")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join([f"# {title}", "", made, "", about, "", *lines, ""]), encoding="utf-8")
    print(f"wrote {out}")
    return out


class _Tee(io.TextIOBase):
    def __init__(self, out):
        self.out, self.buf = out, io.StringIO()

    def write(self, s: str) -> int:
        self.out.write(s)
        self.buf.write(s)
        return len(s)

    def flush(self) -> None:
        self.out.flush()


@contextlib.contextmanager
def tee(out: str | Path, title: str, about: str, markdown: bool = False):
    """Run a bench's main() inside this: what it prints is also written to `out`, as Markdown
    when the script prints Markdown, else as a preformatted block."""
    t0, real = time.perf_counter(), sys.stdout
    sys.stdout = _Tee(real)
    try:
        yield
    finally:
        printed, sys.stdout = sys.stdout.buf.getvalue(), real
    body = printed.rstrip("\n").splitlines() if markdown else ["```text", *printed.rstrip("\n").splitlines(), "```"]
    write(out, title, about, body, time.perf_counter() - t0)


def run(main, name: str, title: str, about: str):
    """`if __name__ == "__main__": figures.run(main, "engine", ...)`: main() with what it prints
    also written to docs/figures/<name>.md (not when it fails); returns main's return value.
    `--figures-out FILE` on the command line (taken out before main() reads it) writes there
    instead: a test that runs a bench leaves docs/figures/ alone."""
    out = FIGURES / f"{name}.md"
    if "--figures-out" in sys.argv:
        k = sys.argv.index("--figures-out")
        out = Path(sys.argv[k + 1])
        del sys.argv[k:k + 2]
    with tee(out, title, about):
        return main()
