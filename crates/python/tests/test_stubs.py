"""The type stubs that ship with the package describe what the module has."""

import ast
from pathlib import Path

import mobman


def stub():
    path = Path(mobman.__file__).with_name("__init__.pyi")
    assert path.exists(), "the stubs are not installed"
    assert path.with_name("py.typed").exists()
    return ast.parse(path.read_text())


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_the_stubs_name_every_public_function_class_and_member():
    tree = stub()
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    assert functions | set(classes) == set(mobman.__all__)
    for name, node in classes.items():
        members = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
        assert public(members) == public(dir(getattr(mobman, name))), name
