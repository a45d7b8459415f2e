"""The physics is written in one place: ``laws.py``. A test that parses the package proves it."""

import ast
import pathlib

import thickflow_events

PACKAGE = pathlib.Path(thickflow_events.__file__).parent

#: The model's constants: arithmetic with any of them is physics.
CONSTANTS = {"v", "v_u", "theta_f", "k", "c", "k_theta", "vu_theta", "wall_gain"}

#: Where arithmetic with them may be written: the laws themselves, and the paper's closed forms
#: (the tests' oracle, never imported by the engine).
ALLOWED = {"laws.py", "analytic.py"}


def _constant_names(tree) -> set:
    """Names bound to a model constant anywhere in the module (``theta = model.theta_f``, ``v, k = m.v, m.k``)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign):
            pairs = []
            for target in node.targets:
                if isinstance(target, ast.Name):
                    pairs.append((target, node.value))
                elif isinstance(target, ast.Tuple) and isinstance(node.value, ast.Tuple):
                    pairs += list(zip(target.elts, node.value.elts))
            for target, value in pairs:
                if isinstance(target, ast.Name) and isinstance(value, ast.Attribute) and value.attr in CONSTANTS:
                    names.add(target.id)
    return names


def physics_outside_laws(source: str, filename: str) -> list:
    """Every arithmetic operation in ``source`` with a model constant as an operand: ``x.v``, ``m.k``, or
    a name bound to one."""
    found = []
    tree = ast.parse(source, filename)
    bound = _constant_names(tree)
    for node in ast.walk(tree):
        operands = []
        if isinstance(node, ast.BinOp):
            operands = [node.left, node.right]
        elif isinstance(node, ast.AugAssign):
            operands = [node.value]
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            operands = [node.operand]
        for op in operands:
            if (isinstance(op, ast.Attribute) and op.attr in CONSTANTS) or (
                    isinstance(op, ast.Name) and op.id in bound):
                found.append(f"{filename}:{node.lineno}: {ast.unparse(node)}")
                break
    return found


def test_no_physics_outside_laws():
    """No module but laws.py (and the oracle analytic.py) does arithmetic with v, v_u, theta_f, k or c."""
    found = []
    for path in sorted(PACKAGE.glob("*.py")):
        if path.name not in ALLOWED:
            found += physics_outside_laws(path.read_text(), path.name)
    assert not found, "physics written outside laws.py:\n" + "\n".join(found)


def test_the_scan_finds_physics_where_it_is_written():
    """The scan is not blind: it flags a formula written with the model's constants."""
    assert physics_outside_laws("s = -model.v\nx = m.k * h + m.c * t\n", "f.py") == [
        "f.py:1: -model.v", "f.py:2: m.k * h", "f.py:2: m.c * t"]
    assert physics_outside_laws("x = q + speed * t\n", "f.py") == []
    assert physics_outside_laws("theta = model.theta_f\ns = slope / theta\n", "f.py") == ["f.py:2: slope / theta"]
