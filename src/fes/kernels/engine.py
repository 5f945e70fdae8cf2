"""The engine's own compiled helper: copying a block of staged log samples into the run-major logs."""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from . import jit

#: runs ahead whose log lines are requested before they are written, and whose staged samples are requested
#: before they are read (a memory round trip is some 100 ns, the copy of a run's samples some 10 ns)
_AHEAD_LOG = 16
_AHEAD_STAGE = 32
_LINE = 16  # float32 per cache line


def _prefetch(write: bool):
    @intrinsic
    def prefetch(typingctx, arr, i, j, k, offset):
        """Ask for the cache line of element ``offset`` after ``arr[i, j, k]`` (a 3-d array): a hint, no
        access (an address past the array is not touched)."""
        sig = types.void(arr, types.intp, types.intp, types.intp, types.intp)

        def codegen(context, builder, signature, args):
            aryty = signature.args[0]
            ary = context.make_array(aryty)(context, builder, args[0])
            ptr = cgutils.get_item_pointer(context, builder, aryty, ary, list(args[1:4]), wraparound=False)
            ptr = builder.gep(ptr, [args[4]])
            byte = ir.IntType(8).as_pointer()
            i32 = ir.IntType(32)
            fnty = ir.FunctionType(ir.VoidType(), [byte, i32, i32, i32])
            fn = builder.module.declare_intrinsic("llvm.prefetch", [byte], fnty)
            # (address, write, locality: keep in all levels, data cache)
            builder.call(fn, [builder.bitcast(ptr, byte), i32(1 if write else 0), i32(3), i32(1)])
            return context.get_dummy_value()

        return sig, codegen

    return prefetch


_prefetch_write = _prefetch(True)
_prefetch_read = _prefetch(False)


@jit
def stage_into(stage, n, log, j0):
    """``log[r, j0 + j, s] = stage[j, r, s]`` for ``j < n``: ``stage`` (B, runs, S), ``log`` (runs, T, S).

    Run by run, each run's ``n`` samples are written contiguously; the staged rows stay in cache across
    neighbouring runs. Neither the logs nor the staged block fit in the caches, and the accesses (a short
    piece of each log row, a column of staged rows) defeat the processor's own prefetching, so the lines are
    requested ahead: a later run's log lines (to be written, so read for ownership) and, at each new line of
    the staged rows, the staged samples of a later run. Many lines are then on their way at once instead of
    one at a time.
    """
    runs = log.shape[0]
    size = log.shape[2]
    span = n * size
    for r in range(runs):
        ahead = r + _AHEAD_STAGE
        if ahead < runs and (ahead * size) % _LINE < size:
            for j in range(n):
                _prefetch_read(stage, j, ahead, 0, 0)
                _prefetch_read(stage, j, ahead, 0, size - 1)
        ahead = r + _AHEAD_LOG
        if ahead < runs:
            for e in range(0, span, _LINE):
                _prefetch_write(log, ahead, j0, 0, e)
            _prefetch_write(log, ahead, j0, 0, span - 1)
        if size == 1:  # the common case, without the inner loop
            for j in range(n):
                log[r, j0 + j, 0] = stage[j, r, 0]
        else:
            for j in range(n):
                for s in range(size):
                    log[r, j0 + j, s] = stage[j, r, s]
