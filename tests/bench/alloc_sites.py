#!/usr/bin/env python3
"""Groups the allocation traces of PRIMGRASP_ALLOC_TRACE (tests/bench/alloc_counter.cpp) by
call site: the innermost frame in the project's own source (core/, plugins/), with the chain of
project frames above it, and in brackets the library function below it that allocated (PCL,
CGAL, Eigen). A build with debug info (-g) gives file:line; a Release build, the function and
its shared object.

  PRIMGRASP_ALLOC_TRACE=/tmp/t build/bin/primgrasp_bench --bench-detect-once=mug
  tests/bench/alloc_sites.py /tmp/t [--depth N] [--top N]
"""
import argparse
import collections
import os
import subprocess
import sys


def symbolize(pairs):
    """{(module, offset)} -> {(module, offset): [(function, file:line), ...] (inlined first)}"""
    by_mod = collections.defaultdict(list)
    for mod, off in pairs:
        by_mod[mod].append(off)
    out = {}
    for mod, offs in by_mod.items():
        if not os.path.exists(mod):
            for o in offs:
                out[(mod, o)] = [("?", mod)]
            continue
        # return addresses: the call is the byte before
        addrs = ["%x" % max(o - 1, 0) for o in offs]
        res = subprocess.run(["addr2line", "-f", "-C", "-i", "-a", "-e", mod] + addrs,
                             capture_output=True, text=True).stdout.splitlines()
        cur = None
        i = 0
        k = -1
        while i < len(res):
            line = res[i]
            if line.startswith("0x"):
                k += 1
                cur = []
                out[(mod, offs[k])] = cur
                i += 1
                continue
            fn = line
            loc = res[i + 1] if i + 1 < len(res) else "?"
            cur.append((fn, loc))
            i += 2
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trace")
    ap.add_argument("--depth", type=int, default=4)
    ap.add_argument("--top", type=int, default=40)
    ap.add_argument("--full", default="",
                    help="print the whole stacks (every frame) of the sites containing this")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    a = ap.parse_args()
    traces = []
    pairs = set()
    for line in open(a.trace):
        f = line.split()
        if not f:
            continue
        frames = []
        for x in f[1:]:
            mod, off = x.rsplit(":", 1)
            frames.append((mod, int(off, 16)))
        pairs.update(frames)
        traces.append((int(f[0]), frames))
    sym = symbolize(pairs)
    own = ("/core/", "/plugins/")
    skip = ("alloc_counter.cpp",)
    sites = collections.Counter()
    sizes = collections.Counter()
    full = collections.Counter()
    def own_module(mod):
        base = os.path.basename(mod)
        return base.startswith("libprimgrasp") or base.startswith("pg_")

    for size, frames in traces:
        chain = []
        callee = None  # the innermost library function below the first project frame
        for fr in frames:
            for fn, loc in sym.get(fr, [("?", "?")]):
                if any(s in loc for s in skip):
                    continue
                if loc.startswith(a.root) and any(o in loc for o in own):
                    short = os.path.relpath(loc.split(" ")[0], a.root)
                    chain.append("%s (%s)" % (short, fn.split("(")[0][-60:]))
                elif own_module(fr[0]) and fn.startswith("primgrasp::"):
                    # No full path (a Release build): the function and its shared object.
                    name = fn.replace("(anonymous namespace)", "{anon}").split("(")[0]
                    chain.append("%s (%s)" % (os.path.basename(fr[0]), name[-60:]))
                elif (not chain and callee is None and
                      "primgrasp_bench" not in fr[0] and "test_" not in os.path.basename(fr[0]) and
                      not fn.startswith(("std::", "void std::", "__gnu", "?", "malloc",
                                         "operator new", "operator delete"))):
                    callee = fn.split("(")[0][:70]
            if len(chain) >= a.depth:
                break
        key = " <- ".join(chain) if chain else "(no project frame)"
        if chain and callee:
            key = "[%s] %s" % (callee, key)
        if a.full and a.full in key:
            stack = []
            for fr in frames:
                for fn, loc in sym.get(fr, [("?", "?")]):
                    if not any(s in loc for s in skip):
                        stack.append("    %s  %s" % (fn[:90], loc.split("/")[-1]))
                if len(stack) > 3 * a.depth + 12:
                    break
            full["\n".join(stack)] += 1
        sites[key] += 1
        sizes[key] += size
    total = sum(sites.values())
    print("%d allocations, %.2f MB" % (total, sum(sizes.values()) / 1e6))
    for key, n in sites.most_common(a.top):
        print("%7d %9.3f MB  %s" % (n, sizes[key] / 1e6, key))
    for stack, n in full.most_common(a.top):
        print("%7d\n%s" % (n, stack))


if __name__ == "__main__":
    sys.exit(main())
