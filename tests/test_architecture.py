"""The layering contract: atvsim.core imports nothing from the outer layers."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


# import-linter's own command, run by the interpreter that runs the tests (not a `lint-imports` found on
# PATH, which may belong to another environment and lint another installation of atvsim)
LINT_IMPORTS = "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"


def test_import_linter_contract():
    try:
        import importlinter.cli  # noqa: F401
    except ImportError:
        pytest.fail("import-linter (a test extra) is not installed in this interpreter")
    r = subprocess.run([sys.executable, "-c", LINT_IMPORTS], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "core does not import the outer layers KEPT" in r.stdout


def test_every_outer_module_is_forbidden_to_core():
    """A new outer-layer module must join the contract, or core could import it unnoticed."""
    import tomllib

    import atvsim

    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    (contract,) = [c for c in cfg["tool"]["importlinter"]["contracts"] if c["name"].startswith("core")]
    pkg = Path(atvsim.__file__).parent
    outer = {f"atvsim.{p.stem}" for p in pkg.glob("*.py") if p.stem != "__init__"}
    outer |= {f"atvsim.{p.name}" for p in pkg.iterdir() if (p / "__init__.py").exists() and p.name != "core"}
    assert outer <= set(contract["forbidden_modules"]), outer - set(contract["forbidden_modules"])


def test_package_is_typed():
    import atvsim

    assert (Path(atvsim.__file__).parent / "py.typed").exists()


#: The size rules of the project's guide: modules under 600 lines, functions under 100.
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 600, 100


def _sizes():
    import ast

    modules, functions = {}, {}
    for path in sorted((ROOT / "src" / "atvsim").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        rel = str(path.relative_to(ROOT))
        modules[rel] = text.count("\n") + (not text.endswith("\n"))
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                functions[f"{rel}:{node.lineno} {node.name}"] = node.end_lineno - node.lineno + 1
    return modules, functions


def test_modules_and_functions_stay_under_their_size_limits():
    modules, functions = _sizes()
    assert len(modules) > 50 and len(functions) > 500  # the scan found the package
    assert max(functions.values()) > 50  # and measures function bodies, not signatures
    big = {k: n for k, n in modules.items() if n > MAX_MODULE_LINES}
    long = {k: n for k, n in functions.items() if n > MAX_FUNCTION_LINES}
    assert not big, f"modules over {MAX_MODULE_LINES} lines: {big}"
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"
