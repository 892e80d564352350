"""Code generation in one place: CasADi Functions -> C source -> compiled shared library, cached.

``compile_function(f)`` generates dependency-free C for ``f`` (and its dependencies) with
``casadi.CodeGenerator`` into a fresh directory, hashes the generated source, and compiles it with
the system C compiler only if no library of that hash exists in the cache.  The cache lives in
``$FOWTFD_CACHE`` or ``~/.cache/fowtfd/codegen``; the working directory is never changed.  Files are
written under temporary names and renamed, so an interrupted compile never leaves a half-written
library behind.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from .errors import FowtfdError

#: the strict C99 flags every generated library (observer, drift, scheduled) is compiled with
STRICT = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2")

__all__ = ["STRICT", "cache_dir", "generate_c", "compile_function", "CompiledFunction", "compile_library",
           "embedded_source", "DirectCall", "c_table"]


def cache_dir() -> Path:
    """Where compiled libraries are cached (``$FOWTFD_CACHE`` or ``~/.cache/fowtfd/codegen``)."""
    root = os.environ.get("FOWTFD_CACHE")
    path = Path(root) if root else Path.home() / ".cache" / "fowtfd" / "codegen"
    path.mkdir(parents=True, exist_ok=True)
    return path


def generate_c(functions: list[ca.Function], name: str, directory: Path) -> Path:
    """Write C source for ``functions`` as ``directory/name.c`` (plus a header); return its path."""
    directory.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator(f"{name}.c", {"with_header": True})
    for f in functions:
        cg.add(f)
    cg.generate(str(directory) + os.sep)
    return directory / f"{name}.c"


def c_table(name: str, values, *, float32: bool = False, per_line: int = 4) -> str:
    """A flat ``static const`` C array of ``values`` in hexadecimal floating literals (the
    numbers are the Python ones bit for bit; rounded once to float for ``float32``)."""
    flat = np.asarray(values, np.float32 if float32 else np.float64).ravel()
    if not np.all(np.isfinite(flat)):
        raise FowtfdError(f"table {name} has non-finite entries")
    lit = (lambda v: float(v).hex() + "f") if float32 else (lambda v: float(v).hex())
    body = ",\n".join("    " + ", ".join(lit(v) for v in flat[i:i + per_line])
                       for i in range(0, len(flat), per_line))
    return (f"static const {'float' if float32 else 'double'} {name}[{max(len(flat), 1)}] = "
            f"{{\n{body if len(flat) else '    0'}\n}};\n")


@dataclass(frozen=True)
class CompiledFunction:
    """A compiled library and the CasADi ``external`` Function loaded from it."""

    function: ca.Function
    library: Path
    source: Path
    source_hash: str
    compiled_now: bool


def compile_function(f: ca.Function, *, name: str | None = None,
                     flags: tuple[str, ...] = ("-O2",)) -> CompiledFunction:
    """Generate C for ``f``, compile it (or reuse the cached library of the same source), load it.

    Raises :class:`FowtfdError` if no C compiler is found or compilation fails (the compiler's
    message is included).
    """
    name = name or f.name()
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise FowtfdError(f"C compiler {cc!r} not found: install gcc or set CC")
    with tempfile.TemporaryDirectory() as tmp:
        src = generate_c([f], name, Path(tmp))
        text = src.read_bytes()
        digest = hashlib.sha256(text + " ".join(flags).encode() + cc.encode()).hexdigest()[:16]
        cache = cache_dir()
        lib = cache / f"{name}_{digest}.so"
        cached_src = cache / f"{name}_{digest}.c"
        compiled_now = False
        if not lib.exists():
            part = cache / f".{lib.name}.{os.getpid()}.part"
            cmd = [cc, *flags, "-fPIC", "-shared", str(src), "-o", str(part), "-lm"]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                part.unlink(missing_ok=True)
                raise FowtfdError(f"compiling generated C for {name!r} failed:\n{proc.stderr[-2000:]}")
            tmp_src = cache / f".{cached_src.name}.{os.getpid()}.part"
            tmp_src.write_bytes(text)
            os.replace(tmp_src, cached_src)
            os.replace(part, lib)
            compiled_now = True
    return CompiledFunction(function=ca.external(f.name(), str(lib)), library=lib,
                            source=cached_src, source_hash=digest, compiled_now=compiled_now)


def compile_library(source: Path, *, name: str, flags: tuple[str, ...] = ("-O2",)) -> tuple[Path, bool]:
    """Compile one C file into a shared library in the cache, keyed by a hash of its text, the
    flags and the compiler; returns ``(library, compiled_now)``."""
    cc = os.environ.get("CC", "gcc")
    if shutil.which(cc) is None:
        raise FowtfdError(f"C compiler {cc!r} not found: install gcc or set CC")
    text = Path(source).read_bytes()
    digest = hashlib.sha256(text + " ".join(flags).encode() + cc.encode()).hexdigest()[:16]
    lib = cache_dir() / f"{name}_{digest}.so"
    if lib.exists():
        return lib, False
    part = cache_dir() / f".{lib.name}.{os.getpid()}.part"
    proc = subprocess.run([cc, *flags, "-fPIC", "-shared", str(source), "-o", str(part), "-lm"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        part.unlink(missing_ok=True)
        raise FowtfdError(f"compiling {source} failed:\n{proc.stderr[-2000:]}")
    os.replace(part, lib)
    return lib, True


class DirectCall:
    """Call a compiled CasADi function through ctypes with numpy buffers: no DM conversion, for
    loops that must call it from Python once per step (~20 us instead of ~0.7 ms for a function
    with a few thousand inputs).  Inputs and outputs are dense, column-major (CasADi's layout)."""

    def __init__(self, compiled: CompiledFunction, f: ca.Function):
        self._np, self._ct = np, ctypes
        self.lib = ctypes.CDLL(str(compiled.library))
        self.fn = getattr(self.lib, f.name())
        self.fn.restype = ctypes.c_int
        self.n_in, self.n_out = f.n_in(), f.n_out()
        self.shapes_in = [f.size_in(i) for i in range(self.n_in)]
        self.shapes_out = [f.size_out(i) for i in range(self.n_out)]
        for i in range(self.n_in):
            if f.sparsity_in(i).nnz() != f.numel_in(i):
                raise FowtfdError(f"DirectCall: input {i} of {f.name()} is not dense")
        self.iw = np.zeros(max(f.sz_iw(), 1), dtype=np.int64)
        self.w = np.zeros(max(f.sz_w(), 1))
        self.outs = [np.zeros(sh[0] * sh[1]) for sh in self.shapes_out]
        P = ctypes.POINTER(ctypes.c_double)
        self.arg = (P * max(f.sz_arg(), self.n_in))()
        self.res = (P * max(f.sz_res(), self.n_out))()
        for k, o in enumerate(self.outs):
            self.res[k] = o.ctypes.data_as(P)
        self._P = P

    def __call__(self, *inputs):
        np = self._np
        keep = []
        for k, x in enumerate(inputs):
            a = np.asarray(x, dtype=float)
            a = np.ascontiguousarray(a.reshape(self.shapes_in[k], order="F").ravel(order="F"))
            keep.append(a)
            self.arg[k] = a.ctypes.data_as(self._P)
        flag = self.fn(self.arg, self.res, self.iw.ctypes.data_as(
            self._ct.POINTER(self._ct.c_longlong)), self.w.ctypes.data_as(self._P), 0)
        if flag:
            raise FowtfdError(f"compiled function returned {flag}")
        return [o.reshape(sh, order="F").copy() for o, sh in zip(self.outs, self.shapes_out)]


def embedded_source(f: ca.Function, *, prefix: str, real: str = "double") -> str:
    """CasADi's C for ``f`` to paste into a hand-written C99 translation unit: its preamble and
    its internal functions (``casadi_f0`` is ``f``; call it as ``casadi_f0(arg, res, iw, w, 0)``
    with work arrays of ``f.sz_arg()``, ``sz_res()``, ``sz_iw()``, ``sz_w()``), without the
    exported wrapper API; helper symbols prefixed ``prefix``; unused parameters marked so the
    strict flags (``-Wall -Wextra -Werror -pedantic``) hold.  No heap: CasADi's generated code
    allocates nothing, its rootfinders included."""
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator("embedded.c", {"with_header": False, "casadi_real": real,
                                             "casadi_int": "long"})
        cg.add(f)
        cg.generate(tmp + os.sep)
        src = (Path(tmp) / "embedded.c").read_text()
    cut = src.find(f"CASADI_SYMBOL_EXPORT int {f.name()}(")
    body = src[:cut] if cut > 0 else src
    body = re.sub(r"#define CASADI_PREFIX\(ID\) \w+ ## ID",
                  f"#define CASADI_PREFIX(ID) {prefix} ## ID", body)
    body = body.replace('#ifdef __cplusplus\nextern "C" {\n#endif\n', "")
    for name in re.findall(r"static const casadi_int (casadi_s\d+)\[", body):
        if len(re.findall(rf"\b{name}\b", body)) <= 2:          # its #define and its definition
            body = re.sub(rf"static const casadi_int {name}\[.*?;\n", "", body)
            body = re.sub(rf"#define {name} CASADI_PREFIX\(\w+\)\n", "", body)
    body = re.sub(r"(static int casadi_f\d+\(const casadi_real\*\* arg, casadi_real\*\* res, "
                  r"casadi_int\* iw, casadi_real\* w, int mem\) \{\n)",
                  r"\1  (void)arg; (void)res; (void)iw; (void)w; (void)mem;\n", body)
    return body
