"""The generated files: dependency-free C (no heap, no globals), the interface, the CLI."""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab._params import ParameterError
from frictionlab.cli import app
from frictionlab.codegen import generate_observer_c, observer_from_gains, write_observer_c
from frictionlab.observers import StreamingAdaptiveObserver

CASES = ["adaptive", "multi-parameter", "friedland-park-mu2"]
# What a dependency-free observer may link against: the C library's maths.
LIBM = {"fabs", "fabsf", "pow", "powf"}


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("case", CASES)
def test_the_observer_object_has_no_globals_no_heap_and_needs_only_libm(
    cc, tools, tmp_path, case, precision
):
    generated = generate_observer_c(tools.make_observer(case), precision)
    generated.write_into(tmp_path)
    obj = tmp_path / "observer.o"
    subprocess.run(
        [cc, "-std=c99", "-O0", "-c", "-o", str(obj), str(tmp_path / "frictionlab_observer.c")],
        check=True,
    )
    symbols = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
    kinds = {}
    for line in symbols.splitlines():
        *_, kind, name = line.split()
        kinds[name] = kind
    # No data: B/b (bss), D/d (data), R/r (read-only data), C (common), G/g, S/s (small).
    data = {n: k for n, k in kinds.items() if k in "BbDdRrCGgSs" and not n.startswith(".")}
    assert data == {}
    undefined = {n for n, k in kinds.items() if k == "U"}
    assert undefined <= LIBM
    exported = {n for n, k in kinds.items() if k == "T"}
    assert exported == {
        "frictionlab_observer_init", "frictionlab_observer_reset",
        "frictionlab_observer_step", "frictionlab_observer_sample_ok",
    }  # fmt: skip
    source = generated.files["frictionlab_observer.c"]
    heap_or_static_data = r"\b(malloc|calloc|realloc|free|static\s+(?!void|int|frictionlab_real)\w)"
    assert not re.search(heap_or_static_data, source)


def test_the_c_is_translated_from_the_kernel_source_not_written_by_hand():
    files = generate_observer_c(observer_from_gains(
        "adaptive", J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)).files  # fmt: skip
    source = files["frictionlab_observer.c"]
    for name in ("multi_parameter_update", "regressors", "regressor_friction", "_multi_sample"):
        assert re.search(rf"/\* frictionlab\.observers\.\w+\.{name} \*/", source)
    # The gains are macros with the exact double values (repr round trips).
    header = files["frictionlab_observer.h"]
    assert "#define FRICTIONLAB_GAMMA_COULOMB 1296.0 " in header
    assert f"#define FRICTIONLAB_INV_J {1 / 3.8623e-4!r} " in header
    assert "#define FRICTIONLAB_TS 0.001 " in header


def test_float_macros_hold_the_float_rounding_of_the_values():
    obs = StreamingAdaptiveObserver(J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)
    header = generate_observer_c(obs, "float").files["frictionlab_observer.h"]
    # float32(1e-3) = 0.0010000000474974513, whose shortest float repr is 0.001.
    assert "#define FRICTIONLAB_TS 0.001f " in header
    assert "#define FRICTIONLAB_SPEED_LIMIT INFINITY " in header
    assert "typedef float frictionlab_real;" in header


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (dict(observer="adaptive", K=72.0, L=5e6, Ts=1e-3), r"L·Ts² = 5 exceeds 4.*L <= 4e\+06"),
        (dict(observer="adaptive", K=2500.0, L=1296.0, Ts=1e-3),
         r"K·Ts = 2.5 exceeds 2.*K <= 2000"),
        (dict(observer="friedland-park", k=3000.0, Ts=1e-3), r"k·Ts = 3 exceeds 2.*k <= 2000"),
        (
            dict(observer="multi-parameter", K=72.0, gamma={"coulomb": 3e6, "offset": 2e6},
                 terms=("coulomb", "offset"), Ts=1e-3),
            r"gamma\[coulomb\] \+ gamma\[offset\]\)·Ts² = 5 exceeds 4",
        ),
        (dict(observer="adaptive", K=72.0, L=1296.0, Ts=0.0), r"Ts.*greater than 0"),
        (dict(observer="adaptive", K=72.0, Ts=1e-3), r"L: the adaptive observer needs L"),
        (dict(observer="adaptive", K=72.0, L=1.0, k=2.0, Ts=1e-3),
         r"k: the adaptive observer takes no k"),
        (dict(observer="lugre", K=72.0, Ts=1e-3), r"observer: one of adaptive, friedland-park"),
        (
            dict(observer="multi-parameter", K=72.0, gamma={"coulomb": 1.0}, Ts=1e-3,
                 terms=("coulomb", "viscous")),
            r"gamma: needs one gain per term .*missing \['viscous'\]",
        ),
    ],
)  # fmt: skip
def test_gains_and_sample_times_beyond_the_limits_are_refused_with_the_limit(build, message):
    kind = build.pop("observer")
    with pytest.raises(ParameterError, match=message):
        observer_from_gains(kind, J=3.8623e-4, **build)


def test_an_unknown_precision_is_refused_with_the_allowed_ones():
    obs = StreamingAdaptiveObserver(J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)
    with pytest.raises(ParameterError, match=r"precision: one of double, float \(got 'half'\)"):
        generate_observer_c(obs, "half")
    with pytest.raises(ParameterError, match="observer: a streaming observer"):
        generate_observer_c(object(), "double")


def test_the_harness_refuses_a_sample_beyond_the_speed_limit_and_a_bad_line(built):
    # Friedland-Park with k = 50, mu = 2 at 1 kHz: |w| <= 2 / (k mu Ts) = 20 rad/s.
    generated, harness = built("friedland-park-mu2", "double")
    run = subprocess.run([str(harness)], input="1.0,0.0\n25.0,0.0\n", capture_output=True,
                         text=True, check=False)  # fmt: skip
    assert run.returncode == 3 and "line 2" in run.stderr
    assert len(run.stdout.splitlines()) == 1
    run = subprocess.run([str(harness)], input="1.0;0.0\n", capture_output=True, text=True,
                         check=False)  # fmt: skip
    assert run.returncode == 2 and "line 1" in run.stderr


def test_write_observer_c_writes_a_replaceable_folder(tmp_path):
    obs = StreamingAdaptiveObserver(J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)
    paths = write_observer_c(generate_observer_c(obs), tmp_path / "out")
    names = sorted(p.relative_to(tmp_path / "out").as_posix() for p in paths)
    assert names == [
        "README.md", "frictionlab_compensation/frictionlab_compensation.ino",
        "frictionlab_compensation/frictionlab_observer.c",
        "frictionlab_compensation/frictionlab_observer.h",
        "frictionlab_observer.c", "frictionlab_observer.h", "harness.c",
    ]  # fmt: skip
    write_observer_c(generate_observer_c(obs, "float"), tmp_path / "out")  # replaced whole
    assert "typedef float" in (tmp_path / "out" / "frictionlab_observer.h").read_text()


def test_cli_codegen_writes_the_files_and_they_build(cc, tmp_path):
    out = tmp_path / "c"
    result = CliRunner().invoke(app, [
        "codegen", "--observer", "multi-parameter", "--J", "3.8623e-4", "--K", "72",
        "--gamma", "coulomb=1296,viscous=5184", "--ts", "1e-3", "--precision", "float",
        "--out", str(out),
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    header = (out / "frictionlab_observer.h").read_text()
    assert "#define FRICTIONLAB_GAMMA_VISCOUS 5184.0f" in header
    assert "#define FRICTIONLAB_GAMMA_OFFSET 0.0f" in header
    subprocess.run(
        [cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", str(out / "h"),
         str(out / "harness.c"), str(out / "frictionlab_observer.c"), "-lm"],
        check=True, cwd=out,
    )  # fmt: skip
    assert os.access(out / "h", os.X_OK)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--observer", "adaptive", "--K", "72", "--L", "5e6"], "L <= 4e+06"),
        (["--observer", "adaptive", "--K", "72", "--L", "1296", "--precision", "half"],
         "precision: one of double, float"),
        (["--observer", "multi-parameter", "--K", "72", "--gamma", "coulomb"], "TERM=NUMBER"),
    ],
)  # fmt: skip
def test_cli_codegen_refuses_bad_input_with_exit_2_and_writes_nothing(tmp_path, args, message):
    out = tmp_path / "c"
    result = CliRunner().invoke(
        app, ["codegen", "--J", "3.8623e-4", "--ts", "1e-3", *args, "--out", str(out)]
    )
    assert result.exit_code == 2
    assert message in result.output
    assert not out.exists()


def test_the_arduino_sketch_compiles_as_cpp_against_a_stub_of_the_core(tmp_path):
    # An Arduino sketch is C++ with the core's functions declared; the sketch uses micros()
    # and the setup()/loop() pair only, so a one-line stub of the core stands in for it.
    gxx = shutil.which("g++")
    if gxx is None:
        pytest.skip("no C++ compiler (g++) on PATH: the sketch cannot be compiled")
    obs = StreamingAdaptiveObserver(J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)
    generate_observer_c(obs, "float").write_into(tmp_path)
    stub = tmp_path / "Arduino.h"
    stub.write_text("unsigned long micros(void);\n")
    sketch = tmp_path / "frictionlab_compensation"
    subprocess.run(
        [gxx, "-std=c++11", "-Wall", "-Wextra", "-Werror", "-include", str(stub), "-x", "c++",
         "-c", "-o", str(tmp_path / "sketch.o"), str(sketch / "frictionlab_compensation.ino")],
        check=True,
    )  # fmt: skip


@pytest.mark.parametrize("case", CASES)
def test_kernel_arguments_are_what_step_passes_to_the_kernel(tools, case):
    # The C bakes in kernel_arguments(); the Python step must run the kernel on the same
    # numbers, or the C would be generated from other gains than the observer uses.
    from frictionlab.observers import _streaming_kernels as kern

    obs = tools.make_observer(case)
    arguments = obs.kernel_arguments()
    kernel = kern.friedland_park_step if obs.observer == "friedland-park" else (
        kern.multi_parameter_step
    )  # fmt: skip
    state = arguments.pop("state")
    if "gamma" in arguments:
        arguments["gamma"] = np.array(arguments["gamma"])
    w, u = tools.reversing_sequence(200)
    for a, b in zip(w.tolist(), u.tolist(), strict=True):
        assert kernel(state, w=a, u=b, **arguments) == obs.step(a, b)
        np.testing.assert_array_equal(state, obs._state)
