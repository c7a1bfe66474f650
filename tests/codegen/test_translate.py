"""The restricted Python -> C translator: Python's semantics kept, the rest refused."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from frictionlab.codegen._translate import (
    Const,
    Input,
    Precision,
    StateStruct,
    TranslationError,
    Translator,
)

K_GLOBAL = 3


def rotate(a, b, c):
    # A tuple rebinding whose elements read leaves assigned before them.
    t = (a, b, c)
    t = (t[1], t[2] - t[0], t[0] * t[1])
    x, y, z = t
    return x + 2.0 * y - z


def branches(w, k):
    if w > 0.0:
        s = 1.0
    elif w < 0.0:
        s = -1.0
    else:
        return 0.0
    return pair(s, k)[1] + abs(w) ** 1.5


def pair(s, k):
    return s * k, k / s


def store(state, gain, w):
    for i in range(K_GLOBAL):
        state[i] = state[i] + gain[i] * w
    state[K_GLOBAL - 1], state[0] = state[0], state[K_GLOBAL - 1]
    return state[0]


def uses_while(w):
    while w > 1.0:
        w = w / 2.0
    return w


def uses_int_power(w):
    return w**2


def uses_chain(w):
    return 1.0 if 0.0 < w < 1.0 else 0.0


def uses_math_attribute(w):
    return np.sqrt(w)


def _compile_and_run(cc, tmp_path, c_function: str, main: str) -> list[float]:
    source = tmp_path / "t.c"
    source.write_text(
        "#include <math.h>\n#include <stdio.h>\ntypedef double frictionlab_real;\n"
        f"{c_function}\nint main(void)\n{{\n{main}\n    return 0;\n}}\n"
    )
    exe = tmp_path / "t"
    subprocess.run(
        [cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", str(exe), str(source),
         "-lm"],
        check=True,
    )  # fmt: skip
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    return [float(v) for v in out.split()]


def test_tuple_rebinding_keeps_pythons_order_of_evaluation(cc, tmp_path):
    tr = Translator(Precision("double"))
    top = tr.top_level(
        rotate, {n: Input(n) for n in "abc"}, "double f(double a, double b, double c)"
    )
    got = _compile_and_run(cc, tmp_path, tr.static_functions() + top,
                           '    printf("%.17g\\n", f(1.5, -2.25, 4.0));')  # fmt: skip
    assert got == [rotate(1.5, -2.25, 4.0)]


def test_branches_calls_tuple_results_and_pow_give_the_python_numbers(cc, tmp_path):
    tr = Translator(Precision("double"))
    top = tr.top_level(branches, {"w": Input("w"), "k": Const("K_C")}, "double f(double w)")
    points = [0.7, -1.3, 0.0]
    main = "\n".join(f'    printf("%.17g\\n", f({p!r}));' for p in points)
    got = _compile_and_run(cc, tmp_path, "#define K_C 2.5\n" + tr.static_functions() + top, main)
    assert got == [branches(p, 2.5) for p in points]


def test_a_state_struct_and_unrolled_loops(cc, tmp_path):
    tr = Translator(Precision("double"))
    fields = ("p", "q", "r")
    top = tr.top_level(
        store,
        {"state": StateStruct("s", fields), "gain": Const(("G0", "G1", "G2")), "w": Input("w")},
        "double f(struct st *s, double w)",
    )
    assert "for" not in top  # unrolled
    struct = "struct st { double p, q, r; };\n#define G0 0.5\n#define G1 -1.0\n#define G2 3.0\n"
    main = ('    struct st s = {1.0, 2.0, 4.0};\n    double F = f(&s, 0.25);\n'
            '    printf("%.17g %.17g %.17g %.17g\\n", F, s.p, s.q, s.r);')  # fmt: skip
    got = _compile_and_run(cc, tmp_path, struct + tr.static_functions() + top, main)
    state = np.array([1.0, 2.0, 4.0])
    F = store(state, (0.5, -1.0, 3.0), 0.25)
    assert got == [F, *state]


@pytest.mark.parametrize(
    ("function", "message"),
    [
        (uses_while, "the statement While"),
        (uses_int_power, "a power with an integer exponent"),
        (uses_chain, "a chained comparison"),
        (uses_math_attribute, "a call with keywords or of an attribute"),
    ],
)
def test_constructs_outside_the_subset_are_refused_with_their_line(function, message):
    with pytest.raises(TranslationError, match=rf"{function.__name__} \(line \d+.*{message}"):
        Translator(Precision("double")).top_level(function, {"w": Input("w")}, "double f(double w)")


def test_every_argument_needs_a_binding_and_precisions_are_two():
    with pytest.raises(TranslationError, match=r"arguments \['a', 'b', 'c'\] need a binding"):
        Translator(Precision("double")).top_level(rotate, {"a": Input("a")}, "double f(double a)")
    with pytest.raises(TranslationError, match="precision: double or float"):
        Precision("half")


def test_literals_read_back_exactly_in_each_precision():
    assert Precision("double").literal(0.1) == "0.1"
    assert Precision("double").literal(-2.0) == "(-2.0)"
    assert Precision("float").literal(1 / 3) == "0.33333334f"
    assert float(np.float32(0.33333334)) == float(np.float32(1 / 3))
    assert Precision("float").literal(float("inf")) == "INFINITY"
    assert Precision("double").literal(float("-inf")) == "(-HUGE_VAL)"
    with pytest.raises(TranslationError, match="NaN"):
        Precision("double").literal(float("nan"))


def _random_expression(rng, names, depth):
    """A random float expression over ``names``: + - * /, unary -, abs, ** (float
    exponent), a conditional; divisions and powers kept away from 0 and overflow, since
    plain Python raises there where numba's error model (the translator's) gives inf."""
    if depth == 0 or rng.random() < 0.2:
        if rng.random() < 0.6:
            return str(rng.choice(names))
        return repr(float(rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 10.0)))
    a = _random_expression(rng, names, depth - 1)
    b = _random_expression(rng, names, depth - 1)
    kind = rng.integers(0, 8)
    if kind == 0:
        return f"({a} + {b})"
    if kind == 1:
        return f"({a} - {b})"
    if kind == 2:
        return f"({a} * {b})"
    if kind == 3:
        return f"({a} / (abs({b}) + 0.5))"
    if kind == 4:
        return f"(-{a})"
    if kind == 5:
        return f"((abs({a}) + 0.5) ** {rng.uniform(-1.5, 1.5)!r})"
    if kind == 6:
        return f"({a} if {a} < {b} else {b})"
    return f"{a} + {b} - {a} * {b}"  # Python's own left-to-right nesting, no parentheses


def test_random_expressions_give_pythons_numbers_bit_for_bit(cc, tmp_path):
    # 40 seeded random functions of three statements each, translated, compiled into one
    # program and evaluated at 6 points: the C must print exactly Python's doubles.
    import importlib.util

    rng = np.random.default_rng(2019)
    lines = []
    for i in range(40):
        x = _random_expression(rng, ["a", "b", "c"], 3)
        y = _random_expression(rng, ["a", "b", "x"], 3)
        r = _random_expression(rng, ["x", "y", "c"], 2)
        lines += [
            f"def f{i}(a, b, c):", f"    x = {x}", f"    y = {y}",
            "    if x > y:", f"        y = {y} - x", f"    return {r}", "",
        ]  # fmt: skip
    path = tmp_path / "random_functions.py"
    path.write_text("\n".join(lines))
    spec = importlib.util.spec_from_file_location("random_functions", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    tr = Translator(Precision("double"))
    tops = [
        tr.top_level(getattr(module, f"f{i}"), {n: Input(n) for n in "abc"},
                     f"static double f{i}(double a, double b, double c)")
        for i in range(40)
    ]  # fmt: skip
    points = rng.uniform(-3.0, 3.0, size=(6, 3))
    calls = [
        f'    printf("%.17g\\n", f{i}({p[0]!r}, {p[1]!r}, {p[2]!r}));'
        for i in range(40) for p in points.tolist()
    ]  # fmt: skip
    got = _compile_and_run(cc, tmp_path, tr.static_functions() + "\n".join(tops), "\n".join(calls))
    want = [getattr(module, f"f{i}")(*p) for i in range(40) for p in points.tolist()]
    assert len(got) == len(want)
    assert all(g == w or (np.isnan(g) and np.isnan(w)) for g, w in zip(got, want, strict=True))
