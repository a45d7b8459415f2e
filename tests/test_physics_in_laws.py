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


def physics_outside_laws(source: str, filename: str) -> list:
    """Every arithmetic operation in ``source`` that has a model constant (``x.v``, ``m.k``, ...) as an operand."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        operands = []
        if isinstance(node, ast.BinOp):
            operands = [node.left, node.right]
        elif isinstance(node, ast.AugAssign):
            operands = [node.value]
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            operands = [node.operand]
        for op in operands:
            if isinstance(op, ast.Attribute) and op.attr in CONSTANTS:
                found.append(f"{filename}:{node.lineno}: {ast.unparse(node)}")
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
