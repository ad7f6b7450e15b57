#!/bin/bash
# configs/paper/: every case file is valid (xmllint against configs/btwsim.xsd),
# names the paper's table or figure in its header, and equals
# configs/default.xml with exactly the five attributes of one tuple of
# configs/paper/paper.sweep.xml changed (occupancy, lambda2, U, year, seat;
# plus its name and the network's path, one folder deeper); the files and
# the sweep's tuples correspond one to one, so the sweep runs the files'
# cases.  `btwsim sweep --list` accepts the paper sweep (every case loaded
# and validated) and lists 11 tuples x 3 seeds.
source "$(dirname "$0")/../cli_lib.sh"
P=$SRC/configs/paper
for f in "$P"/*.xml; do
  xmllint --noout --schema "$SRC/configs/btwsim.xsd" "$f" 2> xl.err || fail "$(basename "$f") does not validate: $(cat xl.err)"
done
$PY - "$SRC" <<'PY' || fail "the paper's case files and paper.sweep.xml disagree"
import glob, os, re, sys, xml.etree.ElementTree as ET
src = sys.argv[1]; P = src + "/configs/paper"
sw = ET.parse(P + "/paper.sweep.xml").getroot()
assert sw.get("study") == "../default.xml"
zp = {p.get("path"): p.get("values").split() for p in sw.find("zip")}
paths = ["traffic.occupancy", "traffic.rule.lambda2", "wind.U", "road.year", "run.seat"]
assert list(zp) == paths, list(zp)
tuples = list(zip(*[zp[p] for p in paths]))
def get(root, path):
    *els, attr = path.split(".")
    n = root
    for e in els: n = n.find(e)
    return n, attr
def canon(root):
    for el in root.iter():
        el.tail = el.text = None
    return ET.tostring(root)
seen = []
for f in sorted(glob.glob(P + "/*.xml")):
    if f.endswith(".sweep.xml"): continue
    text = open(f).read()
    head = text[:text.index("<btwsim")]
    assert re.search(r"Table [3-8]|Fig\. \d+|Section 4\.\d", head), f + ": no table/figure in its header"
    case = ET.fromstring(text[text.index("<btwsim"):])
    t = tuple(get(case, p)[0].get(get(case, p)[1]) for p in paths)
    assert t in tuples, (f, t)
    seen.append(t)
    base = ET.parse(src + "/configs/default.xml").getroot()
    for p, v in zip(paths, t):
        n, a = get(base, p); n.set(a, v)
    base.set("name", case.get("name"))
    tr = base.find("traffic"); tr.set("sumocfg", "../" + tr.get("sumocfg"))
    assert canon(base) == canon(case), f + ": differs from default.xml beyond its tuple"
assert sorted(seen) == sorted(tuples) and len(set(seen)) == len(seen), (seen, tuples)
print(f"{len(seen)} case files = the sweep's {len(tuples)} tuples")
PY
pass "case files = default.xml + one tuple of paper.sweep.xml each"
"$BTW" sweep "$P/paper.sweep.xml" --list > list.txt 2> list.err || fail "--list exited $?: $(cat list.err)"
[ "$(wc -l < list.txt)" = 33 ] || fail "--list: $(wc -l < list.txt) cases, expected 33"
grep -q '^0.07_0.05_17.6_13_simplified_s3 --seed 3 --set traffic.occupancy=0.07 --set traffic.rule.lambda2=0.05 --set wind.U=17.6 --set road.year=13 --set run.seat=simplified$' list.txt ||
  fail "--list: $(head -3 list.txt)"
[ -e paper.sweep.out ] && fail "--list made a folder"
finish
