# btwsim traffic --traci: SUMO is started without a shell, so hostile paths
# run nothing and paths with spaces work; SUMO's failures are reported with
# its message; the SUMO server never outlives btwsim.
source "$(dirname "$0")/../cli_lib.sh"
set -eo pipefail
# A study under a folder whose name a shell would run, with a space, a
# semicolon and both quotes.
d="$WORK/x\$(touch pwned_dollar) a;touch pwned_semi;b \"q\" 's'"
mkdir -p "$d/sumo_scenarios"
cp -r "$SRC/sumo_scenarios/jinyu" "$d/sumo_scenarios/"
cp -r "$SRC/vtypes" "$d/"
sed 's#sumocfg="[^"]*"#sumocfg="sumo_scenarios/jinyu/jinyu.sumocfg"#' \
  "$SRC/configs/traffic/rho030_nnn.xml" > "$d/study.xml"
hostile_out="$d/c.xml;touch pwned_opt;"
set +e
"$BTW" traffic "$d/study.xml" --traci -o traci --quiet --set traffic.steps=40 --set traffic.warmup=10 \
  --collision-output "$hostile_out" >/dev/null 2>traci_err.txt
rc=$?
set -e
check "hostile paths: --traci run completes ($(head -c 300 traci_err.txt))" test "$rc" = 0 -a -s traci/spacetime.csv
check "hostile paths: no command ran" test -z "$(find "$WORK" -name 'pwned*')"
check "hostile paths: SUMO wrote the collision output under its literal name" test -e "$hostile_out"
"$BTW" traffic "$d/study.xml" -o libsumo --quiet --set traffic.steps=40 --set traffic.warmup=10 >/dev/null
check "hostile paths: --traci equals libsumo" cmp -s <(grep -v '^#' traci/spacetime.csv) <(grep -v '^#' libsumo/spacetime.csv)

# SUMO refuses the scenario: its own message, exit 2 (bad input: SUMO says "Error:"), never SIGPIPE (141)
study=$SRC/configs/traffic/rho015_nnn.xml
sed 's#<processing>#<processing><no-such-option value="1"/>#' "$SRC/sumo_scenarios/jinyu/jinyu.sumocfg" \
  > "$d/sumo_scenarios/jinyu/bad.sumocfg"
sed 's#jinyu.sumocfg#bad.sumocfg#' "$d/study.xml" > "$d/bad.xml"
expect_error "SUMO refuses the scenario under --traci" 2 "SUMO could not load .*bad.sumocfg.*SUMO exited with status 1: Error: .*no-such-option" \
  -- "$BTW" traffic "$d/bad.xml" --traci
check "refused scenario: the partial folder says it failed" test -s out.partial/FAILED
expect_error "no sumo in PATH" 1 "cannot find 'sumo' in PATH" -- env PATH=/nonexistent "$BTW" traffic "$study" --traci
expect_error "sumo-gui without a display" 1 "SUMO could not load .*SUMO exited with status [0-9]+: .*" \
  -- env -u DISPLAY -u WAYLAND_DISPLAY "$BTW" traffic "$study" --gui

# The server does not outlive btwsim: killed with SIGKILL, its SUMO goes too.
alive() {  # PID: running (not a zombie)
  local st
  st=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
  [ -n "$st" ] && [ "$st" != Z ]
}
"$BTW" traffic "$study" --traci -o long --quiet --set traffic.steps=100000 --set traffic.warmup=0 >/dev/null 2>&1 &
btw=$!
sumo_pid=
for _ in $(seq 100); do
  sumo_pid=$(pgrep -P "$btw" -x sumo || true)
  [ -n "$sumo_pid" ] && break
  sleep 0.1
done
check "the SUMO server is btwsim's child" test -n "$sumo_pid"
kill -KILL "$btw"
wait "$btw" 2>/dev/null || true
gone=no
for _ in $(seq 50); do
  if [ -n "$sumo_pid" ] && ! alive "$sumo_pid"; then gone=yes; break; fi
  sleep 0.1
done
check "SUMO ends when btwsim is killed" test "$gone" = yes
# and after a normal run no server is left
"$BTW" traffic "$study" --traci -o short --quiet --set traffic.steps=5 --set traffic.warmup=0 >/dev/null &
btw=$!
sumo_pid=
for _ in $(seq 100); do
  sumo_pid=$(pgrep -P "$btw" -x sumo || true)
  [ -n "$sumo_pid" ] && break
  sleep 0.05
done
wait "$btw"
no_server() { [ -z "$sumo_pid" ] || ! alive "$sumo_pid"; }
check "no SUMO left after a normal run" no_server
finish
