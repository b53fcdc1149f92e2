"""docs/answers.md: each answer is a command, run here as a reader types it, and its output."""

from __future__ import annotations

from generate import Output, Workspace, console, section

#: (snippet name, the commands, one per line, run in a fresh folder holding examples/). The grade-limit and
#: lane-change answers are written by the sections of docs/maneuvers.md, from the same runs.
ANSWERS = (
    ("answers-drawbar", "atvsim drawbar --vehicle bv206-class --soil dry-sand --slip 0.1:0.3:3"),
    ("answers-radius", "atvsim steady --vehicle bv206-class --soil dry-sand --alpha 0.4 --speed 1 | cut -d, -f1-9"),
    ("answers-linear", "atvsim stability --vehicle paper-fig5 --terrain firm --speed 1"),
    ("answers-fmu", "atvsim fmu export examples/lane-change-servo.toml --out atv.fmu\n"
                    "python -m fmpy simulate atv.fmu --stop-time 6 --output-interval 0.1 --start-values alpha_ref 0.3 "
                    "--output-variables x1 y1 alpha R1 --output-file out.csv\n"
                    "tail -n 3 out.csv"),
    # (docs/interop.md has the FMPy Python API beside atvsim.simulate; issue 25 item 3: the FMPy command line
    # aborted at exit after writing its output, so this answer fails until that is fixed)
)


def _answer(out: Output, ws: Workspace, name: str, commands: str) -> None:
    parts = []
    for cmd in commands.splitlines():
        parts.append(console(cmd, ws.shown(cmd)).removeprefix("```console\n").removesuffix("\n```"))
    out.snippet(name, "```console\n" + "\n".join(parts) + "\n```")


def _register(name: str, commands: str) -> None:
    def run(out: Output, ws: Workspace) -> None:
        _answer(out, ws, name, commands)
    run.__doc__ = commands
    section(name.replace("answers-", "answers."), ("answers.md",))(run)


for _name, _commands in ANSWERS:
    _register(_name, _commands)
