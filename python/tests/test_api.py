"""The public API: every name documented, and the type stubs list exactly what the module has."""

import ast
import inspect
import pathlib

import stigmergy
from stigmergy import _stigmergy

STUB = pathlib.Path(stigmergy.__file__).with_name("_stigmergy.pyi")
# The pure-Python part of the package (sweep, calibrate) is annotated in its own source, its own stub.
PYTHON_SOURCES = [pathlib.Path(stigmergy.__file__).with_name(name) for name in ("_sweep.py", "_calibrate.py")]
PROTOCOLS = {"RobotController", "BatchController"}  # typing-only: the stubs' names for the controller shapes


def public_members(cls):
    return [name for name, _ in inspect.getmembers(cls) if not name.startswith("_")]


def test_every_public_name_has_a_docstring():
    missing = []
    for name in stigmergy.__all__:
        obj = getattr(stigmergy, name)
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException) and obj is not stigmergy.Motion:
            for member in public_members(obj):
                if not (getattr(obj, member).__doc__ or "").strip():
                    missing.append(f"{name}.{member}")
    assert not missing, missing


def test_the_stubs_list_the_modules_names():
    body = [n for path in [STUB, *PYTHON_SOURCES] for n in ast.parse(path.read_text()).body]
    classes = {n.name: n for n in body if isinstance(n, ast.ClassDef)}
    functions = {n.name for n in body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")}
    assert set(classes) - PROTOCOLS | functions == set(stigmergy.__all__)
    for name, node in classes.items():
        if name in PROTOCOLS or issubclass(getattr(stigmergy, name), BaseException):
            continue
        stubbed = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
            n.target.id for n in node.body if isinstance(n, ast.AnnAssign)} | {
            t.id for n in node.body if isinstance(n, ast.Assign) for t in n.targets}
        actual = set(public_members(getattr(stigmergy, name)))
        if name == "Motion":
            actual = set(stigmergy.Motion.__members__)
        assert actual <= stubbed, (name, actual - stubbed)
    assert _stigmergy.Simulation is stigmergy.Simulation
