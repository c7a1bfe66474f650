"""Issue 16, item 4: a generator that cannot miscompile.

* Regression tests for the two miscompiles found on the generator of issue 8: a module
  constant that shares its name with a local (``z = 7.0`` beside Dahl's ``z = s[0]``)
  and a closure variable bound to a like-named module constant.
* One test per refusal message of :mod:`frictionlab.sim._blocksource`.
* A differential test: every registered block's every role, compiled as the loop module
  has it, against the plain-Python function, on random and edge inputs, to the bit.
"""

import math
import struct
from typing import NamedTuple

import numpy as np
import pytest

import frictionlab as fl
from frictionlab._block import batch_form, block_function
from frictionlab.control import OpenLoop
from frictionlab.errors import BlockCompositionError
from frictionlab.sim._blocksource import Bundle, RoleSpec
from frictionlab.sim._codegen import bundle_source, loop_source, source_module
from frictionlab.sim.engine import loop_inputs

OWNER = "friction block"
z = 7.0  # a module constant that shares its name with the locals below
i = 3  # and one that shares its name with a comprehension variable
gain = 2.0  # and one that shares its name with a closure variable
_TABLE = [1.0, 2.0]  # a global a block function may not read


class ToyParams(NamedTuple):
    c: float
    inv_tau: float


SPEC = RoleSpec(ToyParams._fields, ("F_lag",))
SPEC_Z = RoleSpec(ToyParams._fields, ("z",))


def _source(function, spec=SPEC):
    bundle = Bundle()
    name = bundle.add(function, OWNER, spec)
    return bundle, name, "\n".join(bundle.functions)


# ----------------------------------------------------------------- the two miscompiles


@block_function
def shadowing_force(p, a, s, w, u):
    (z,) = s  # local: must not become the module constant z = 7.0
    return z, ((p.c * w - z) * p.inv_tau,)


def test_a_local_shadows_a_module_constant_of_the_same_name():
    bundle, name, text = _source(shadowing_force, SPEC_Z)
    assert bundle.constants == {}  # z = 7.0 is not copied: nothing reads it
    assert "7.0" not in text and "_c_" not in text
    module = source_module(bundle_source(bundle, cache=False))
    compiled = getattr(module, name)
    p = ToyParams(0.02, 200.0)
    assert compiled(tuple(p), (np.zeros(1),), (0.5,), 1.0, 0.0) == shadowing_force(
        p, (), (0.5,), 1.0, 0.0
    )


def test_the_dahl_case_of_the_issue_compiles_to_the_same_loop(monkeypatch):
    # Issue 16: "Append z = 7.0 at the end of friction/dahl.py ... ITAE goes from 0.0026
    # to 0.84 with no error." With scopes, the generated module is the same text.
    import frictionlab.friction.dahl as dahl

    scenario = fl.Scenario.from_dict(
        {
            "name": "dahl",
            "plant": {"J": 3.8623e-4},
            "friction": {"model": "dahl", "Fc": 0.285, "sigma0": 3.5e4},
            "controller": {"kind": "itae", "wn": 62.8},
            "reference": {"kind": "step", "amplitude": 0.01},
            "settings": {"t_end": 0.01, "dt": 1e-5},
        }
    )
    layout = loop_inputs(scenario).layout
    before = loop_source(layout)
    monkeypatch.setattr(dahl, "z", 7.0, raising=False)
    assert loop_source(layout) == before


def test_a_comprehension_variable_shadows_a_module_constant():
    @block_function
    def unrolled(p, a, s, w, u):
        return 0.0, tuple(s[i] * w for i in range(len(s)))

    bundle, _, text = _source(unrolled, RoleSpec(ToyParams._fields, ("x0", "x1", "x2")))
    assert "s[0] * w, s[1] * w, s[2] * w" in text  # not s[3] from the module's i = 3
    assert bundle.constants == {}


def _closure_force(gain):
    @block_function
    def closure_force(p, a, s, w, u):
        return gain * w, ()

    return closure_force


def test_a_closure_is_refused_naming_the_block_the_function_and_the_name():
    # Issue 16: "A closure variable is bound to a like-named constant of the generated
    # module" (the module's gain = 2.0 for the closure's 5.0).
    with pytest.raises(BlockCompositionError, match=r"friction block: .*closure_force: is a "
                       r"closure over 'gain'"):  # fmt: skip
        _source(_closure_force(5.0))


def test_the_closure_is_refused_when_the_loop_is_composed():
    import dataclasses

    from frictionlab.sim._codegen import compose

    layout = loop_inputs(fl.get_scenario("paper-coulomb-62.8-none")).layout
    layout = dataclasses.replace(layout, friction=(("force", _closure_force(5.0)),))
    with pytest.raises(BlockCompositionError, match=r"^friction block: .*closure over 'gain'"):
        compose(layout)


# ----------------------------------------------------------------- one test per refusal


@block_function
def uses_a_lambda(p, a, s, w, u):
    f = lambda x: x  # noqa: E731
    return f(w), ()


@block_function
def nested_def(p, a, s, w, u):
    def inner(x):
        return x

    return inner(w), ()


@block_function
def with_default(p, a, s, w, u=0.0):
    return w, ()


@block_function
def reads_a_list(p, a, s, w, u):
    return _TABLE[0] * w, ()


@block_function
def uses_a_module(p, a, s, w, u):
    return struct.calcsize("d") * w, ()


@block_function
def calls_print(p, a, s, w, u):
    print(w)
    return w, ()


@block_function
def reads_an_undefined_name(p, a, s, w, u):
    return undefined_name * w, ()  # noqa: F821


@block_function
def reads_an_undeclared_parameter(p, a, s, w, u):
    return p.Fc * w, ()


@block_function
def unpacks_wrong_names(p, a, s, w, u):
    (x,) = s
    return x, (w,)


@block_function
def global_statement(p, a, s, w, u):
    global gain
    return gain * w, ()


@block_function
def list_comprehension(p, a, s, w, u):
    values = [s[k] for k in range(len(s))]
    return values[0], ()


@block_function
def helper_reads_attribute(p, w):
    return p.c * w


@block_function
def calls_a_helper_by_name(p, a, s, w, u):
    return helper_reads_attribute(p, w), ()


@block_function
def unrolls_over_an_argument(p, a, s, w, u):
    return sum(w for k in range(u)), ()


@block_function
def tuple_of_a_list(p, a, s, w, u):
    return w, tuple([w, w])


def plain_function(p, a, s, w, u):
    return w, ()


@block_function
def raises(p, a, s, w, u):
    if w > 1.0:
        raise ValueError("no")
    return w, ()


@block_function
def assigns_its_parameters(p, a, s, w, u):
    p = (1.0,)
    return p[0] * w, ()


uses_a_lambda_role = block_function(lambda p, a, s, w, u: (w, ()))


REFUSALS = [
    (uses_a_lambda, r"uses_a_lambda: holds a lambda"),
    (uses_a_lambda_role, r"<lambda>: is not a plain def \(a lambda is refused\)"),
    (nested_def, r"nested_def: holds the nested definition 'inner'"),
    (with_default, r"with_default: has a default argument"),
    (reads_a_list, r"reads_a_list: reads the global '_TABLE' \(list\)"),
    (uses_a_module, r"uses_a_module: uses the module 'struct'; .* only math and numpy"),
    (calls_print, r"calls_print: calls the builtin 'print'"),
    (reads_an_undefined_name, r"reads the name 'undefined_name', which its module does not"),
    (
        reads_an_undeclared_parameter,
        r"reads p\.Fc, which the block's parameters do not "
        r"declare \(they are c, inv_tau\)",
    ),  # fmt: skip
    (unpacks_wrong_names, r"unpacks its states as \(x\), but the block declares \(F_lag\)"),
    (global_statement, r"global_statement: declares gain global or nonlocal"),
    (list_comprehension, r"holds the comprehension .*only tuple\(E for i in range\(N\)\)"),
    (calls_a_helper_by_name, r"helper_reads_attribute: reads p\.c in a helper"),
    (unrolls_over_an_argument, r"unrolls over range\(u\); the count must be an integer"),
    (tuple_of_a_list, r"holds 'tuple\(\[w, w\]\)'; tuple\(\) is allowed only as tuple\(E for"),
    (plain_function, r"'plain_function' is not marked @frictionlab\._block\.block_function"),
    (raises, r"raises: uses raise"),
    (assigns_its_parameters, r"assigns_its_parameters: assigns to its argument 'p'"),
]


@pytest.mark.parametrize(("function", "message"), REFUSALS, ids=[r[0].__name__ for r in REFUSALS])
def test_each_refusal_names_the_block_the_function_and_the_name(function, message):
    with pytest.raises(BlockCompositionError, match=message) as info:
        _source(function)
    assert str(info.value).startswith(f"{OWNER}: ")


def test_a_plain_tuple_block_read_by_name_is_refused():
    with pytest.raises(BlockCompositionError, match=r"block_params returns a plain tuple"):
        _source(shadowing_force, RoleSpec(None, ("z",)))


# ----------------------------------------------------------------- the differential test

J = 3.8623e-4  # Table 2's inertia, kg·m²
_LUGRE = {"Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018, "sigma0": 3.5e4, "sigma1": 0.1}
# One instance of every registered block, with Table 2's numbers where the block has them.
EXAMPLES = {
    ("friction", "coulomb"): {"Fc": 0.285, "Fv": 0.01},
    ("friction", "stribeck"): {"Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018},
    ("friction", "lugre"): _LUGRE,
    ("friction", "asymmetric"): {"Fc_pos": 0.3, "Fc_neg": 0.25, "Fv": 0.01, "F0": 0.02},
    ("friction", "coulomb-stick"): {"Fc": 0.285, "Fs": 0.335, "Fv": 0.01},
    ("friction", "dahl"): {"Fc": 0.285, "sigma0": 3.5e4, "alpha": 1.5},
    ("friction", "elasto-plastic"): {**_LUGRE, "z_ba": 5e-6},
    ("friction", "gms"): {
        "k": (2e4, 1e4, 5e3),
        "alpha": (0.5, 0.3, 0.2),
        "sigma": (0.1, 0.0, 0.2),
        "Fc": 0.285,
        "Fs": 0.335,
        "ws": 0.01,
        "C": 20.0,
    },  # fmt: skip
    ("friction", "karnopp"): {"Fc": 0.285, "Fs": 0.335, "dv": 1e-3, "Fv": 0.01},
    ("friction", "tanh"): {"Fc": 0.285, "Fbrk": 0.335, "w_brk": 0.01},
    ("compensator", "none"): {},
    ("compensator", "fixed"): {
        "friction": {"model": "stribeck", "Fc": 0.299, "Fs": 0.352, "ws": 0.01, "Fv": 0.018}
    },  # fmt: skip
    ("compensator", "adaptive"): {"K": 72.0, "L": 1296.0},
    ("compensator", "friedland-park"): {"k": 50.0, "mu": 1.5},
    ("compensator", "adaptive-smooth"): {"K": 72.0, "L": 1296.0, "epsilon": 0.01},
    ("compensator", "dob"): {"bandwidth": 200.0},
    ("compensator", "lugre-observer"): {"friction": {"model": "lugre", **_LUGRE}, "k": 1e-3},
    ("compensator", "multi-parameter"): {"K": 72.0, "gamma": (1296.0, 5184.0, 1296.0)},
}
CONTROLLERS = {
    "open-loop": OpenLoop(offset=0.05),"pid-prefiltered": fl.PID(Kp=3.27, Ki=68.6, Kd=0.0417),
               "pid-direct": fl.PID(Kp=3.27, Ki=68.6, Kd=0.0417, prefilter=False)}  # fmt: skip
REFERENCES = {
    "square": fl.SquareWave(amplitude=0.01, frequency=0.05),
    "step": fl.Step(amplitude=0.01, time=1e-3),
    "sine": fl.Sine(amplitude=0.01, frequency=3.0, phase=0.2),
    "sampled": fl.Sampled(t=(0.0, 1e-4, 1e-3, 1e-2, 1e-1), r=(0.0, 0.01, -0.02, 0.0, 0.03)),
    "sampled-near-uniform": fl.Sampled(t=(0.0, 1e-3, 2e-3), r=(0.0, 0.01, -0.02)),
}
TINY, HUGE = 5e-324, 1e300


def _registered():
    from frictionlab.friction.models import FRICTION_MODELS
    from frictionlab.observers.compensators import COMPENSATORS

    for role, registry in (("friction", FRICTION_MODELS), ("compensator", COMPENSATORS)):
        for name in registry:
            cls = registry.get(name)
            if cls.__module__.startswith("frictionlab."):  # not a test's toy block
                yield role, name, cls


def _blocks():
    plant = fl.Plant(J=J)
    for role, name, cls in _registered():
        block = cls(**EXAMPLES[(role, name)])
        yield f"{role}:{name}", block, block.block_params(plant), block.block_states()
    for name, block in CONTROLLERS.items():
        yield f"controller:{name}", block, block.block_params(plant), block.block_states()
    for name, block in REFERENCES.items():
        yield f"reference:{name}", block, block.block_params(), ()
    # Both compiled functions of a sampled reference, by its samples (a log's: uniform).
    assert REFERENCES["sampled"].kernel.functions["value"] == "sampled_value"
    assert REFERENCES["sampled-near-uniform"].kernel.functions["value"] == (
        "sampled_value_near_uniform"
    )


def test_every_registered_block_has_an_example():
    missing = [(role, name) for role, name, _ in _registered() if (role, name) not in EXAMPLES]
    assert not missing, f"add an example instance for {missing}"


def _edges(params) -> list[float]:
    """0, ±tiny, ±huge, and each side of every threshold the parameters set."""
    values = [0.0, -0.0, TINY, -TINY, 1e-300, -1e-300, 1e-12, -1e-12, HUGE, -HUGE, 1.0, -1.0]
    for v in params:
        for x in (v, -v, 1.0 / v if v else 0.0):
            if math.isfinite(x) and x != 0.0:
                values += [x, float(np.nextafter(x, math.inf)), float(np.nextafter(x, -math.inf))]
    return values


def _bits(value) -> tuple:
    """A result as bit patterns (every NaN alike), flattened."""
    flat = []

    def walk(v):
        if isinstance(v, tuple):
            for x in v:
                walk(x)
        else:
            x = float(v)
            flat.append("nan" if math.isnan(x) else struct.pack("<d", x))

    walk(value)
    return tuple(flat)


def _arguments(role: str, params, arrays, states, rng, edges, n_switch=0):
    """A list of argument tuples for ``role``, random and on the edges (``n_switch``: the
    block's switching functions, whose index a ``jump`` takes)."""
    n = len(states)
    def pick():
        if rng.random() < 0.5:
            return edges[rng.integers(len(edges))]
        return float(rng.normal(0.0, 10.0 ** rng.uniform(-6, 2)))

    draws = []
    for k in range(160):
        s = tuple(pick() if k % 4 == 0 else float(rng.normal(0, 10.0 ** rng.uniform(-7, 1)))
                  for _ in range(n))  # fmt: skip
        w, u, e, t = pick(), pick(), pick(), abs(pick())
        signature = {
            "force": (params, arrays, s, w, u),
            "stick": (params,),
            "output": (params, arrays, s, w),
            "derivative": (params, arrays, s, w, u, e),
            "estimate": (params, arrays, s, w),
            "velocity": (params, arrays, s),
            "value": (params, arrays, t, t),
            "next_jump": (params, arrays, t),
            "control": (params, s, w, u, e, pick()),
            "error": (params, s, w, e),
            "switch": (params, arrays, s, w),
            "jump": (params, arrays, s, w, int(rng.integers(max(n_switch, 1)))),
        }[role]
        draws.append(signature)
    return draws


def _batch_twin(function):
    """``function`` as the batch kernel runs it, in plain Python: its batch form, with
    every helper it calls swapped for its batch form too (the helpers are looked up in
    the function's module at call time, so the twin is a copy with those names swapped)."""
    import types

    own = batch_form(function)
    called = {name: own.__globals__[name] for name in own.__code__.co_names
              if name in own.__globals__}  # fmt: skip
    swapped = {name: batch_form(value) for name, value in called.items()
               if batch_form(value) is not value}  # fmt: skip
    if not swapped:
        return own
    names = dict(own.__globals__, **swapped)
    return types.FunctionType(own.__code__, names, own.__name__)


@pytest.mark.parametrize("case", list(_blocks()), ids=lambda c: c[0])
def test_every_role_compiled_is_its_python_twin_to_the_bit(case):
    # Compiled without fastmath's contraction (fastmath=False, error_model "numpy"), so
    # the claim is bit-identity: the generator's rewrites (names by scope, p.Fc -> p[i],
    # the unrolled tuple and sum) change no operation. The loop itself compiles with
    # "contract" too, which may fuse a multiply-add (1 rounding instead of 2); that is
    # covered by the parity test (12 paper scenarios to 1e-9, tests/sim/test_v010_parity.py).
    # The batch kernel's copy (every function as its batch form, _block.batch_form: LuGre's
    # force, the LuGre observer's bristle rate) is compiled and compared the same way,
    # against the batch forms' own plain-Python twins.
    label, block, params, states = case
    spec = RoleSpec(getattr(params, "_fields", None), tuple(s.name for s in states))
    bundle, batch = Bundle(), Bundle(batch=True)
    functions, names, modules = {}, {}, {}
    for role in sorted(block.kernel.roles):
        function = block.kernel.function(role)
        functions[role] = function
        names[role] = (bundle, bundle.add(function, label, spec))
        if _batch_twin(function) is not function:
            functions[f"{role} (batch form)"] = _batch_twin(function)
            names[f"{role} (batch form)"] = (batch, batch.add(function, label, spec))
    for b in (bundle, batch):
        modules[id(b)] = source_module(bundle_source(b, fastmath=False)) if b.functions else None
    given = block.block_arrays() if hasattr(block, "block_arrays") else ()
    arrays = tuple(np.array(a, dtype=float) for a in given) or (np.zeros(1),)
    plain = tuple(float(v) for v in params) or (0.0,)
    rng = np.random.default_rng(16)
    edges = _edges(plain)
    n_switch = 0
    if block.kernel.has("switch"):
        n_switch = len(block.kernel.function("switch")(params, arrays, (0.0,) * len(states), 0.0))
    for key, (owner, name) in names.items():
        compiled = getattr(modules[id(owner)], name)
        python = functions[key]
        role = key.removesuffix(" (batch form)")
        compared = 0
        for args in _arguments(role, params, arrays, states, rng, edges, n_switch):
            try:
                with np.errstate(all="ignore"):
                    expected = python(*args)
            except (ArithmeticError, ValueError):
                continue  # Python raises (0.0 ** -1, exp(1000)); numba returns inf/nan
            got = compiled(plain, *args[1:]) if args else compiled()
            assert _bits(got) == _bits(expected), (label, key, args)
            compared += 1
        assert compared >= 80, (label, key, compared)  # of 160 draws


def test_a_batch_form_must_itself_be_a_block_function():
    def plain(p, a, s, w, u):
        return 0.0, ()

    with pytest.raises(BlockCompositionError, match="its batch form must itself be"):
        block_function(batch=plain)(plain)
