#!/usr/bin/env python3
"""Compare two `wobble reproduce` reports item by item: the same items (by id), the same
agree flags, the same words, and every number equal to a relative tolerance (default
1e-12; absolute below 1e-300). `rel_diff` is itself a relative difference, so it is
compared absolutely (to the same tolerance): 0 and 1.6e-16 both say "equal". Usage: compare-reports.py BEFORE/summary.json AFTER/summary.json
Exits 1 and lists every difference when they differ. A changed wording of `quantity` or
`why` (a number rounded for the reader, a reason added) is listed but allowed; with --strict-text
it fails too."""
import json
import math
import sys


def close(a, b, rtol, absolute=False):
    if a is None or b is None:
        return a is b
    if isinstance(a, bool) or isinstance(b, bool):
        return a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        if absolute:
            return abs(a - b) <= rtol
        return abs(a - b) <= rtol * max(abs(a), abs(b)) or abs(a - b) < 1e-300
    return a == b


def main():
    args = [a for a in sys.argv[1:] if a != "--strict-text"]
    strict_text = "--strict-text" in sys.argv
    before, after = (json.load(open(p)) for p in args[:2])
    rtol = float(args[2]) if len(args) > 2 else 1e-12
    reworded = []
    diffs = []
    for key in ("agree", "disagree", "resolution"):
        if before[key] != after[key]:
            diffs.append(f"{key}: {before[key]} -> {after[key]}")
    b = {i["id"]: i for i in before["items"]}
    a = {i["id"]: i for i in after["items"]}
    if [i["id"] for i in before["items"]] != [i["id"] for i in after["items"]]:
        diffs.append(f"item ids or order differ: only before {sorted(set(b) - set(a))}, only after {sorted(set(a) - set(b))}")
    worst = 0.0
    worst_rd = 0.0
    for k in b.keys() & a.keys():
        for f in ("quantity", "ours", "thesis", "rel_diff", "agree", "why"):
            x, y = b[k].get(f), a[k].get(f)
            if f in ("quantity", "why") and x != y and not strict_text:
                reworded.append(f"{k}: {x!r} -> {y!r}")
            elif not close(x, y, rtol, absolute=(f == "rel_diff")):
                diffs.append(f"{k}.{f}: {x!r} -> {y!r}")
            elif f == "rel_diff" and isinstance(x, float) and isinstance(y, float):
                worst_rd = max(worst_rd, abs(x - y))
            elif isinstance(x, float) and isinstance(y, float) and x != 0:
                worst = max(worst, abs(x - y) / abs(x))
    n = len(b)
    if reworded:
        print(f"{len(reworded)} quantity or why texts reworded (allowed):")
        print("\n".join(reworded))
    if diffs:
        print(f"{len(diffs)} differences in {n} items:")
        print("\n".join(diffs))
        sys.exit(1)
    print(f"{n} items equal: same ids, words and agree flags ({before['agree']} agree, "
          f"{before['disagree']} disagree); largest relative difference of a value {worst:.1e}, "
          f"largest change of a rel_diff {worst_rd:.1e} (tolerance {rtol:g})")


if __name__ == "__main__":
    main()
