"""The layers of solver/ (README "Layout"): arrows only point down, and the solver needs no env layer."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SOLVER = Path(__file__).resolve().parents[1] / "solver"

# What each part of solver/ may import from solver/ (besides itself).
ALLOWED = {
    "errors": set(),
    "config": {"errors"},
    "core": {"config", "errors"},
    "flume": {"config", "errors"},
    "bodies": {"config", "errors", "core.constants", "flume"},
    "scene": {"config", "errors", "core.constants", "core.layout", "flume", "bodies"},
    "cases": {"config", "errors", "core.constants", "flume", "bodies"},
    "running": {"config", "errors", "core", "flume", "bodies", "scene", "cases"},
    "studies": {"config", "errors", "core", "flume", "bodies", "scene", "cases", "running"},
    "cli": {"config", "errors", "running"},
    "__init__": {"config", "errors", "core.simulator", "scene.build"},
}


def _part(module: str) -> str:
    return module.split(".")[0]


def _imports(path: Path):
    """Dotted names (under solver) of the solver modules a file imports."""
    rel = path.relative_to(SOLVER).with_suffix("")
    package = list(rel.parts[:-1]) if rel.name != "__init__" else list(rel.parts[:-1])
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [".".join(base + [a.name]) for a in node.names]
            elif node.module and node.module.split(".")[0] == "solver":
                names = [node.module[len("solver."):]] if node.module != "solver" else [a.name for a in node.names]
            else:
                continue
            yield from (n for n in names if n)
        elif isinstance(node, ast.Import):
            yield from (a.name[len("solver."):] for a in node.names if a.name.startswith("solver."))


def _allowed(owner: str, target: str) -> bool:
    if _part(target) == _part(owner) and owner != "__init__":
        return True
    return any(target == a or target.startswith(a + ".") for a in ALLOWED[owner])


def _owner(path: Path) -> str:
    rel = path.relative_to(SOLVER)
    return rel.parts[0].removesuffix(".py") if len(rel.parts) > 1 or rel.name != "__init__.py" else "__init__"


@pytest.mark.parametrize("path", sorted(SOLVER.rglob("*.py")), ids=lambda p: str(p.relative_to(SOLVER)))
def test_imports_point_down(path):
    owner = _owner(path)
    wrong = [t for t in _imports(path) if not _allowed(owner, t)]
    assert not wrong, f"{path.relative_to(SOLVER.parent)} ({owner}) imports {wrong}; allowed: {sorted(ALLOWED[owner])}"


def test_no_part_of_solver_imports_the_env_layer():
    code = ("import pkgutil, importlib, sys, solver\n"
            "for m in pkgutil.walk_packages(solver.__path__, 'solver.'):\n"
            "    importlib.import_module(m.name)\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('owsc_env', 'agents', 'gymnasium'))\n"
            "print(bad)\n"
            "sys.exit(1 if bad else 0)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=SOLVER.parent)
    assert r.returncode == 0, r.stdout + r.stderr
