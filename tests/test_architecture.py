"""The package's shape, as docs/architecture.md states it: layers, no import cycle, heavy libraries in one place.

Static: every ``import`` of a ``simulator`` module (module level or inside a
function; ``if TYPE_CHECKING:`` blocks excluded) is read from the source. A
module may import its own layer and the layers below it (:data:`LAYERS`, lowest
first), never one above; the module-level import graph has no cycle; numba,
h5py and matplotlib are imported only where the architecture says; a command
of the command line never imports another command.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "simulator"

#: Layers from the bottom up. A module's layer is its subpackage (or its name for a top-level module).
LAYERS = ["errors", "interrupts", "model", "track", "signals", "engine", "io", "scenario", "analysis", "workflows", "plotting",
          "cli"]
#: The package's front door and ``python -m simulator`` may import anything.
EXEMPT = {"simulator", "simulator.__main__"}
#: Where the heavy libraries may be imported.
ALLOWED = {
    "numba": {"simulator.engine._kernels", "simulator.engine._generic_kernels", "simulator.engine._vehicle_kernels",
              "simulator.track._kernels",
              "simulator.signals._kernels"},
    "h5py": {m for m in ()},  # filled below: every module of simulator.io
    "matplotlib": {"simulator.plotting"},
}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PKG.rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()
ALLOWED["h5py"] = {m for m in MODULES if m.startswith("simulator.io.")}


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def _imports(path: Path) -> list[tuple[str, bool]]:
    """(imported module, at module level) for every import outside ``if TYPE_CHECKING:``."""
    tree = ast.parse(path.read_text())
    found: list[tuple[str, bool]] = []

    def visit(node, top: bool):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            if isinstance(child, ast.Import):
                found.extend((a.name, top) for a in child.names)
            elif isinstance(child, ast.ImportFrom) and child.module and child.level == 0:
                found.append((child.module, top))
                found.extend((f"{child.module}.{a.name}", top) for a in child.names)
            inner = top and not isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            visit(child, inner)

    visit(tree, True)
    return found


def _internal(name: str) -> str | None:
    """The simulator module an import name refers to (longest existing prefix), or None."""
    if not name.startswith("simulator"):
        return None
    parts = name.split(".")
    while parts:
        cand = ".".join(parts)
        if cand in MODULES:
            return cand
        parts.pop()
    return None


def test_every_module_has_a_layer():
    for m in MODULES:
        if m in EXEMPT:
            continue
        assert _layer(m) in LAYERS, f"{m}: layer {_layer(m)!r} is not in LAYERS"


def test_no_module_imports_a_layer_above_it():
    bad = []
    for m, path in MODULES.items():
        if m in EXEMPT:
            continue
        mine = LAYERS.index(_layer(m))
        for name, _ in _imports(path):
            target = _internal(name)
            if target is None or target in EXEMPT:
                continue
            if LAYERS.index(_layer(target)) > mine:
                bad.append(f"{m} ({_layer(m)}) imports {target} ({_layer(target)})")
    assert not bad, "\n".join(sorted(set(bad)))


def test_module_level_imports_have_no_cycle():
    graph = {m: {t for n, top in _imports(p) if top and (t := _internal(n)) and t != m} for m, p in MODULES.items()}
    # A package's __init__ importing its own submodule is not a cycle of concepts; keep only real edges.
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(u):
        state[u] = 1
        stack.append(u)
        for v in graph.get(u, ()):
            if state.get(v) == 1:
                raise AssertionError("import cycle: " + " -> ".join(stack[stack.index(v):] + [v]))
            if v not in state:
                dfs(v)
        stack.pop()
        state[u] = 2

    for m in graph:
        if m not in state:
            dfs(m)


@pytest.mark.parametrize("lib", sorted(ALLOWED))
def test_heavy_libraries_in_one_place(lib):
    users = {m for m, p in MODULES.items() for n, _ in _imports(p) if n == lib or n.startswith(lib + ".")}
    assert users <= ALLOWED[lib], f"{lib} imported by {sorted(users - ALLOWED[lib])}"
    assert users, f"nothing imports {lib}: the check would be vacuous"


def test_commands_do_not_import_each_other():
    shared = {"simulator.cli", "simulator.cli.common", "simulator.cli.distributed_options"}
    for m, p in MODULES.items():
        if not m.startswith("simulator.cli.") or m in shared:
            continue
        for n, _ in _imports(p):
            t = _internal(n)
            if t and t.startswith("simulator.cli") and t not in shared and t != m:
                raise AssertionError(f"{m} imports the command {t}")


def test_the_checks_see_a_violation(tmp_path):
    # The layer rule must fail on a wrong import: analyse a fake module of the model layer
    # that imports the engine.
    fake = tmp_path / "fake.py"
    fake.write_text("from simulator.engine.ensemble import run_ensemble\n")
    targets = [_internal(n) for n, _ in _imports(fake)]
    assert "simulator.engine.ensemble" in targets
    assert LAYERS.index(_layer("simulator.engine.ensemble")) > LAYERS.index("model")


def test_import_simulator_and_help_stay_light():
    # `import simulator` and the parser must not load numba, h5py, matplotlib or scipy
    # (they cost seconds at start-up); checked in a fresh interpreter.
    code = ("import sys, simulator, simulator.cli; simulator.cli.build_parser(); "
            "print(','.join(m for m in ('numba', 'h5py', 'matplotlib', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ""
