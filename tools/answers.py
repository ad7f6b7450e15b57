#!/usr/bin/python3
"""Compare (or regenerate) a btwsim answer file against a run's outputs.

    answers.py check  ANSWERS OUTDIR    exit 1 when a figure is off its tolerance
    answers.py update ANSWERS OUTDIR    rewrite the VALUE column from OUTDIR

An answer file (SUMO's TextTest / SUNDIALS' .out habit) lists selected
figures of a run, one a line:

    FILE  WHAT  VALUE  TOLERANCE  # why this tolerance

FILE is an output file of the run (CSV with '#' header lines, or JSON).
WHAT, for a CSV file:
    COL@N            column COL of the N-th data row (1-based)
    COL@KEY=V[,K=V]  column COL of the first row whose KEY column is V (all given)
    max(COL) min(COL) absmax(COL) mean(COL) sum(COL)   over every data row
    rows             the number of data rows
and, for a JSON file, a path: key.key[index].key.
TOLERANCE: rel=R, abs=A or rel=R,abs=A; the figure passes when
|got - want| <= A + R |want|.  'exact' compares the text.  Every line must
say why its tolerance is what it is (after ' #').  A VALUE with spaces is
quoted ("very uncomfortable").  Standard library only.
"""
import csv
import json
import math
import re
import shlex
import sys


def parse_line(line):
    """[FILE, WHAT, VALUE, TOLERANCE], the why; None for a comment line."""
    if line.lstrip().startswith("#"):
        return None, None
    body, _, why = line.partition(" #")
    f = shlex.split(body)
    if not f:
        return None, None
    if len(f) != 4 or not why.strip():
        raise ValueError("expected FILE WHAT VALUE TOLERANCE # why, got: " + line.strip())
    return f, why


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(l for l in fh if not l.startswith("#")))
    if not rows:
        raise ValueError(path + ": no header")
    return rows[0], rows[1:]


def csv_figure(path, what, cache):
    if path not in cache:
        cache[path] = read_csv(path)
    head, rows = cache[path]

    def col(name):
        if name not in head:
            raise ValueError("%s: no column %r (has %s)" % (path, name, ", ".join(head)))
        return head.index(name)

    if what == "rows":
        return str(len(rows))
    m = re.fullmatch(r"(max|min|absmax|mean|sum)\((.+)\)", what)
    if m:
        c = col(m.group(2))
        v = [float(r[c]) for r in rows if r[c] != ""]
        if not v:
            raise ValueError("%s: column %r is empty" % (path, m.group(2)))
        fn = m.group(1)
        x = {"max": max, "min": min, "sum": math.fsum}.get(fn)
        if x:
            return repr(x(v))
        if fn == "absmax":
            return repr(max(abs(t) for t in v))
        return repr(math.fsum(v) / len(v))
    name, _, sel = what.partition("@")
    c = col(name)
    if re.fullmatch(r"[0-9]+", sel):
        n = int(sel)
        if not 1 <= n <= len(rows):
            raise ValueError("%s: row %d of %d" % (path, n, len(rows)))
        return rows[n - 1][c]
    conds = [kv.split("=", 1) for kv in sel.split(",")]
    for r in rows:
        if all(r[col(k)] == v for k, v in conds):
            return r[c]
    raise ValueError("%s: no row with %s" % (path, sel))


def json_figure(path, what, cache):
    if path not in cache:
        with open(path) as fh:
            cache[path] = json.load(fh)
    x = cache[path]
    for part in re.findall(r"[^.\[\]]+|\[[0-9]+\]", what):
        x = x[int(part[1:-1])] if part.startswith("[") else x[part]
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return json.dumps(x)
    return repr(x)


def figure(outdir, f, what, cache):
    path = outdir + "/" + f
    return (json_figure if f.endswith(".json") else csv_figure)(path, what, cache)


def within(got, want, tol):
    if tol == "exact":
        return got == want
    a = r = 0.0
    for part in tol.split(","):
        k, _, v = part.partition("=")
        if k == "rel":
            r = float(v)
        elif k == "abs":
            a = float(v)
        else:
            raise ValueError("tolerance %r: expected rel=R, abs=A or exact" % tol)
    g, w = float(got), float(want)
    return abs(g - w) <= a + r * abs(w)


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("check", "update"):
        sys.exit(__doc__)
    mode, answers, outdir = sys.argv[1:]
    lines = open(answers).read().splitlines()
    cache, bad, out, n = {}, 0, [], 0
    for line in lines:
        f, why = parse_line(line)
        if not f:
            out.append(line)
            continue
        n += 1
        try:
            got = figure(outdir, f[0], f[1], cache)
        except (OSError, ValueError, KeyError, IndexError) as e:
            print("FAIL: %s %s: %s" % (f[0], f[1], e))
            bad += 1
            out.append(line)
            continue
        if mode == "update":
            if f[2] != got:
                print("%s %s: %s -> %s" % (f[0], f[1], f[2], got))
            out.append("  ".join([f[0], f[1], shlex.quote(got), f[3]]) + "  #" + why)
        elif within(got, f[2], f[3]):
            print("ok: %s %s = %s (answer %s, %s)" % (f[0], f[1], got, f[2], f[3]))
        else:
            print("FAIL: %s %s = %s, answer %s (%s)" % (f[0], f[1], got, f[2], f[3]))
            bad += 1
    if n == 0:
        print("FAIL: %s has no figure" % answers)
        bad += 1
    if mode == "update" and not bad:
        with open(answers, "w") as fh:
            fh.write("\n".join(out) + "\n")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
