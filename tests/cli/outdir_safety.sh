# The output folder never costs a user a file (issue 9): btwsim removes only
# folders it can prove it wrote (a btwsim MANIFEST listing every file), never
# the current folder, a folder above it, or anything behind a symbolic link;
# an empty -o and a missing parent folder are bad input (exit 2).  With
# --force a folder that is not btwsim's is kept under another name
# (DIR.kept, DIR.kept.1, ...) and the run goes on: nothing is deleted or
# overwritten; links, protected folders and folders being written stay
# refused.
source "$(dirname "$0")/../cli_lib.sh"
# 230 s at 1 kHz: long enough for ISO 2631-1 (no short-record warning)
awk 'BEGIN { print "t,ax,ay,az"; for (i = 0; i < 230000; i++)
  printf "%.3f,%.3f,%.3f,%.3f\n", i / 1000, 0.1 * sin(i / 100), 0.2 * sin(i / 130), sin(i / 10) }' > rec.csv
# refuse NAME REGEX ARGS...: exit 2, one line on stderr matching REGEX
REC=$WORK/rec.csv
refuse() {
  local name=$1 regex=$2; shift 2
  "$BTW" comfort "$REC" "$@" >/dev/null 2>"$WORK/err.txt"
  local rc=$?
  if [ $rc != 2 ]; then fail "$name: exit $rc, expected 2 ($(cat "$WORK/err.txt"))"; return; fi
  if [ "$(grep -c . "$WORK/err.txt")" != 1 ]; then fail "$name: not one line: $(cat "$WORK/err.txt")"; return; fi
  if ! grep -Eq -- "$regex" "$WORK/err.txt"; then fail "$name: '$(cat "$WORK/err.txt")' does not match /$regex/"; return; fi
  pass "$name: $(cat "$WORK/err.txt")"
}

# The issue's case: a user's CSV and notes in '.', and a PROVENANCE of theirs.
mkdir user && cd user
printf 't,ax,ay,az\n0,0,0,0\n' > input.csv
echo "my notes" > notes.txt
echo "# btwsim 0.1.0" > PROVENANCE
refuse "-o ." "output folder '\.': name a new folder" -o .
refuse "-o \$PWD" "is the current folder, a folder above it" -o "$PWD"
refuse "-o .." "output folder '\.\.'" -o ..
refuse "-o \$PWD/.. (above the current folder)" "is the current folder, a folder above it" -o "$(dirname "$PWD")"
check "-o .: the user's files are all there" test -s input.csv -a -s notes.txt -a -s PROVENANCE
check "-o .: nothing new in the folder" test "$(ls -A | wc -l)" = 3
check "-o .: no hidden partial folder beside it" test ! -e ../user.partial -a ! -e ..partial -a ! -e ...partial
cd "$WORK"

# A folder holding a PROVENANCE but no btwsim MANIFEST is not btwsim's.
mkdir mine && echo keep > mine/data.txt && echo "# btwsim" > mine/PROVENANCE
refuse "foreign folder with a PROVENANCE" "'mine' exists and is not a btwsim output" -o mine
check "foreign folder intact" test -s mine/data.txt -a -s mine/PROVENANCE

# The issue's case: an existing mine.partial that is not btwsim's.
mkdir -p other.partial/sub && echo keep > other.partial/sub/data.txt
refuse "foreign DIR.partial" "partial output folder 'other.partial' exists and is not a btwsim output" -o other
check "foreign DIR.partial intact" test -s other.partial/sub/data.txt
check "no DIR made beside it" test ! -e other

# -o '' and --output= are usage errors; a missing parent is named.
refuse "-o ''" "-o '': the output folder name is empty" -o ''
check "-o '': no hidden .partial" test ! -e .partial
refuse "missing parent folder" "output folder 'nodir/sub/out': its parent folder 'nodir/sub' does not exist" -o nodir/sub/out
check "missing parent: nothing made" test ! -e nodir

# A symbolic link named as the output, even to a btwsim folder.
"$BTW" comfort "$REC" -o real --quiet >/dev/null 2>"$WORK/err.txt" || fail "first run: $(cat "$WORK/err.txt")"
ln -s real link
refuse "symlink as output" "output folder 'link' is a symbolic link" -o link
check "symlink: its target intact" test -s real/comfort.csv -a -L link
ln -s real link2.partial
refuse "symlink as DIR.partial" "'link2.partial' is a symbolic link" -o link2

# btwsim's own folders: replaced; with a user's file added, refused.
check "own folder has a MANIFEST" grep -qx "comfort.csv" real/MANIFEST
"$BTW" comfort "$REC" -o real --quiet >/dev/null 2>"$WORK/err.txt"
check "own folder replaced" test $? = 0 -a -s real/comfort.csv -a ! -e real.partial
echo "mine" > real/notes.txt
refuse "own folder with a user's file" "'real' holds 'notes.txt', which btwsim did not write" -o real
check "the user's file in it kept" test -s real/notes.txt -a -s real/comfort.csv

# --force keeps what btwsim did not write under a new name and goes on.
force_ok() { # NAME DIR: the run with --force succeeds and warns of DIR.kept*
  local name=$1 dir=$2
  "$BTW" comfort "$REC" -o "$dir" --force >/dev/null 2>"$WORK/err.txt"
  local rc=$?
  if [ $rc != 0 ]; then fail "$name: exit $rc ($(cat "$WORK/err.txt"))"; return; fi
  if ! grep -q "(--force); btwsim writes a new" "$WORK/err.txt"; then fail "$name: no warning: $(cat "$WORK/err.txt")"; return; fi
  pass "$name: $(grep -- '--force' "$WORK/err.txt")"
}
force_ok "--force on a foreign folder" mine
check "--force: the foreign folder kept whole as mine.kept" test -s mine.kept/data.txt -a -s mine.kept/PROVENANCE
check "--force: mine is btwsim's now" grep -qx "comfort.csv" mine/MANIFEST
echo keep2 > mine/extra.txt
force_ok "--force on btwsim's folder with a user's file" mine
check "--force: the second keep is mine.kept.1, the first untouched" \
  test -s mine.kept.1/extra.txt -a -s mine.kept.1/comfort.csv -a -s mine.kept/data.txt
force_ok "--force on a foreign DIR.partial" other
check "--force: other.partial kept as other.partial.kept" test -s other.partial.kept/sub/data.txt -a -s other/comfort.csv
refuse "--force on a symbolic link" "output folder 'link' is a symbolic link" -o link --force
check "--force on a link: the link and target intact" test -L link -a -s real/comfort.csv
mkdir sub && cd sub
refuse "--force on the current folder" "is the current folder, a folder above it" -o "$PWD" --force
cd "$WORK"
finish
