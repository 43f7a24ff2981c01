"""The stub ``busdyn/_core.pyi`` is the typed contract: every public name in it exists at run
time and the reverse, at module and class level, and the signatures (parameter names, kinds,
defaults; static methods; properties) match the extension's real ones."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path
from typing import Any

import pytest

import busdyn
from busdyn import _core

PACKAGE = Path(busdyn.__file__).resolve().parent
STUB = PACKAGE / "_core.pyi"
TREE = ast.parse(STUB.read_text())


def public(name: str) -> bool:
    return not name.startswith("_")


def stub_module_names() -> dict[str, ast.AST]:
    out: dict[str, ast.AST] = {}
    for node in TREE.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out.setdefault(node.name, node)  # first of a set of overloads
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
    return out


STUB_NAMES = stub_module_names()
STUB_CLASSES = {n: c for n, c in STUB_NAMES.items() if isinstance(c, ast.ClassDef)}


def decorators(fn: ast.FunctionDef) -> set[str]:
    return {d.id for d in fn.decorator_list if isinstance(d, ast.Name)}


def class_members(cls: ast.ClassDef) -> dict[str, ast.AST]:
    out: dict[str, ast.AST] = {}
    for node in cls.body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, node)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
    return out


def stub_signature(fn: ast.FunctionDef, drop_self: bool) -> list[tuple[str, str, Any]]:
    """(name, kind, default) of every parameter, in order; default `inspect._empty` if none."""
    a = fn.args
    params: list[tuple[str, str, Any]] = []
    positional = [*a.posonlyargs, *a.args]
    defaults: list[Any] = [inspect.Parameter.empty] * (len(positional) - len(a.defaults))
    defaults += [ast.literal_eval(d) for d in a.defaults]
    for i, (arg, d) in enumerate(zip(positional, defaults)):
        kind = "POSITIONAL_ONLY" if i < len(a.posonlyargs) else "POSITIONAL_OR_KEYWORD"
        params.append((arg.arg, kind, d))
    if a.vararg:
        params.append((a.vararg.arg, "VAR_POSITIONAL", inspect.Parameter.empty))
    for arg, kd in zip(a.kwonlyargs, a.kw_defaults):
        d = inspect.Parameter.empty if kd is None else ast.literal_eval(kd)
        params.append((arg.arg, "KEYWORD_ONLY", d))
    if a.kwarg:
        params.append((a.kwarg.arg, "VAR_KEYWORD", inspect.Parameter.empty))
    if drop_self:
        assert params and params[0][0] == "self", fn.name
        params = params[1:]
    return params


def runtime_signature(obj: Any, drop_self: bool) -> list[tuple[str, str, Any]]:
    params = list(inspect.signature(obj).parameters.values())
    if drop_self:
        assert params and params[0].name == "self"
        params = params[1:]
    return [(p.name, p.kind.name, p.default) for p in params]


def test_stub_and_package_files_are_installed() -> None:
    assert STUB.is_file()
    assert (PACKAGE / "py.typed").is_file()


def test_module_names_match_both_ways() -> None:
    runtime = {n for n in dir(_core) if public(n)}
    stub = {n for n in STUB_NAMES if public(n)}
    assert stub - runtime == set(), "in the stub but not in busdyn._core"
    assert runtime - stub == set(), "in busdyn._core but not in the stub"
    assert "__version__" in STUB_NAMES and isinstance(_core.__version__, str)


def test_package_reexports_exactly_the_extension_api() -> None:
    expected = sorted({n for n in STUB_NAMES if public(n)} | {"__version__"})
    assert sorted(busdyn.__all__) == expected
    for name in busdyn.__all__:
        assert getattr(busdyn, name) is getattr(_core, name), name


@pytest.mark.parametrize(
    "name", sorted(n for n, node in STUB_NAMES.items() if isinstance(node, ast.FunctionDef))
)
def test_function_signatures_match(name: str) -> None:
    node = STUB_NAMES[name]
    assert isinstance(node, ast.FunctionDef)
    assert runtime_signature(getattr(_core, name), False) == stub_signature(node, False)


@pytest.mark.parametrize("cls_name", sorted(STUB_CLASSES))
def test_class_members_match_both_ways(cls_name: str) -> None:
    cls = getattr(_core, cls_name)
    stub = class_members(STUB_CLASSES[cls_name])
    runtime = {n for n in vars(cls) if public(n)}
    declared = {n for n in stub if public(n)}
    # Params' parameters are dynamic attributes (looked up by name), declared as annotations.
    dynamic = {
        n for n, node in stub.items() if isinstance(node, ast.AnnAssign) and n not in runtime
    }
    if cls_name == "Params":
        assert dynamic == set(busdyn.Params.names())
        instance = busdyn.Params()
        assert all(isinstance(getattr(instance, n), float) for n in dynamic)
    else:
        assert dynamic == set()
    assert declared - dynamic - runtime == set(), "in the stub but not at run time"
    assert runtime - declared == set(), "at run time but not in the stub"
    for dunder in (n for n in stub if n.startswith("__") and n != "__init__"):
        assert hasattr(cls, dunder), dunder


@pytest.mark.parametrize("cls_name", sorted(STUB_CLASSES))
def test_method_signatures_and_kinds_match(cls_name: str) -> None:
    cls = getattr(_core, cls_name)
    for name, node in class_members(STUB_CLASSES[cls_name]).items():
        if not isinstance(node, ast.FunctionDef):
            continue
        deco = decorators(node)
        if name == "__init__":
            assert runtime_signature(cls, False) == stub_signature(node, True), cls_name
            continue
        if name.startswith("__"):
            continue
        raw = vars(cls)[name]
        if "property" in deco:
            assert inspect.isgetsetdescriptor(raw), f"{cls_name}.{name} is not a property"
            assert stub_signature(node, True) == [], f"{cls_name}.{name} takes arguments"
        elif "staticmethod" in deco:
            assert isinstance(raw, staticmethod), f"{cls_name}.{name} is not static"
            assert runtime_signature(getattr(cls, name), False) == stub_signature(node, False)
        else:
            assert inspect.ismethoddescriptor(raw), f"{cls_name}.{name} is not a method"
            assert runtime_signature(raw, True) == stub_signature(node, True), name


def test_classes_without_a_stub_constructor_cannot_be_built_directly() -> None:
    for cls_name, node in STUB_CLASSES.items():
        if cls_name == "BusdynError" or "__init__" in class_members(node):
            continue
        with pytest.raises(TypeError):
            getattr(_core, cls_name)()
