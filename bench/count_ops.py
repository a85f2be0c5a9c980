#!/usr/bin/env python3
"""Count, without the CPU's performance counters, the instructions and
floating-point operations of the LM's normal-equation evaluations
(bench section l; see bench/README.md).

    bench/count_ops.py [--bench build/bench] [--n N]

valgrind's callgrind (--dump-instr=yes) counts how many times each
instruction of `BENCH --limits-one lm N` ran inside the LM (collection
toggled on in __wrap_cci_lm_solve, the benchmark's wrapper of cc_lm_solve):
brown k1 k2, zero skew, the first N points of section 1's stream, quick.
objdump's disassembly of BENCH tells which instructions are arithmetic on
doubles and how many operations each does (addsd, mulsd, subsd, divsd,
sqrtsd: 1; their packed forms: 2 a 128-bit vector, 4 a 256-bit, 8 a
512-bit; a fused multiply-add twice that).  Over N x L (L: the LM's
normal-equation evaluations with J^T J, which the wrapper counts) that is
the cost of one point in one evaluation.  Min, max, compares, conversions
and sign flips (xorpd) are not flops, as the analytic count does not count
them.

Exits 0 with a note when valgrind or objdump is missing.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

FLOP_SCALAR = re.compile(r"^v?(add|sub|mul|div|sqrt)sd$")
FLOP_PACKED = re.compile(r"^v?(add|sub|mul|div|sqrt)pd$")
FMA = re.compile(r"^vfn?m(add|sub)(132|213|231)?(sd|pd)$")
SINGLE = re.compile(r"^v?(add|sub|mul|div|sqrt)(ss|ps)$|^vfn?m(add|sub)\d*(ss|ps)$")


def lanes(operands):
    if "%zmm" in operands:
        return 8
    if "%ymm" in operands:
        return 4
    return 2


def classify(bench):
    """{address: (flops on doubles, flops on floats)} of BENCH's text."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", bench],
                         stdout=subprocess.PIPE, text=True, check=True).stdout
    ops = {}
    line_re = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = line_re.match(line)
        if not m:
            continue
        addr, mn, opd = int(m.group(1), 16), m.group(2), m.group(3)
        if FLOP_SCALAR.match(mn):
            ops[addr] = (1, 0)
        elif FLOP_PACKED.match(mn):
            ops[addr] = (lanes(opd), 0)
        elif FMA.match(mn):
            ops[addr] = (2 * (1 if mn.endswith("sd") else lanes(opd)), 0)
        elif SINGLE.match(mn):
            ops[addr] = (0, 1)
    return ops


def symbol(bench, name):
    out = subprocess.run(["nm", bench], stdout=subprocess.PIPE, text=True,
                         check=True).stdout
    for line in out.splitlines():
        f = line.split()
        if len(f) == 3 and f[2] == name and f[1] in "Tt":
            return int(f[0], 16)
    return None


# callgrind's compressed names: one id space for ob/cob, fn/cfn, files
GROUPS = {"ob": "ob", "cob": "ob", "fn": "fn", "cfn": "fn", "fl": "fl",
          "fi": "fl", "fe": "fl", "cfi": "fl", "cfl": "fl"}


def parse_callgrind(path, bench, first):
    """Exclusive Ir of each (function, instruction) of BENCH's own object,
    the Ir of the other objects, and the lowest address counted in the
    function `first` (its entry, to find the load offset)."""
    names = {}
    ob = None
    fn = None
    addr = 0
    skip = False
    own, other = {}, 0
    main_min = None
    real = os.path.realpath(bench)

    def ref(tok, kind):
        m = re.match(r"\((\d+)\)\s*(.*)", tok)
        if not m:
            return tok
        key = (kind, m.group(1))
        if m.group(2):
            names[key] = m.group(2)
        return names.get(key, "")

    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            c = line[0]
            if c.isdigit() or c in "+-*":
                tok = line.split()
                a = tok[0]
                if a == "*":
                    pass
                elif a[0] in "+-":
                    addr += int(a, 16) if a[1:].startswith("0x") else int(a)
                else:
                    addr = int(a, 16)
                if skip:  # the inclusive cost of a call: not this line's
                    skip = False
                    continue
                ir = int(tok[2]) if len(tok) > 2 else 0
                if ob is not None and os.path.realpath(ob) == real:
                    own[(fn, addr)] = own.get((fn, addr), 0) + ir
                    if fn == first and (main_min is None or addr < main_min):
                        main_min = addr
                else:
                    other += ir
                continue
            key, _, val = line.partition("=")
            group = GROUPS.get(key)
            if group is None:
                if key == "calls":
                    skip = True
                continue
            name = ref(val, group)
            if key == "ob":
                ob = name
            elif key == "fn":
                fn = name
    return own, other, main_min


def run(bench, n, tmp):
    out = os.path.join(tmp, "cg.out")
    cmd = ["valgrind", "--tool=callgrind", "--dump-instr=yes",
           "--toggle-collect=__wrap_cci_lm_solve",
           "--callgrind-out-file=" + out, bench, "--limits-one", "lm", str(n)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    if r.returncode != 0 or "limits_one" not in r.stdout:
        sys.exit("count_ops: %s failed: %s" % (" ".join(cmd),
                                               r.stderr.strip()[-500:]))
    kv = dict(t.split("=", 1) for t in r.stdout.split()[1:])
    return out, kv


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", default="build/bench")
    ap.add_argument("--n", type=int, default=20000,
                    help="points (default 20000)")
    args = ap.parse_args()
    print("== l'. Instructions and FP operations of the LM, counted under "
          "valgrind (callgrind + objdump)")
    for tool in ("valgrind", "objdump", "nm"):
        if shutil.which(tool) is None:
            print("   n/a: %s is not installed\n" % tool)
            return 0
    if not os.access(args.bench, os.X_OK):
        print("   n/a: %s is not an executable\n" % args.bench)
        return 0
    ops = classify(args.bench)
    wrap = symbol(args.bench, "__wrap_cci_lm_solve")
    if wrap is None:
        print("   n/a: %s has no __wrap_cci_lm_solve (it is linked with "
              "-Wl,--wrap=cci_lm_solve)\n" % args.bench)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        path, kv = run(args.bench, args.n, tmp)
        own, other, low = parse_callgrind(path, args.bench,
                                          "__wrap_cci_lm_solve")
    # callgrind's addresses against the file's: the load offset
    off = low - wrap if low is not None else 0
    ir = sum(own.values())
    fd = fs = 0
    byfn = {}
    for (f, a), c in own.items():
        d, sgl = ops.get(a - off, (0, 0))
        fd += c * d
        fs += c * sgl
        t = byfn.setdefault(f, [0, 0])
        t[0] += c
        t[1] += c * d
    n = args.n
    L = int(kv["evals_j"])  # counted by the benchmark's wrapper
    if L < 1:
        print("   n/a: the LM run counted no evaluation\n")
        return 0
    print("   `%s --limits-one lm %d`: brown k1 k2, zero skew, quick, the "
          "first %d points" % (args.bench, n, n))
    print("   of section 1's stream; callgrind collects inside "
          "__wrap_cci_lm_solve (the LM alone).")
    print("   LM: %s trial steps, L = %d evaluations with J^T J (%s of the "
          "cost alone), m = %s" % (kv["iterations"], L, kv["evals_cost"],
                                   kv["nfree"]))
    print()
    print("   instructions in the LM: %d (%d of them outside the benchmark's "
          "binary: libc, libm)" % (ir + other, other))
    print("   flops on doubles: %d (its binary; on floats: %d)" % (fd, fs))
    print("   per point and evaluation, / (n L):")
    print("     instructions  %8.1f" % ((ir + other) / (n * L)))
    print("     flops         %8.1f   (%.2f an instruction)" % (
        fd / (n * L), fd / (ir + other) if ir + other else 0))
    print("   (the solver's small solves and covariance are inside, spread "
          "over n L)")
    an = int(kv.get("analytic_flops", 0))
    if an > 0:
        r = fd / (n * L) / an
        print("   section l's analytic count: %d flops; counted / analytic = "
              "%.3f%s" % (an, r, "" if 0.85 <= r <= 1.15 else
                          "  (more than 15 %% apart: the code has changed "
                          "since the count, MODEL_FLOPS in bench.c)"))
    print()
    print("   by function (callgrind's, after inlining), per point and "
          "evaluation:")
    print("     %-40s %12s %8s" % ("function", "instructions", "flops"))
    rows = sorted(((v[0] / (n * L), v[1] / (n * L), f)
                   for f, v in byfn.items()), reverse=True)
    for ins, fl, f in rows[:8]:
        if ins >= 0.5:
            print("     %-40s %12.1f %8.1f" % (f[:40], ins, fl))
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
