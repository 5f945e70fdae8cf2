"""numpy's per-run normal streams, compiled: PCG64 and numpy's ziggurat, bit for bit, many runs at a time.

A run's random stream is ``Generator(PCG64(SeedSequence(seed, spawn_key=(run, stream_id))))``
(:class:`fes.graph.block.RunStreams`). numpy draws each run's numbers in a call of its own (some 15 ns a
normal here, plus the call); :func:`normals` and :func:`normals_rows` draw the very same numbers, in the
same order per run, for all runs of a batch at once, a step and a stream at a time: every run's first 64-bit
draw and first try of the ziggurat in one loop that the compiler vectorises (:func:`_first_tries`; their
generators are independent), then, one by one, the runs whose first try was rejected (about one in 70). At
2,048 runs and 25 streams that took 1.9 to 2.3 ns a normal, against 2.9 to 3.9 for the loop that drew each
normal whole, run after run (some 2 ns a uniform).

- PCG64 (numpy's ``pcg64.h``): a 128-bit LCG ``s = s a + c`` with XSL-RR output, kept here as four uint64
  words per run (state high and low, increment high and low). A run drawn alone steps on LLVM's 128-bit
  integers (:func:`_lcg128`: one 64 x 64 -> 128 bit multiply and two 64-bit ones); the vectorised loop in
  64-bit words, the high word of the low product from 32-bit halves (:func:`_mulhi64`), which AVX-512 does
  eight runs at a time;
- ``next_double`` = ``(next_uint64 >> 11) / 2^53``;
- the standard normal is numpy's ziggurat (``random_standard_normal`` in numpy's ``distributions.c``), with
  its tables (:mod:`.ziggurat_tables`, from ``tools/ziggurat_tables.py``): one 64-bit draw per normal in
  99 % of cases, the wedges and the tail as numpy does them. The sign is applied as a product by +-1 (exact,
  signed zeros included) rather than a branch the processor would mispredict half the time, and the
  integers (under 2^53) are converted to double as int64, one instruction;
- the seeding, :func:`seeded_states`: numpy's ``SeedSequence`` (its entropy pool, ``hashmix`` and ``mix``, and
  ``generate_state``) and PCG64's ``set_seed`` for all runs of a stream in one loop, the states numpy's objects
  give (0.15 against some 14 us a run at 2,048 runs: a campaign seeds every chunk's streams anew).

The helpers take the state array and a row index, or the state words themselves, never a row view: a view per
draw would cost a reference count update (a call) per number.

:func:`check` compares the two on a few thousand numbers of several streams; :class:`RunStreams` uses this
path only where the check passes (so a numpy release with other tables falls back to numpy, not to other
numbers).
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from . import jit
from . import ziggurat_tables as _z

_MUL_HI = np.uint64(2549297995355413924)  # PCG64's 128-bit multiplier, high and low words
_MUL_LO = np.uint64(4865540595714422341)
_M52 = np.uint64(0x000FFFFFFFFFFFFF)
_M32 = np.uint64(0xFFFFFFFF)
_S32 = np.uint64(32)
_KI = np.array(_z.KI, dtype=np.uint64)
_WI = np.array(_z.WI, dtype=np.float64)
_FI = np.array(_z.FI, dtype=np.float64)
_R = float(_z.R)
_INV_R = float(_z.INV_R)


@intrinsic
def _lcg128(typingctx, hi, lo, inc_hi, inc_lo):
    """PCG64's state step ``s a + c`` on 128-bit integers: ``(hi, lo)`` of the new state from the old one and
    the increment (one 64 x 64 -> 128 bit ``mul`` and two ``imul`` on x86-64)."""
    sig = types.UniTuple(types.uint64, 2)(types.uint64, types.uint64, types.uint64, types.uint64)

    def codegen(context, builder, signature, args):
        wide = ir.IntType(128)
        w64 = ir.Constant(wide, 64)

        def join(h, l):
            return builder.or_(builder.shl(builder.zext(h, wide), w64), builder.zext(l, wide))

        mul = ir.Constant(wide, (int(_MUL_HI) << 64) | int(_MUL_LO))
        new = builder.add(builder.mul(join(args[0], args[1]), mul), join(args[2], args[3]))
        i64 = ir.IntType(64)
        out_hi = builder.trunc(builder.lshr(new, w64), i64)
        out_lo = builder.trunc(new, i64)
        return context.make_tuple(builder, signature.return_type, (out_hi, out_lo))

    return sig, codegen


@jit(inline=True)
def _output(hi, lo):
    """PCG64's XSL-RR output of the state ``(hi, lo)``: the high and low words xored, rotated right by the top
    six bits."""
    rot = hi >> np.uint64(58)
    v = hi ^ lo
    return (v >> rot) | (v << ((np.uint64(64) - rot) & np.uint64(63)))


@jit(inline=True)
def _next64(s, i):
    """Advance PCG64 state ``s[i]`` (``s`` uint64 (runs, 4): state hi, lo, increment hi, lo) and return its
    next output."""
    nhi, nlo = _lcg128(s[i, 0], s[i, 1], s[i, 2], s[i, 3])
    s[i, 0] = nhi
    s[i, 1] = nlo
    return _output(nhi, nlo)


@jit(inline=True)
def _next_double(s, i):
    return _as_double(_next64(s, i))


@jit(inline=True)
def _first_try(r):
    """numpy's ziggurat on one 64-bit draw ``r``: the layer, the 52 bits, the signed candidate and whether it
    lies in the layer's rectangle (accepted at once)."""
    idx = np.int64(r & np.uint64(0xFF))
    r = r >> np.uint64(8)
    rabs = (r >> np.uint64(1)) & _M52
    x = float(np.int64(rabs)) * _WI[idx] * (1.0 - 2.0 * float(np.int64(r & np.uint64(1))))
    return idx, rabs, x, rabs < _KI[idx]


@jit
def _rejected(hi, lo, inc_hi, inc_lo, idx, rabs, x):
    """The rest of numpy's ziggurat after a first try that its layer's rectangle did not accept (about one in
    70): the wedge or the tail, and the tries after, from the PCG64 state ``(hi, lo)`` of increment
    ``(inc_hi, inc_lo)``. Returns the normal and the state after it (words, not an array: the caller's
    layout is its own)."""
    while True:
        if idx == 0:
            while True:
                hi, lo = _lcg128(hi, lo, inc_hi, inc_lo)
                xx = -_INV_R * np.log1p(-_as_double(_output(hi, lo)))
                hi, lo = _lcg128(hi, lo, inc_hi, inc_lo)
                yy = -np.log1p(-_as_double(_output(hi, lo)))
                if yy + yy > xx * xx:
                    return (-(_R + xx) if (rabs >> np.uint64(8)) & np.uint64(1) else _R + xx), hi, lo
        else:
            hi, lo = _lcg128(hi, lo, inc_hi, inc_lo)
            if (_FI[idx - 1] - _FI[idx]) * _as_double(_output(hi, lo)) + _FI[idx] < np.exp(-0.5 * x * x):
                return x, hi, lo
        hi, lo = _lcg128(hi, lo, inc_hi, inc_lo)
        idx, rabs, x, accept = _first_try(_output(hi, lo))
        if accept:
            return x, hi, lo


@jit(inline=True)
def _as_double(r):
    """numpy's ``next_double`` of the 64-bit draw ``r``: its top 53 bits over 2^53."""
    return float(np.int64(r >> np.uint64(11))) * (1.0 / 9007199254740992.0)


@jit(inline=True)
def _mulhi64(a, b):
    """The high word of the 128-bit product of two uint64 words, from their 32-bit halves: a loop over runs
    of it vectorises, where one of :func:`_lcg128`'s 128-bit product does not."""
    a0, a1 = a & _M32, a >> _S32
    b0, b1 = b & _M32, b >> _S32
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> _S32) + (p01 & _M32) + (p10 & _M32)
    return p11 + (p01 >> _S32) + (p10 >> _S32) + (mid >> _S32)


@jit
def _first_tries(st, out, accepted):
    """One draw of every run of a stream, PCG64's state words ``st`` (4, runs) as rows (state hi, lo, increment
    hi, lo), each run's ziggurat first try: ``out`` its candidate, ``accepted`` whether the candidate is the
    normal. A loop that vectorises: the state step in 64-bit words (the low product, the high one from
    halves, the carry by a select), the tables read by gathers."""
    hi_, lo_, ih_, il_ = st[0], st[1], st[2], st[3]
    for r in range(out.shape[0]):
        hi, lo = hi_[r], lo_[r]
        plo = lo * _MUL_LO
        nlo = plo + il_[r]
        carry = np.uint64(1) if nlo < plo else np.uint64(0)
        nhi = hi * _MUL_LO + lo * _MUL_HI + _mulhi64(lo, _MUL_LO) + ih_[r] + carry
        hi_[r], lo_[r] = nhi, nlo
        _, _, x, ok = _first_try(_output(nhi, nlo))
        out[r] = x
        accepted[r] = ok


@jit
def normals(states, out):
    """Standard normals into ``out`` (steps, runs, k): run ``r`` draws ``out[0, r, :]``, ``out[1, r, :]``, ...
    in that order from its own state ``states[r]`` (runs, 4), as numpy's Generator fills (steps, k). The
    states are turned into rows for the call (:func:`_normals_row`)."""
    steps, runs, k = out.shape
    st = np.ascontiguousarray(states.T)
    row = np.empty(runs)
    accepted = np.empty(runs, dtype=np.bool_)
    rejected = np.empty(runs, dtype=np.int64)
    for j in range(steps):
        for c in range(k):
            _normals_row(st, row, accepted, rejected)
            for r in range(runs):
                out[j, r, c] = row[r]
    for r in range(runs):
        states[r, 0], states[r, 1] = st[0, r], st[1, r]


@jit
def uniforms(states, out):
    """Uniform [0, 1) doubles (numpy's ``Generator.random``) into ``out`` (steps, runs, k), as :func:`normals`."""
    steps, runs, k = out.shape
    for j in range(steps):
        for c in range(k):
            for r in range(runs):
                out[j, r, c] = _next_double(states, r)


@jit
def normals_rows(states, rows, out):
    """Standard normals of several streams into the rows of ``out`` (steps, M, runs): stream ``s`` (its state
    words as rows, ``states[s]``, (S, 4, runs): state hi, lo, increment hi, lo) fills ``out[:, rows[s], :]``,
    each run its next ``steps`` numbers in order (a bank of blocks' noise written in place, no copy per
    stream)."""
    steps, _, runs = out.shape
    accepted = np.empty(runs, dtype=np.bool_)
    rejected = np.empty(runs, dtype=np.int64)
    for j in range(steps):
        for q in range(states.shape[0]):
            _normals_row(states[q], out[j, rows[q]], accepted, rejected)


@jit(inline=True)
def _normals_row(st, row, accepted, rejected):
    """The next normal of every run of a stream into ``row`` (runs,), from the state words ``st`` (4, runs)
    as rows: every run's first try in one loop that vectorises (:func:`_first_tries`), then the runs it did
    not accept (about one in 70; ``accepted`` and ``rejected`` scratch of the runs' length) one by one
    (:func:`_rejected`)."""
    _first_tries(st, row, accepted)
    n = 0
    for r in range(row.shape[0]):  # the runs to finish, listed without a branch
        rejected[n] = r
        n += 0 if accepted[r] else 1
    for k in range(n):
        r = rejected[k]
        idx, rabs, x, _ = _first_try(_output(st[0, r], st[1, r]))  # the try again, from its state
        row[r], st[0, r], st[1, r] = _rejected(st[0, r], st[1, r], st[2, r], st[3, r], idx, rabs, x)


# numpy's SeedSequence (``bit_generator.pyx``, after O'Neill's ``seed_seq_fe``): a pool of four 32-bit words
# hashed from the entropy, then hashed out into the generator's seed
_SHIFT = np.uint64(16)
_INIT_A, _MULT_A = np.uint64(0x43B0D7E5), np.uint64(0x931E8875)
_INIT_B, _MULT_B = np.uint64(0x8B51F9DD), np.uint64(0x58F38DED)
_MIX_L, _MIX_R = np.uint64(0xCA01F9DD), np.uint64(0x4973F715)
_POOL = 4


@jit(inline=True)
def _hashmix(value, hc):
    """SeedSequence's ``hashmix``: the hashed word and the next hash constant (32-bit words in uint64)."""
    value ^= hc
    hc = (hc * _MULT_A) & _M32
    value = (value * hc) & _M32
    return value ^ (value >> _SHIFT), hc


@jit(inline=True)
def _mix(x, y):
    """SeedSequence's ``mix`` of two 32-bit words (the difference taken modulo 2^32)."""
    v = (_MIX_L * x - _MIX_R * y) & _M32
    return v ^ (v >> _SHIFT)


@jit
def _seeded(entropy, out):
    """PCG64's state words ``out`` (runs, 4) seeded by ``SeedSequence``s of the entropy words ``entropy``
    (runs, n) uint32, as ``PCG64(SeedSequence(...))`` seeds them: the pool mixed from the entropy,
    ``generate_state(4, uint64)``, then ``pcg64_set_seed``'s two steps."""
    runs, n = entropy.shape
    pool = np.empty(_POOL, dtype=np.uint64)
    words = np.empty(2 * _POOL, dtype=np.uint64)
    for r in range(runs):
        hc = _INIT_A
        for i in range(_POOL):
            v = np.uint64(entropy[r, i]) if i < n else np.uint64(0)
            pool[i], hc = _hashmix(v, hc)
        for src in range(_POOL):
            for dst in range(_POOL):
                if src != dst:
                    h, hc = _hashmix(pool[src], hc)
                    pool[dst] = _mix(pool[dst], h)
        for src in range(_POOL, n):
            for dst in range(_POOL):
                h, hc = _hashmix(np.uint64(entropy[r, src]), hc)
                pool[dst] = _mix(pool[dst], h)
        hb = _INIT_B
        for i in range(2 * _POOL):
            v = pool[i % _POOL] ^ hb
            hb = (hb * _MULT_B) & _M32
            v = (v * hb) & _M32
            words[i] = v ^ (v >> _SHIFT)
        # generate_state's uint64 words are its 32-bit ones in little-endian pairs: seed, then increment
        s_hi, s_lo = words[0] | (words[1] << np.uint64(32)), words[2] | (words[3] << np.uint64(32))
        c_hi, c_lo = words[4] | (words[5] << np.uint64(32)), words[6] | (words[7] << np.uint64(32))
        inc_hi = (c_hi << np.uint64(1)) | (c_lo >> np.uint64(63))
        inc_lo = (c_lo << np.uint64(1)) | np.uint64(1)
        hi, lo = _lcg128(np.uint64(0), np.uint64(0), inc_hi, inc_lo)
        lo2 = lo + s_lo
        hi = hi + s_hi + np.uint64(1 if lo2 < lo else 0)
        hi, lo = _lcg128(hi, lo2, inc_hi, inc_lo)
        out[r, 0] = hi
        out[r, 1] = lo
        out[r, 2] = inc_hi
        out[r, 3] = inc_lo


_MASK64 = (1 << 64) - 1


def state_words(bit_generator: np.random.PCG64) -> np.ndarray:
    """The four uint64 words of a numpy PCG64's state (state high, low, increment high, low)."""
    st = bit_generator.state["state"]
    s, c = int(st["state"]), int(st["inc"])
    return np.array([s >> 64, s & _MASK64, c >> 64, c & _MASK64], dtype=np.uint64)


def _words32(n: int) -> list[int]:
    """A non-negative integer's 32-bit words, least significant first, one at least (SeedSequence's entropy)."""
    n = int(n)
    if n < 0:
        raise ValueError(f"expected a non-negative integer, got {n}")
    words = [n & 0xFFFFFFFF]
    while n > 0xFFFFFFFF:
        n >>= 32
        words.append(n & 0xFFFFFFFF)
    return words


def seeded_states(seed: int, runs, stream: int) -> np.ndarray:
    """The state words (runs, 4) of ``PCG64(SeedSequence(seed, spawn_key=(run, stream)))`` for each run of
    ``runs`` (non-negative integers under 2^64), computed for all runs in one loop: numpy's own objects take
    some 18 us a run."""
    runs = np.asarray(runs).ravel()
    if runs.size and (runs.dtype.kind not in "iu" or runs.min() < 0):
        raise ValueError(f"run indices must be non-negative integers, got {runs!r}")
    runs = runs.astype(np.uint64)
    head = _words32(seed)
    head += [0] * (_POOL - len(head))  # SeedSequence pads the entropy to the pool where a spawn key follows
    tail = _words32(stream)
    out = np.empty((runs.size, 4), dtype=np.uint64)
    high = runs >> np.uint64(32)
    for length in (1, 2):  # a run index's words: one under 2^32, else two
        rows = np.flatnonzero((high > 0) == (length == 2))
        if rows.size:
            entropy = np.empty((rows.size, len(head) + length + len(tail)), dtype=np.uint32)
            entropy[:, : len(head)] = head
            entropy[:, len(head)] = runs[rows] & _M32
            if length == 2:
                entropy[:, len(head) + 1] = high[rows]
            entropy[:, len(head) + length :] = tail
            got = np.empty((rows.size, 4), dtype=np.uint64)
            _seeded(entropy, got)
            out[rows] = got
    return out


def bit_generator_at(words: np.ndarray) -> np.random.PCG64:
    """A numpy PCG64 at the state of four words (the inverse of :func:`state_words`)."""
    bg = np.random.PCG64()
    hi, lo, chi, clo = (int(w) for w in words)
    bg.state = {"bit_generator": "PCG64", "state": {"state": (hi << 64) | lo, "inc": (chi << 64) | clo},
                "has_uint32": 0, "uinteger": 0}
    return bg


_CHECKED: bool | None = None


def check() -> bool:
    """Whether the compiled seeding and draws equal numpy's on a few streams (thousands of numbers each, so
    every layer, and some wedges, are visited); computed once per process."""
    global _CHECKED
    if _CHECKED is None:
        seqs = [np.random.SeedSequence(20261215, spawn_key=(i, 7)) for i in range(4)]
        states = np.stack([state_words(np.random.PCG64(s)) for s in seqs])
        seeded = np.array_equal(seeded_states(20261215, np.arange(4), 7), states)
        got = np.empty((4096, 4, 1))
        normals(states, got)
        want = np.stack([np.random.Generator(np.random.PCG64(s)).standard_normal(4096) for s in seqs], axis=1)
        u = np.empty((64, 4, 1))
        uniforms(states, u)
        gens = [np.random.Generator(np.random.PCG64(s)) for s in seqs]
        for g in gens:
            g.standard_normal(4096)
        want_u = np.stack([g.random(64) for g in gens], axis=1)
        _CHECKED = bool(seeded and np.array_equal(got[:, :, 0], want) and np.array_equal(u[:, :, 0], want_u))
    return _CHECKED
