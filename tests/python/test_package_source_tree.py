"""The package in the source tree (src/python/semsafe, no extension built there): its pure-Python
parts import, and the extension's names say where the extension is instead of failing obscurely."""

import pathlib
import subprocess
import sys

SOURCE = pathlib.Path(__file__).resolve().parents[2] / "src" / "python"


def run(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={"PYTHONPATH": str(SOURCE)})


def test_the_package_imports_without_the_extension():
    assert run("import semsafe").returncode == 0


def test_an_extension_name_without_the_extension_is_an_import_error_saying_so():
    r = run("import semsafe; semsafe.SafetyFilter")
    assert r.returncode != 0
    assert "ImportError: semsafe.SafetyFilter needs the compiled extension semsafe._semsafe" in r.stderr
