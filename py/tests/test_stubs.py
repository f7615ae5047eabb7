"""The stub `_adcs.pyi` matches the built module (mypy.stubtest), every facade name resolves, and the
package is typed (py.typed shipped)."""

import importlib
import importlib.resources
import subprocess
import sys

import pytest

import adcs


def test_stubtest_clean():
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "adcs._adcs"],
        capture_output=True,
        text=True,
    )
    # Strict: a public name of the module missing from the stub, a stub name missing from the module,
    # or a parameter mismatch with the runtime __text_signature__ fails.
    assert r.returncode == 0, r.stdout + r.stderr


def test_every_public_extension_name_is_in_the_stub():
    # Independent of stubtest: compare the names.
    import ast

    src = importlib.resources.files("adcs").joinpath("_adcs.pyi").read_text()
    tree = ast.parse(src)
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    public = {n for n in dir(adcs._adcs) if not n.startswith("_")} | {"__version__"}
    assert public - declared == set()


def test_py_typed_is_shipped():
    assert importlib.resources.files("adcs").joinpath("py.typed").is_file()


@pytest.mark.parametrize("mod", ["quat", "propagate", "dcm", "angles_seed_a", "angles_seed_b", "vector"])
def test_facade_all_resolves(mod):
    m = importlib.import_module(f"adcs.math.{mod}")
    for name in m.__all__:
        assert callable(getattr(m, name)) or isinstance(getattr(m, name), type), name
    assert getattr(adcs, mod) is m


def test_import_does_not_need_matplotlib():
    code = "import sys, adcs; assert 'matplotlib' not in sys.modules; print(adcs.__version__)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == adcs.__version__


def test_package_type_checks_strict():
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "-p", "adcs"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr
