"""Compile CasADi functions to native code with gcc (CasADi C code generation), cached on disk.

The generated C is hashed; the shared library is reused whenever the same source is seen again,
so a model is compiled once per machine. Where no C compiler exists, callers fall back to the
CasADi virtual machine, which evaluates the same graph (results agree to rounding, ~1e-15).

The cache is robust: every library has a SHA-256 sidecar checked before it is loaded, and a
library that fails the check or does not load (a truncated file) is rebuilt. A cache directory
that cannot be used (not writable, a file in its place) makes the callers use the virtual machine,
with one warning. The cache is bounded: after each build the least recently used libraries are
removed until it holds at most ``$ROTORLAB_CACHE_MAX_MB`` megabytes (default
:data:`DEFAULT_CACHE_MAX_MB`). A build is announced on the ``rotorlab.compile`` logger (the command
line prints it as one line on stderr).
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import struct
import subprocess
import tempfile
import time
import warnings
from pathlib import Path

import casadi as ca

from ..cache import cache_dir
from ..errors import RotorlabWarning

__all__ = ["compiler_available", "compile_function", "source_size", "cache_dir", "cache_limit_bytes", "evict_cache",
           "DEFAULT_CACHE_MAX_MB"]

#: default bound of the compiled-model cache [MB] (``$ROTORLAB_CACHE_MAX_MB`` overrides it)
DEFAULT_CACHE_MAX_MB = 500.0
log = logging.getLogger("rotorlab.compile")
_warned: set[str] = set()

_COMMON = ["-fPIC", "-shared", "-fno-math-errno"]
# optimisation level by generated-source size: gcc's time at -O2/-O3 grows much faster than
# linearly with the size of one huge function. Measured for RK4 loops: the 10-DOF rotor demo
# (0.3 MB of C) compiles in ~2 s at -O3; a flapping single-rotor helicopter (5 MB) takes ~5 min
# at -O3, 36 s at -O1 and 8 s at -O0, running only ~20 % slower at -O0 than at -O1.
_LEVELS = ((1_000_000, ("-O3", "-march=native")), (2_500_000, ("-O1",)))
# ``$ROTORLAB_OPTIMIZE=compile-time``: for short runs (the test suite), where gcc's time dominates.
# Measured on the rotor demo's RK4 chunk (0.22 MB of C, 2-core machine at load 5): -O0 compiles in
# 6.9 s and runs a 2000-step chunk in 9.2 ms, -O1 in 23 s and 2.4 ms, -O3 -march=native in 30 s
_LEVELS_COMPILE_TIME = ((60_000, ("-O1",)),)
OPTIMIZE_CHOICES = ("speed", "compile-time")


def optimisation_flags(source_bytes: int) -> tuple[str, ...]:
    """gcc optimisation flags for a generated source of this size (-march=native measured 1.5x
    faster on the rotor demo's RK4 loop; the CPU model is part of the cache key). With
    ``$ROTORLAB_OPTIMIZE=compile-time``, -O1 up to 60 kB of C and -O0 above it."""
    policy = os.environ.get("ROTORLAB_OPTIMIZE", "speed") or "speed"
    if policy not in OPTIMIZE_CHOICES:
        _warn_once(f"ROTORLAB_OPTIMIZE={policy!r} is not one of {', '.join(OPTIMIZE_CHOICES)}; using speed")
        policy = "speed"
    for limit, flags in (_LEVELS if policy == "speed" else _LEVELS_COMPILE_TIME):
        if source_bytes <= limit:
            return flags
    return ("-O0",)


def _cpu_identity() -> str:
    """Processor model and feature flags (a library built with -march=native only runs there)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            lines = [ln for ln in fh if ln.startswith(("model name", "flags", "Features", "CPU part"))]
        return "".join(sorted(set(lines)))
    except OSError:
        import platform
        return platform.processor() + platform.machine()


def compiler_available() -> str | None:
    """Path of the C compiler used (``$CC`` or gcc/cc), or None."""
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def cache_limit_bytes() -> int:
    """The cache bound: ``$ROTORLAB_CACHE_MAX_MB`` [MB] or :data:`DEFAULT_CACHE_MAX_MB`."""
    text = os.environ.get("ROTORLAB_CACHE_MAX_MB", "")
    try:
        mb = float(text) if text.strip() else DEFAULT_CACHE_MAX_MB
    except ValueError:
        _warn_once(f"ROTORLAB_CACHE_MAX_MB={text!r} is not a number of megabytes; using {DEFAULT_CACHE_MAX_MB:g}")
        mb = DEFAULT_CACHE_MAX_MB
    return int(max(mb, 0.0) * 1e6)


def evict_cache(folder: Path, limit: int, keep: Path | None = None) -> list[Path]:
    """Remove the least recently used libraries (oldest modification time: every use touches its
    library) until the ``.so`` files in ``folder`` total at most ``limit`` bytes; ``keep`` is never
    removed. Returns the removed libraries."""
    libs = []
    for lib in folder.glob("*.so"):
        if ".tmp" in lib.suffixes:
            continue
        try:
            st = lib.stat()
        except OSError:
            continue
        libs.append((st.st_mtime, st.st_size, lib))
    total = sum(size for _, size, _ in libs)
    removed = []
    for _, size, lib in sorted(libs, key=lambda item: item[0]):
        if total <= limit:
            break
        if keep is not None and lib == keep:
            continue
        try:
            lib.unlink()
            lib.with_suffix(".sha256").unlink(missing_ok=True)
        except OSError:
            continue
        total -= size
        removed.append(lib)
    return removed


def _warn_once(message: str) -> None:
    if message not in _warned:
        _warned.add(message)
        warnings.warn(message, RotorlabWarning, stacklevel=4)


def _usable_cache() -> Path | None:
    """The cache directory, or None (with one warning) when it cannot be created or written."""
    root = os.environ.get("ROTORLAB_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "rotorlab")
    try:
        path = cache_dir()
        if not os.access(path, os.W_OK | os.X_OK):
            raise PermissionError(13, "not writable")
        return path
    except OSError as err:
        reason = err.strerror or str(err)
        _warn_once(f"compiled-model cache {root} is unusable ({reason}); evaluating with the CasADi virtual "
                   f"machine instead of compiled code (slower). Set ROTORLAB_CACHE to a writable folder")
        return None


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _elf_complete(path: Path) -> bool:
    """False when an ELF shared library is shorter than its own headers say (a truncated file, which
    dlopen would map and then crash on with SIGBUS); True for a complete or a non-ELF file."""
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(64)
        if head[:4] != b"\x7fELF":
            return True
        if len(head) < 52:
            return False
        wide, order = head[4] == 2, "<" if head[5] == 1 else ">"
        if wide:
            phoff, shoff = struct.unpack_from(order + "QQ", head, 32)
            phentsize, phnum, shentsize, shnum = struct.unpack_from(order + "HHHH", head, 54)
        else:
            phoff, shoff = struct.unpack_from(order + "II", head, 28)
            phentsize, phnum, shentsize, shnum = struct.unpack_from(order + "HHHH", head, 42)
        if shoff + shentsize * shnum > size or phoff + phentsize * phnum > size:
            return False
        fh.seek(phoff)
        table = fh.read(phentsize * phnum)
        for k in range(phnum):
            if wide:
                p_offset, _, _, p_filesz = struct.unpack_from(order + "QQQQ", table, k * phentsize + 8)
            else:
                p_offset, _, _, p_filesz = struct.unpack_from(order + "IIII", table, k * phentsize + 4)
            if p_offset + p_filesz > size:
                return False
    return True


def _load(fn_name: str, lib: Path) -> ca.Function | None:
    """The library's function, or None when it is missing, fails its checksum or does not load
    (the broken file is removed so that it is rebuilt)."""
    if not lib.exists():
        return None
    sidecar = lib.with_suffix(".sha256")
    try:
        expected = sidecar.read_text(encoding="ascii").strip() if sidecar.exists() else None
        if expected is not None and _sha256(lib) != expected:
            raise RuntimeError("checksum mismatch")
        if expected is None and not _elf_complete(lib):
            raise RuntimeError("truncated file")
        loaded = ca.external(fn_name, str(lib))
    except (OSError, RuntimeError, struct.error) as err:
        log.info("compiled library %s is damaged (%s); rebuilding it", lib, str(err).splitlines()[0][:200])
        for path in (lib, sidecar):
            try:
                path.unlink(missing_ok=True)
            except OSError:
                pass
        return None
    try:
        if expected is None:                      # a library from before the sidecars: record it now
            from ..atomic_write import write_text
            write_text(sidecar, _sha256(lib) + "\n", encoding="ascii")
        os.utime(lib)                             # least-recently-used order for the eviction
    except OSError:
        pass
    return loaded


def _estimate_seconds(source_bytes: int, flags) -> float:
    """Rough gcc time [s] of a generated source on one core (measured: the single-rotor helicopter's
    RK4 step, 5.3 MB at -O0, 8-13 s; the rotor demo, 0.3 MB at -O3, ~2 s)."""
    per_mb = 2.0 if "-O0" in flags else 7.0
    return max(1.0, per_mb * source_bytes / 1e6)


# Per-process memo of the C generation, keyed on a Function's serialized content (the same content
# generates the same C): its size, and the library each (name, flags, folder) resolved to. Generating
# the C of a large graph costs more than serializing it (0.55 s against 0.21 s for a 63k-instruction
# filter step), and a run asks for it twice per block (the size, then the cache key).
_SIZES: dict[str, int] = {}
_LIBS: dict[tuple, Path] = {}


def _content_key(fn: ca.Function) -> str:
    return hashlib.sha256(fn.serialize().encode()).hexdigest()


def _generate(fn: ca.Function, name: str) -> str:
    """The C source CasADi generates for ``fn`` (as file ``name``.c)."""
    with tempfile.TemporaryDirectory() as tmp:
        cfile = f"{name}.c"
        gen = ca.CodeGenerator(cfile, {"with_header": False, "mex": False})
        gen.add(fn)
        cwd = os.getcwd()
        try:
            os.chdir(tmp)
            gen.generate()
        finally:
            os.chdir(cwd)
        return Path(tmp, cfile).read_text()


def source_size(fn: ca.Function) -> int:
    """Size [bytes] of the C code CasADi generates for ``fn`` (memoised per process by content)."""
    key = _content_key(fn)
    if key not in _SIZES:
        _SIZES[key] = len(_generate(fn, fn.name()))
    return _SIZES[key]


def compile_function(fn: ca.Function, name: str | None = None, label: str | None = None) -> ca.Function | None:
    """Native version of ``fn`` (same inputs/outputs), or None when no compiler works or the cache
    directory is unusable. ``label`` names what is compiled in the announcement (default: the name).

    The C is generated only the first time a process sees the Function's content (with these flags
    and cache folder); afterwards its library is loaded directly (still checked against its checksum,
    and rebuilt from newly generated C when it is damaged or gone)."""
    cc = compiler_available()
    if cc is None:
        return None
    name = name or fn.name()
    key = _content_key(fn)
    if key in _SIZES:
        folder = _usable_cache()
        flags = [*optimisation_flags(_SIZES[key]), *_COMMON]
        lib = _LIBS.get((key, name, tuple(flags), str(folder)))
        if folder is not None and lib is not None:
            loaded = _load(fn.name(), lib)
            if loaded is not None:
                return loaded
    source = _generate(fn, name)
    _SIZES[key] = len(source)
    flags = [*optimisation_flags(len(source)), *_COMMON]
    if "#pragma omp" in source:                    # a map(..., 'openmp'): its loop runs on OpenMP threads
        flags.append("-fopenmp")
    digest = hashlib.sha256((source + " ".join(flags) + ca.__version__ + _cpu_identity()).encode()).hexdigest()[:16]
    folder = _usable_cache()
    if folder is None:
        return None
    lib = folder / f"{name}_{digest}.so"
    loaded = _load(fn.name(), lib)
    if loaded is None:
        loaded = _build(cc, flags, source, fn.name(), lib, label or name)
    if loaded is not None:
        _LIBS[(key, name, tuple(flags), str(folder))] = lib
    return loaded


def _log_compile(label: str, source_bytes: int, flags: list[str], seconds: float) -> None:
    """With ``$ROTORLAB_COMPILE_LOG`` set, append a tab-separated line (label, bytes of C, flags,
    seconds, process id) per compile: where the gcc time of a run (a test suite) goes."""
    path = os.environ.get("ROTORLAB_COMPILE_LOG")
    if not path:
        return
    try:
        with open(path, "a", encoding="utf-8") as fh:        # one short line per write: appends stay whole
            fh.write(f"{label}\t{source_bytes}\t{' '.join(flags)}\t{seconds:.2f}\t{os.getpid()}\n")
    except OSError:
        pass


def _build(cc: str, flags: list[str], source: str, fn_name: str, lib: Path, label: str) -> ca.Function | None:
    """Compile ``source`` into ``lib`` (a temporary name, then an atomic rename; its checksum next to
    it), evict old libraries, load it. None, with one warning, if that fails."""
    from ..atomic_write import write_text
    pid = os.getpid()
    src = lib.with_name(f"{lib.stem}.{pid}.c")            # per process: no race on the source
    tmp_lib = lib.with_suffix(f".{pid}.tmp.so")
    wait = _estimate_seconds(len(source), flags)
    log.info("compiling %s (first run, ~%.0f s)...", label, wait)
    t0 = time.perf_counter()
    try:
        src.write_text(source)
        proc = subprocess.run([cc, *flags, str(src), "-o", str(tmp_lib), "-lm"], capture_output=True, text=True)
        if proc.returncode != 0:
            _warn_once(f"compiling {label} failed ({cc}: {proc.stderr.strip().splitlines()[-1][:200] if proc.stderr.strip() else proc.returncode}); "
                       f"using the CasADi virtual machine")
            return None
        write_text(lib.with_suffix(".sha256"), _sha256(tmp_lib) + "\n", encoding="ascii")
        os.replace(tmp_lib, lib)
    except OSError as err:
        _warn_once(f"cannot write the compiled library {lib} ({err.strerror or err}); using the CasADi virtual machine")
        return None
    finally:
        for path in (src, tmp_lib):
            try:
                path.unlink(missing_ok=True)
            except OSError:
                pass
    seconds = time.perf_counter() - t0
    log.debug("compiled %s in %.1f s", label, seconds)
    _log_compile(label, len(source), flags, seconds)
    evict_cache(lib.parent, cache_limit_bytes(), keep=lib)
    loaded = _load(fn_name, lib)
    if loaded is None:
        _warn_once(f"the compiled library {lib} does not load; using the CasADi virtual machine")
    return loaded
