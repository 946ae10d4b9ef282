#!/usr/bin/env python3
"""Checks that the pair loop and the mDBC ghost sums are vectorised in a release binary.

The AVX-512 variants of `sphwave::solver::interaction::particle` and
`sphwave::solver::boundary::ghost_sums` are disassembled (objdump), and in each the
floating-point arithmetic instructions (add, sub, mul, div, sqrt, min, max, fused multiply-add)
are counted in their scalar (`ss`, `sd`) and packed (`ps`, `pd`) forms. A loop whose lanes
vectorise has about as many packed as scalar ones (the scalar ones are the per-particle
reductions and set-up); one whose lanes were left scalar has several times more scalar ones.

Measured (docs/performance.md, "A guard on vectorisation"): vectorised builds 0.12-1.34
scalar per packed instruction in every variant; the builds whose lanes a profile found scalar
3.6-4.2 (a branch per pair), 7.1-7.6 (a copy compiled into the f32 loops but never run there)
and 8.8 (a 3D copy that was tried). The limit, 2, sits 1.5 times above the vectorised builds
and 1.8 times below the slowest of the others.

Usage: .ci/vectorised.py BINARY   (exit 1 when a variant is over the limit; 0 with a note
where objdump or the AVX-512 variants are missing, since there is nothing to check).
"""

import re
import shutil
import subprocess
import sys

LIMIT = 2.0
FUNCTIONS = (
    "sphwave::solver::interaction::particle::avx512",
    "sphwave::solver::boundary::ghost_sums::avx512",
)
ARITH = r"v(?:add|sub|mul|div|sqrt|min|max|f[n]?m(?:add|sub)\d*)"
SCALAR = re.compile(ARITH + r"(?:ss|sd)$")
PACKED = re.compile(ARITH + r"(?:ps|pd)$")


def counts(binary):
    """(address, name) -> [scalar, packed] for every variant in FUNCTIONS."""
    out = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", "-C", binary],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found = {}
    current = None
    for line in out.splitlines():
        head = re.match(r"^([0-9a-f]+) <(.*)>:$", line)
        if head:
            name = head.group(2)
            current = (head.group(1), name) if name in FUNCTIONS else None
            if current:
                found[current] = [0, 0]
            continue
        if current is None:
            continue
        parts = line.split("\t")
        if len(parts) < 2 or not parts[1].split():
            continue
        mnemonic = parts[1].split()[0]
        if SCALAR.match(mnemonic):
            found[current][0] += 1
        elif PACKED.match(mnemonic):
            found[current][1] += 1
    return found


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    if shutil.which("objdump") is None:
        print("vectorised: objdump not found (binutils); nothing checked")
        return 0
    found = counts(sys.argv[1])
    if not found:
        print("vectorised: no AVX-512 variants in the binary; nothing checked")
        return 0
    bad = 0
    for (addr, name), (scalar, packed) in sorted(found.items()):
        ratio = scalar / max(packed, 1)
        verdict = "ok" if ratio <= LIMIT else "LEFT SCALAR"
        bad += ratio > LIMIT
        print(
            f"vectorised: {name} at {addr}: {scalar} scalar, {packed} packed "
            f"({ratio:.2f} scalar per packed, limit {LIMIT}): {verdict}"
        )
    if bad:
        print(f"vectorised: {bad} variant(s) over the limit: profile the pair loop (perf annotate)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
