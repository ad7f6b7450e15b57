#!/bin/bash
# `btwsim sweep`: a 2 x 2 sweep (occupancy x seat model) of short runs on
# the short ring gives the same table run serially, with --jobs 2 and with
# `mpirun -np 2` (byte for byte apart from wall_s, the last column; JSON
# likewise apart from its wall_s); the table's cells are the case folders'
# own summary.json values; the cases did get their values (the two
# occupancies give different bridge peaks, the seat model different truck
# comfort); the folder holds what docs/sweep.md lists.
source "$(dirname "$0")/../cli_lib.sh"
set -e
SHORT_RING_SETTLE=2 short_ring_study 20 60 6 'length="330"' > ring.xml
cat > s.sweep.xml <<'XML'
<sweep name="ring 2x2" study="ring.xml">
  <param path="traffic.occupancy" values="0.2 0.3"/>
  <param path="run.seat" values="present simplified"/>
</sweep>
XML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
"$BTW" sweep s.sweep.xml -o serial 2> serial.err || die "serial sweep exited $?: $(cat serial.err)"
"$BTW" sweep s.sweep.xml -o jobs --jobs 2 2> jobs.err || die "--jobs 2 sweep exited $?: $(cat jobs.err)"
# Under AddressSanitizer, Open MPI's own allocations at MPI_Init (in
# components it dlcloses at exit, so no suppression can name them) are
# reported as leaks: leak checking is off for the MPI run only; the serial
# and --jobs runs above check the same code (and the cases) with it on.
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" \
  mpirun -np 2 --oversubscribe "$BTW" sweep s.sweep.xml -o mpi > mpi.out 2> mpi.err ||
  die "mpirun -np 2 sweep exited $?: $(cat mpi.err mpi.out)"
grep -q 'on 2 MPI ranks' mpi.err || die "the MPI sweep did not run on 2 ranks: $(cat mpi.err)"

for d in serial jobs mpi; do
  for f in SWEEP sweep.csv sweep.json cases/0.2_present_s4/summary.json cases/0.3_simplified_s4.log \
           cases/0.3_simplified_s4.key; do
    [ -f "$d/$f" ] || die "$d/$f missing: $(ls -R $d | head -30)"
  done
  [ "$(grep -c '^sweep: \[[1-4]/4\] .* ok, ' $d.err)" = 4 ] || die "$d: not one progress line per case: $(cat $d.err)"
done
grep -q '^case,status,traffic.occupancy,run.seat,seed,midspan.max_abs_w_m,midspan.max_abs_v_m,midspan.max_abs_theta_rad,midspan.max_abs_aw_ms2,midspan.max_abs_av_ms2,heavy_truck.crossings,heavy_truck.iso.mean_awx_ms2,heavy_truck.iso.mean_awy_ms2,heavy_truck.iso.mean_awz_ms2,heavy_truck.iso.mean_av_ms2,heavy_truck.iso.p95_av_ms2,heavy_truck.iso.band_of_mean,heavy_truck.paper.mean_awx_ms2,.*,wall_s$' serial/sweep.csv ||
  die "sweep.csv header: $(grep -v '^#' serial/sweep.csv | head -1)"
no_wall() { sed 's/,[^,]*$//' "$1"; }
for d in jobs mpi; do
  cmp <(no_wall serial/sweep.csv) <(no_wall $d/sweep.csv) || die "sweep.csv differs, serial vs $d: $(diff <(no_wall serial/sweep.csv) <(no_wall $d/sweep.csv))"
  cmp <(sed 's/"wall_s": [^,]*,//' serial/sweep.json) <(sed 's/"wall_s": [^,]*,//' $d/sweep.json) || die "sweep.json differs, serial vs $d"
done
pass "same table serially, with --jobs 2 and mpirun -np 2"

$PY - serial <<'PY' || die "table check"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(l for l in open(d + "/sweep.csv") if not l.startswith("#")))
J = json.load(open(d + "/sweep.json"))
assert [r["case"] for r in rows] == ["0.2_present_s4", "0.2_simplified_s4", "0.3_present_s4", "0.3_simplified_s4"], rows
assert J["parameters"] == ["traffic.occupancy", "run.seat"] and J["complete"] is True
for r, jc in zip(rows, J["cases"]):
    assert r["status"] == "ok" and jc["status"] == "ok" and r["seed"] == "4", r
    S = json.load(open(f"{d}/cases/{r['case']}/summary.json"))
    assert S["seed"] == 4 and float(r["traffic.occupancy"]) == S["occupancy"], (r, S["occupancy"])
    for k in ("max_abs_w_m", "max_abs_v_m", "max_abs_theta_rad", "max_abs_aw_ms2", "max_abs_av_ms2"):
        assert float(r["midspan." + k]) == S["bridge"]["midspan"][k], k
        assert jc["bridge"]["midspan"][k] == S["bridge"]["midspan"][k]
    for c, C in S["classes"].items():
        assert int(r[c + ".crossings"]) == C["crossings"]
        for v in ("iso", "paper"):
            m = C[v]["mean"]
            for i, a in enumerate(("awx", "awy", "awz", "av")):
                cell = r[f"{c}.{v}.mean_{a}_ms2"]
                assert (cell == "" and m[i] is None) or float(cell) == m[i], (c, v, a)
            assert r[f"{c}.{v}.band_of_mean"] == C[v]["band_of_mean"]
            assert jc["classes"][c][v]["mean"] == m
# the values reached the runs
by = {r["case"]: r for r in rows}
assert by["0.2_present_s4"]["midspan.max_abs_w_m"] != by["0.3_present_s4"]["midspan.max_abs_w_m"]
assert by["0.2_present_s4"]["heavy_truck.iso.mean_awy_ms2"] != by["0.2_simplified_s4"]["heavy_truck.iso.mean_awy_ms2"]
PY
pass "cells are the case folders' summary.json values; occupancy and seat reached the runs"
finish
