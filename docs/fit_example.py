"""Run the commands of docs/fit.md in order and write the outputs the page shows (docs/fit/*.txt).

Each ``bash`` and ``python`` block of the page runs as written, in a fresh folder holding a copy of
``examples/``. A ``bash`` block followed by a ``text`` block that includes ``docs/fit/NAME.txt``
has its output (the printed table, then the lines the command reports on stderr) written there.

Run:  python docs/fit_example.py [--out FOLDER]   (default: docs/fit, the files the page includes)
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "fit.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)
SNIPPET = re.compile(r'--8<-- "docs/fit/([\w.-]+)\.txt"')


def blocks(text: str) -> list[tuple[str, str]]:
    """(language, code) of every fenced block of the page, in order."""
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(text)]


def shown(stdout: str, stderr: str) -> str:
    """What the page shows of a command: its table, then its report lines (no progress bars)."""
    lines = [ln for ln in stderr.splitlines() if ln.startswith(("fit", "wrote")) and "\r" not in ln]
    return stdout + "".join(f"{ln}\n" for ln in lines)


def run_page(out: Path) -> list[str]:
    """Run every block; write the outputs the page includes into ``out``; return the names written."""
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONUNBUFFERED="1",
               PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    found = blocks(PAGE.read_text())
    written = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        shutil.copytree(ROOT / "examples", work / "examples")
        for k, (lang, code) in enumerate(found):
            if lang == "text":
                continue
            if lang == "python":
                script = work / f"block_{k}.py"
                script.write_text(code)
                r = subprocess.run([sys.executable, str(script)], cwd=work, env=env, capture_output=True, text=True,
                                   timeout=900)
                if r.returncode != 0:
                    raise SystemExit(f"docs/fit.md Python block {k} failed:\n{r.stderr[-3000:]}")
                continue
            if lang != "bash":
                raise SystemExit(f"docs/fit.md block {k}: {lang!r}; the page runs bash and python blocks only")
            text = ""
            for cmd in (ln.strip() for ln in code.splitlines()):
                if not cmd or cmd.startswith("#"):
                    continue
                r = subprocess.run(["bash", "-c", cmd], cwd=work, env=env, capture_output=True, text=True,
                                   timeout=900)
                if r.returncode != 0 or "Traceback" in r.stderr:
                    raise SystemExit(f"docs/fit.md command failed: {cmd}\n{r.stderr[-3000:]}")
                text += shown(r.stdout, r.stderr)
            nxt = found[k + 1] if k + 1 < len(found) else ("", "")
            m = SNIPPET.search(nxt[1]) if nxt[0] == "text" else None
            if m:
                (out / f"{m.group(1)}.txt").write_text(text)
                written.append(m.group(1))
    return written


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "fit")
    args = ap.parse_args()
    for name in run_page(args.out):
        print(f"wrote {args.out / name}.txt")


if __name__ == "__main__":
    main()
