"""Compiled kernels for the hot blocks of the closed loop, and the switch between them and plain numpy.

The hot blocks of the closed loop (:mod:`fes.aircraft.rcam`, :mod:`fes.aircraft.turbulence`,
:mod:`fes.systems.sensor`, :mod:`fes.systems.actuator`, :mod:`fes.systems.control_laws`,
:mod:`fes.systems.pilot`, the state-space blocks, the global filters of :mod:`fes.fdd.reference`) are
written in numpy, one array operation over all runs at a time. At the batch sizes of a campaign chunk
(hundreds to a few thousand runs) numpy's cost per call dominates: RCAM alone is some 250 array operations
per evaluation. The kernels here compute the same equations with a loop over runs compiled by numba, one
call per block (or per fused group of blocks, :class:`fes.graph.block.FusedBlocks`) and step, in the same
order of operations; :mod:`.random` draws the per-run noise streams, numpy's very numbers, for all runs in
one loop.

Selection
    ``FES_KERNELS=numpy`` in the environment selects the plain numpy path everywhere (the reference: the
    kernels are tested against it to 1e-9 relative); ``FES_KERNELS=numba`` (the default) uses the kernels
    where numba is installed and falls back to numpy where it is not. :func:`enabled` tells which is in use;
    :func:`use` switches in-process (blocks read it when they are built).

Results
    A kernel computes each run from that run's numbers alone, in a fixed order, with no fused multiply-add
    and no reassociation (numba's default, not ``fastmath``), so the reproducibility promises of the engine
    hold on either path: a run gives the same bits alone or inside any batch, and a batch the same bits on
    any worker with the same package versions and CPU family. The two paths are not bit-identical to each
    other: numpy evaluates ``sin``, ``arctan2`` and ``power`` with its own SIMD routines or the C library's,
    the kernels with the C library's (RCAM's and the Dryden filters' with :mod:`.elementary`'s, which
    vectorise), and these may differ in the last bit; RCAM's kernel multiplies by reciprocals where the
    numpy code divides and takes its RK4 stages' attitude sin and cos from the step's by a short series, and
    the global filters sum their products in column order where numpy's ``einsum`` picks its own; the
    kernels agree with numpy to about 1e-13 relative on one evaluation, and a closed-loop run to far better
    than 1e-9 over seconds of flight. The random draws are the same bits on both paths.

Vectorisation
    Where a kernel's loop over runs is long and simple enough (RCAM's RK4 stages, :mod:`.rcam`), its arrays
    keep the run index innermost, rows of :func:`row_length`, and LLVM vectorises it; numba cannot promise
    LLVM that two arrays do not overlap, so LLVM checks at run time, and FES raises LLVM's limit on those
    checks' cost (:data:`_LLVM_OPTIONS`, set once for the process before any kernel compiles: it lets other
    numba code in the process vectorise more loops too, never changing a result). The vector lanes compute
    exactly what the scalar loop computes, so a run keeps its bits wherever it falls in a batch.

JIT cache
    The kernels are compiled on first use and cached on disk (``cache=True``): numba writes the cache in a
    ``__pycache__`` folder beside this package, or, where that is not writable (a wheel installed into a
    read-only site-packages), in ``NUMBA_CACHE_DIR`` or the user's cache folder. So one process per
    environment pays the compilation (some 70 s on one core for a fault scenario of the benchmark with the
    three reference designs, two thirds of it RCAM's step; a campaign's local workers share it out,
    :mod:`fes.campaign.warmup`); CI keeps it across the test session and every later process loads the
    compiled code in a fraction of a second. LLVM optimises a compiled callee's code again inside every
    function that calls it, so a long loop is best called from one entry point (:func:`.rcam.step`).
"""

from __future__ import annotations

import contextlib
import os

_MODE = os.environ.get("FES_KERNELS", "numba").strip().lower() or "numba"
if _MODE not in ("numba", "numpy"):
    raise ImportError(f"FES_KERNELS must be 'numba' or 'numpy', not {_MODE!r}")

try:  # numba is an optional speed-up: without it every block keeps its numpy path
    import numba as _numba  # noqa: F401

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - depends on the environment
    HAVE_NUMBA = False


#: kernels that blocks built now leave for their numpy path (:func:`held_back`)
_HELD_BACK: frozenset[str] = frozenset()


def enabled(kernel: str | None = None) -> bool:
    """True where blocks built now use the compiled kernels; with ``kernel`` (a kernel's name, as
    :func:`held_back` takes it), where they use that one."""
    return HAVE_NUMBA and _MODE == "numba" and kernel not in _HELD_BACK


@contextlib.contextmanager
def held_back(*names: str):
    """Blocks built inside take their numpy path in place of the kernels ``names`` (``"rcam"``): a process
    that warms the JIT cache (:mod:`fes.campaign.warmup`) leaves those to another one, which compiles them
    meanwhile."""
    global _HELD_BACK
    saved, _HELD_BACK = _HELD_BACK, _HELD_BACK | frozenset(names)
    try:
        yield
    finally:
        _HELD_BACK = saved


def use(mode: str) -> str:
    """Select ``"numba"`` or ``"numpy"`` for blocks built from now on; returns the previous mode."""
    global _MODE
    if mode not in ("numba", "numpy"):
        raise ValueError(f"kernel mode must be 'numba' or 'numpy', not {mode!r}")
    previous, _MODE = _MODE, mode
    return previous


def mode() -> str:
    """The kernel path in use: ``"numba"`` or ``"numpy"``."""
    return "numba" if enabled() else "numpy"


def row_length(n: int, itemsize: int = 8) -> int:
    """The row length (items, at least ``n``) of an array with the run index innermost and a row per
    quantity: an odd number of 64-byte cache lines, so that the rows a kernel streams through together do not
    fall into the same cache sets (rows a multiple of 4 KiB apart, as 512 or 2,048 runs of float64 make them,
    evict each other from the level-1 cache: a stage of RCAM ran three times slower)."""
    per_line = max(64 // itemsize, 1)
    lines = -(-max(n, 1) // per_line)
    lines += 1 - lines % 2
    return lines * per_line


#: LLVM's limit on the cost of the runtime checks that let it vectorise a loop over arrays that might overlap
#: (numba cannot tell it that they do not): the loops over runs of RCAM's stages read and write some hundred
#: rows, and stay scalar, four times slower, under the default (128). The checks run once per call (a micro-
#: second or two, why the loops run over whole batches). LLVM 15 and later (numba 0.61 and later, hence the
#: lower bound); numba 0.59 and 0.60 (LLVM 14) give the same results with these loops scalar.
_LLVM_OPTIONS = ("-vectorize-memory-check-threshold=100000",)
_llvm_configured = False


def _configure_llvm() -> None:
    global _llvm_configured
    if not _llvm_configured:
        import llvmlite.binding as llvm

        for option in _LLVM_OPTIONS:  # an option this LLVM does not know is ignored
            llvm.set_option("fes", option)
        _llvm_configured = True


def jit(fn=None, *, inline: bool = False):
    """numba's ``njit`` with the on-disk cache, no fast-math (results keep their bits), no GIL release;
    ``inline=True`` inlines a small helper into its callers (numba's ``inline="always"``)."""
    import numba

    _configure_llvm()
    if fn is None:
        return lambda f: jit(f, inline=inline)
    return numba.njit(cache=True, fastmath=False, error_model="numpy", inline="always" if inline else "never")(fn)
