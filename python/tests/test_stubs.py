"""The type stubs name what the compiled module has, and every public function has a docstring."""

import ast
import pathlib

import volcast
from volcast import _volcast

STUB = pathlib.Path(__file__).resolve().parents[1] / "volcast" / "_volcast.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    members.add(item.target.id)
            names[node.name] = members
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = set()
    return names


def public(obj):
    """Public names of a module or class, or of a set of stub names."""
    names = obj if isinstance(obj, set) else dir(obj)
    return {n for n in names if not n.startswith("_")}


def test_stubs_match_the_module():
    stubs = stub_names()
    assert public(_volcast) == set(stubs), "module names differ from _volcast.pyi"
    for cls in (n for n in stubs if isinstance(getattr(_volcast, n), type)):
        stubbed = public(stubs[cls])
        assert public(getattr(_volcast, cls)) == stubbed, f"{cls}: members differ from the stub"


def test_docstrings():
    for name in public(_volcast):
        obj = getattr(_volcast, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, f"{name} has no docstring"
    assert "bit for bit" in volcast.Renderer.render.__doc__
    assert volcast.turntable.__doc__
