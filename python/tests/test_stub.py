"""The stub (__init__.pyi) and the docstrings against the package at run time, and the
package's names and defaults against the command line."""

from __future__ import annotations

import ast
import inspect
import re
import subprocess
from pathlib import Path

import pytest
import sphmoments

STUB = Path(sphmoments.__file__).with_name("__init__.pyi")
PUBLIC = ["classify", "generate", "kernels", "moments", "read", "read_pysph", "write"]


def stub_functions():
    tree = ast.parse(STUB.read_text())
    return {f.name: f for f in tree.body if isinstance(f, ast.FunctionDef)}


def stub_parameters(f: ast.FunctionDef):
    """(name, kind, default) of each parameter, defaults as Python values."""
    a = f.args
    out = []
    positional = a.posonlyargs + a.args
    pdefaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    for arg, d in zip(positional, pdefaults):
        out.append((arg.arg, "positional",
                    inspect.Parameter.empty if d is None else ast.literal_eval(d)))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "keyword",
                    inspect.Parameter.empty if d is None else ast.literal_eval(d)))
    return out


def runtime_parameters(fn):
    out = []
    for p in inspect.signature(fn).parameters.values():
        kind = "keyword" if p.kind == p.KEYWORD_ONLY else "positional"
        default = p.default
        if isinstance(default, list):  # pyo3 shows a default `()` of a sequence as written
            default = tuple(default)
        out.append((p.name, kind, default))
    return out


def test_every_public_function_is_in_the_stub():
    assert set(PUBLIC) <= set(stub_functions())
    assert set(PUBLIC) <= set(sphmoments.__all__)


@pytest.mark.parametrize("name", PUBLIC)
def test_stub_signature_equals_runtime(name):
    stub = stub_parameters(stub_functions()[name])
    runtime = runtime_parameters(getattr(sphmoments, name))
    assert stub == runtime


@pytest.mark.parametrize("name", PUBLIC)
def test_numpydoc_docstrings(name):
    doc = inspect.getdoc(getattr(sphmoments, name))
    assert doc, name
    for section in ("Parameters", "Returns"):
        assert re.search(rf"^{section}\n-+$", doc, re.M), f"{name}: no {section} section"
    params = [p for p, _, _ in runtime_parameters(getattr(sphmoments, name))]
    described = set(re.findall(r"^(\w+(?:, \w+)*) :", doc, re.M))
    described = {n for group in described for n in group.split(", ")}
    assert set(params) <= described, f"{name}: undocumented {set(params) - described}"


def test_names_and_defaults_equal_the_command_line(cli):
    assert sphmoments.KERNELS == sphmoments.kernels()["kernel"]
    text = cli("kernels").stdout
    for k in sphmoments.KERNELS:
        assert k in text
    gen = cli("generate", "--help").stdout
    assert re.findall(r"^\s+- (\w+):", gen, re.M) == sphmoments.ARRANGEMENTS
    help_ = cli("classify", "--help").stdout
    flags = {"surface_drop": "surface-drop", "lambda_candidate": "lambda-candidate",
             "lambda_isolated": "lambda-isolated", "resolution_drop": "resolution-drop",
             "coarsen_margin": "coarsen-margin"}
    assert set(sphmoments.CLASSIFY_DEFAULTS) == set(flags)
    for name, flag in flags.items():
        block = help_[help_.index("--" + flag):]
        default = float(re.search(r"\[default: ([^\]]+)\]", block).group(1))
        assert sphmoments.CLASSIFY_DEFAULTS[name] == default, name
    methods = re.search(r"--surface-method.*?\[default: (\w+)\]", help_, re.S).group(1)
    assert methods == sphmoments.SURFACE_METHODS[0]


def test_version_is_the_workspace_version():
    cargo = (Path(__file__).resolve().parents[2] / "Cargo.toml").read_text()
    block = cargo[cargo.index("[workspace.package]"):]
    version = re.search(r'^version = "([^"]+)"', block, re.M).group(1)
    assert sphmoments.__version__ == version
    try:
        from importlib.metadata import version as installed
        assert installed("sphmoments") == version
    except ImportError:  # pragma: no cover
        pass


def test_paraview_plugin_takes_names_from_the_package():
    from sphmoments import paraview

    src = Path(paraview.plugin_path()).read_text()
    assert "paraview_plugin_version = sphmoments.__version__" in src
    modules = sorted(Path(paraview.plugin_dir()).glob("**/*.py"))
    assert {m.name for m in modules} >= {"sphmoments_filters.py", "names.py", "properties.py",
                                          "vtk_data.py"}
    # ParaView loads every .py file of a PV_PLUGIN_PATH directory: only the plugin file there
    assert sorted(m.name for m in Path(paraview.plugin_dir()).glob("*.py")) == [
        "__init__.py", "sphmoments_filters.py"]
    for module in modules:
        text = module.read_text()
        assert len(text.splitlines()) < 500, f"{module.name} is long"
        for literal in ('"wendland-c2"', "0.2,", '"volumetricmeasure"'):
            assert literal not in text, f"{module.name} repeats {literal}"


def test_plugin_modules_import_without_paraview():
    # names.py is plain Python; vtk_data.py needs VTK's Python modules only (not ParaView)
    from sphmoments.paraview.plugin import names

    assert names.KERNELS == tuple(sphmoments.KERNELS)
    assert names.KERNELS[names.DEFAULT_KERNEL] == "wendland-c2"
    pytest.importorskip("vtkmodules")
    from sphmoments.paraview.plugin import vtk_data

    out = vtk_data.columns({"id": [0], "x": [1.0], "n_h": [3]})  # without id and coordinates
    assert list(out) == ["n_h"] and out["n_h"].tolist() == [3]
