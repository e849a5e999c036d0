"""House rule 1: the numpy core never imports a CAD kernel (nor mesh or plot libraries).

Checked two ways: the core modules' source holds no such import anywhere (not even
inside a function), and importing the whole package loads none of them.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import cadbertrand

HEAVY = ("OCP", "build123d", "cadquery", "trimesh", "matplotlib")
PACKAGE = Path(cadbertrand.__file__).parent
CORE = [
    "curve",
    "bspline",
    "frenet",
    "closed_form",
    "errors",
    "bertrand",
    "mate",
    "mate_fit",
    "bounds",
    "pair_check",
    "pieces",
    "combs",
    "pointwise",
    "bernstein",
    "compiled",
    "checks",
]
# modules that may reach the kernel, and only through a lazy import
ADAPTER_MODULES = {"occ", "cad", "shapes"}


def _imports(path: Path) -> list[str]:
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names.append(("." * node.level) + (node.module or ""))
    return names


@pytest.mark.parametrize("module", CORE)
def test_core_module_imports_no_kernel(module):
    for name in _imports(PACKAGE / f"{module}.py"):
        root = name.lstrip(".").split(".")[0]
        assert root not in HEAVY, (module, name)
        if name.startswith("."):
            assert root not in ADAPTER_MODULES, (module, name)


def test_the_plain_path_loads_no_kernel():
    """The CAD-aware functions take a BSplineCurve straight to the core."""
    code = (
        "import sys, cadbertrand as cb\n"
        "c = cb.load_curve('example:paper-3.10')\n"
        "cb.frenet(c, 0.5); cb.pair_at(c, 0.5, theta=0.2); cb.classify(c)\n"
        "m, _ = cb.bertrand_mate(c, 0.1, tol=1e-4); cb.check_pair(c, m)\n"
        f"heavy = [m for m in sys.modules if m.split('.')[0] in {HEAVY!r}]\n"
        "assert not heavy, heavy\n"
    )
    res = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", code], capture_output=True, text=True
    )
    assert res.returncode == 0, res.stderr


def test_importing_the_package_loads_no_kernel():
    code = (
        "import sys, cadbertrand, cadbertrand.cli\n"
        f"heavy = [m for m in sys.modules if m.split('.')[0] in {HEAVY!r}]\n"
        "assert not heavy, heavy\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
