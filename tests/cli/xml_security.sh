#!/bin/bash
# Every XML file btwsim reads itself is parsed without network access,
# without external entities or DTD loading and without entity expansion:
# for each kind of file — the study, a vType file, a bridge description
# (alone and named by a study), the SUMO network of the deck, the route
# file of prescribed traffic, the .sumocfg and the net and route files it
# names — an XXE payload (an external entity reading a local file), an
# external DTD (local, and over the network to an unroutable address: no
# wait) and a billion-laughs document are refused with one line naming the
# file, exit 2, no output folder, and nothing of the "secret" file read.
# An undecodable document gives one line too (libxml2 wrote its encoding
# errors to stderr itself).
source "$(dirname "$0")/../cli_lib.sh"
echo "TOP-SECRET-42" > secret.txt
echo '<!ENTITY % s SYSTEM "file://'"$WORK"'/secret.txt"><!ENTITY leak "%s;">' > evil.dtd

# payload KIND ROOT: a document with root ROOT carrying the attack KIND
payload() {
  local kind=$1 root=$2
  echo '<?xml version="1.0"?>'
  case $kind in
    xxe) echo "<!DOCTYPE $root [<!ENTITY xxe SYSTEM \"file://$WORK/secret.txt\">]>"
         echo "<$root>&xxe;</$root>";;
    dtd) echo "<!DOCTYPE $root SYSTEM \"file://$WORK/evil.dtd\">"
         echo "<$root>&leak;</$root>";;
    net) echo "<!DOCTYPE $root SYSTEM \"http://192.0.2.1/evil.dtd\">"
         echo "<$root/>";;
    laughs) echo "<!DOCTYPE $root ["
            echo '<!ENTITY l0 "lollollollollollollollollollol">'
            for i in 1 2 3 4 5 6 7 8 9; do
              printf '<!ENTITY l%d "' $i; for _ in 1 2 3 4 5 6 7 8 9 10; do printf '&l%d;' $((i - 1)); done; echo '">'
            done
            echo "]>"
            echo "<$root name=\"&l9;\">&l9;</$root>";;
  esac
}

# refused NAME FILE WHAT -- command: every payload written to FILE (root
# ROOT=$ROOT) must be refused as "FILE:2: <!DOCTYPE> is not accepted in a WHAT"
refused() {
  local name=$1 file=$2 what=$3; shift 4
  for kind in xxe dtd net laughs; do
    payload $kind "$ROOT" > "$file"
    expect_error "$name, $kind" 2 "$(basename "$file"):2: <!DOCTYPE> is not accepted in a $what: btwsim reads plain XML" \
      -- timeout 60 "$@"
    if grep -q "TOP-SECRET" stdout.txt stderr.txt; then fail "$name, $kind: the secret file was read"; fi
  done
}

BEAM=$SRC/configs/bridges/ss_beam.xml
VT=$SRC/vtypes/classes.xml

# the study itself
ROOT=btwsim refused "study" study.xml "study file" -- "$BTW" ride --quiet study.xml

# a vType file named by the study
cat > ride.xml <<XML
<btwsim seed="1"><road year="8" length="200" lanes="1"/><ride vtypes="evil_vtypes.xml" vtype="sedan" speed="20" duration="1"/></btwsim>
XML
ROOT=routes refused "vType file" evil_vtypes.xml "vType file" -- "$BTW" ride --quiet ride.xml

# a bridge description, alone and named by a study
ROOT=bridge refused "bridge file" evil_bridge.xml "study file" -- "$BTW" modes --quiet evil_bridge.xml
cat > run_bridge.xml <<XML
<btwsim><bridge file="evil_bridge.xml"/><road year="8" length="400"/>
<run dt="0.002"><prescribed deckStart="100"><vehicle vtype="sedan" lane="0" front="50" speed="20"/></prescribed></run></btwsim>
XML
ROOT=bridge refused "bridge file of a study" evil_bridge.xml "study file" -- "$BTW" run --quiet run_bridge.xml

# the SUMO network of the deck
sed 's#<deck #<deck net="evil.net.xml" #' "$BEAM" > beam_net.xml
ROOT=net refused "deck network" evil.net.xml "SUMO network" -- "$BTW" modes --quiet beam_net.xml

# the route file of prescribed traffic
cat > run_routes.xml <<XML
<btwsim><bridge file="$BEAM"/><road year="8" length="400"/>
<run dt="0.002"><prescribed deckStart="100" routes="evil.rou.xml"/></run></btwsim>
XML
ROOT=routes refused "prescribed route file" evil.rou.xml "SUMO route file" -- "$BTW" run --quiet run_routes.xml

# the .sumocfg, and the net and route files it names (given to SUMO only
# after btwsim parsed them)
mkdir -p ring
cp "$SRC"/sumo_scenarios/short_ring/short_ring.net.xml ring/
traffic_study() { # $1: sumocfg
  cat > traffic.xml <<XML
<btwsim seed="1"><traffic sumocfg="$1" route="approach_in bridge approach_out" boundary="periodic" occupancy="0.1" steps="5">
<mix><class vtype="sedan" share="1"/></mix></traffic></btwsim>
XML
}
traffic_study ring/evil.sumocfg
ROOT=configuration refused "sumocfg" ring/evil.sumocfg "SUMO configuration" -- "$BTW" traffic --quiet traffic.xml
cat > ring/ring.sumocfg <<XML
<configuration><input><net-file value="short_ring.net.xml"/><route-files value="evil.rou.xml"/>
<additional-files value="$VT"/></input></configuration>
XML
traffic_study ring/ring.sumocfg
ROOT=routes refused "route file of the sumocfg" ring/evil.rou.xml "SUMO input file" -- "$BTW" traffic --quiet traffic.xml
cat > ring/net.sumocfg <<XML
<configuration><input><net-file value="evil.net.xml"/></input></configuration>
XML
traffic_study ring/net.sumocfg
ROOT=net refused "net file of the sumocfg" ring/evil.net.xml "SUMO input file" -- "$BTW" traffic --quiet traffic.xml

# bytes the declared encoding cannot decode: one line, naming the file
printf '<?xml version="1.0" encoding="ISO-2022-JP"?>\n<btwsim name="\xac\x65 \x34"/>\n' > enc.xml
expect_error "undecodable study" 2 "enc.xml:2: malformed study file \(input conversion failed" -- "$BTW" ride --quiet enc.xml
finish
