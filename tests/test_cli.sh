#!/bin/sh
# Tests of the animix command-line tool: every subcommand, exit codes (0 ok,
# 1 data or I/O error, 2 usage error), the one-line error messages, the exact
# CSV format, --help. Part one uses files made here (a hand-written JSON
# asset and the embedded character); part two the shared test files, skipped
# with a message when the folder is absent.
# usage: test_cli.sh ANIMIX [SHARED_DATA_DIR]
set -u

ANIMIX=$1
DATA=${2:-}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/animix-cli.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT INT TERM
OUT=$TMP/out
ERR=$TMP/err
passed=0
failed=0
export ANIMIX_PROGRESS=never

fail() {
    failed=$((failed + 1))
    echo "FAIL: $*"
    if [ -s "$ERR" ]; then sed 's/^/    stderr: /' "$ERR" | head -5; fi
}
pass() { passed=$((passed + 1)); }

# run ARGS...: runs animix, keeps its exit status in $rc, output in $OUT / $ERR.
run() {
    "$ANIMIX" "$@" >"$OUT" 2>"$ERR"
    rc=$?
}

# check_rc CODE WHAT
check_rc() {
    if [ "$rc" -eq "$1" ]; then pass; else fail "$2: exit status $rc, expected $1"; fi
}

# check_error CODE REGEX WHAT: the status, and exactly one stderr line matching REGEX.
check_error() {
    check_rc "$1" "$3"
    lines=$(wc -l <"$ERR")
    if [ "$lines" -eq 1 ] && grep -Eq -- "$2" "$ERR"; then pass; else fail "$3: stderr is not one line matching /$2/"; fi
}

# check_ok WHAT: status 0 and nothing on stderr.
check_ok() {
    check_rc 0 "$1"
    if [ -s "$ERR" ]; then fail "$1: unexpected stderr"; else pass; fi
}

# check_contains REGEX WHAT: stdout matches.
check_contains() {
    if grep -Eq -- "$1" "$OUT"; then pass; else fail "$2: stdout has no /$1/"; fi
}

# check_same FILE WHAT: stdout is exactly FILE.
check_same() {
    if cmp -s "$1" "$OUT"; then pass; else
        fail "$2: output differs"
        diff "$1" "$OUT" | head -10 | sed 's/^/    /'
    fi
}

# check_close FILE TOL WHAT: stdout is the CSV table FILE (same rows, times,
# channels and types) with every value component within TOL, quaternions up to sign.
check_close() {
    if awk -F, -v tol="$2" '
        function worst(a, b, sign,   n, m, i, x, y, d, w) {
            n = split(a, x, " "); m = split(b, y, " "); if (n != m) return 1e30
            w = 0; for (i = 1; i <= n; i++) { d = x[i] - sign * y[i]; if (d < 0) d = -d; if (d > w) w = d }
            return w
        }
        NR == FNR { want[FNR] = $0; rows = FNR; next }
        {
            if (!(FNR in want)) exit 1
            split(want[FNR], w, ","); if (w[1] != $1 || w[2] != $2 || w[3] != $3) exit 1
            d = worst(w[4], $4, 1); if ($3 == "quat") { e = worst(w[4], $4, -1); if (e < d) d = e }
            if (d > tol) exit 1
            seen = FNR
        }
        END { exit !(seen == rows) }' "$1" "$OUT"; then pass; else
        fail "$3: output differs beyond $2"
        diff "$1" "$OUT" | head -6 | sed 's/^/    /'
    fi
}

# check_png FILE WHAT
check_png() {
    if [ -s "$1" ] && [ "$(head -c 4 "$1" | tail -c 3)" = "PNG" ]; then pass; else fail "$2: $1 is not a PNG"; fi
}

# A JSON document is valid (when python3 is around to tell).
check_json() {
    if command -v python3 >/dev/null 2>&1; then
        if python3 -m json.tool "$OUT" >/dev/null 2>&1; then pass; else fail "$1: invalid JSON"; fi
    fi
}

# ---------------------------------------------------------------------------
# Part one: files made here.

cat >"$TMP/box.json" <<'EOF'
{
  "format": "animix", "version": 1,
  "animations": [
    {"name": "slide", "tracks": {
      "Box.weight": {"kind": "linear", "type": "float", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 10}]},
      "Box.pos": {"kind": "linear", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}, {"t": 1, "v": [1, 2, -4]}]},
      "Box.rotquat": {"kind": "constant", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1]}, {"t": 0.5, "v": [0, 1, 0, 0]}]},
      "Box.count": {"kind": "linear", "type": "int", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 100}]},
      "Box.color": {"kind": "linear", "type": "rgba", "keys": [{"t": 0, "v": [0, 0, 0, 255]}, {"t": 1, "v": [255, 128, 0, 255]}]},
      "Box.visible": {"kind": "constant", "type": "bool", "keys": [{"t": 0, "v": true}, {"t": 0.5, "v": false}]},
      "Box.label": {"kind": "constant", "type": "string", "keys": [{"t": 0, "v": "start"}, {"t": 0.5, "v": "a \"quoted\", text"}]}
    }},
    {"name": "hold", "tracks": {"Box.weight": {"kind": "constant", "type": "float", "keys": [{"t": 0, "v": 20}, {"t": 2, "v": 20}]}}}
  ]
}
EOF
BOX=$TMP/box.json

# ---- top level ----
run
check_error 2 "^animix: missing command \(see 'animix --help'\)$" "no command"
run --help
check_ok "animix --help"
check_contains "^usage: animix <command>" "animix --help"
run --version
check_ok "animix --version"
check_contains "^animix [0-9]+\.[0-9]+" "animix --version"
run frobnicate
check_error 2 "^animix: unknown command 'frobnicate'" "unknown command"

# ---- --help on every command ----
for cmd in info sample mix convert additive compress plot render bench demo; do
    run "$cmd" --help
    check_ok "$cmd --help"
    check_contains "^usage: animix $cmd" "$cmd --help"
    run help "$cmd"
    check_ok "help $cmd"
    run "$cmd" --no-such-option
    check_error 2 "^animix: $cmd: unknown option '--no-such-option' \(see 'animix $cmd --help'\)$" \
        "$cmd: unknown option"
done

# ---- sample: the exact CSV format, every value type ----
cat >"$TMP/expected.csv" <<'EOF'
time,channel,type,value
0,Box.color,rgba,0 0 0 255
0,Box.count,int,0
0,Box.label,string,start
0,Box.pos,vec3,0 0 0
0,Box.rotquat,quat,0 0 0 1
0,Box.visible,bool,true
0,Box.weight,float,0
0.5,Box.color,rgba,128 64 0 255
0.5,Box.count,int,50
0.5,Box.label,string,"a ""quoted"", text"
0.5,Box.pos,vec3,0.5 1 -2
0.5,Box.rotquat,quat,0 1 0 0
0.5,Box.visible,bool,false
0.5,Box.weight,float,5
1,Box.color,rgba,255 128 0 255
1,Box.count,int,100
1,Box.label,string,"a ""quoted"", text"
1,Box.pos,vec3,1 2 -4
1,Box.rotquat,quat,0 1 0 0
1,Box.visible,bool,false
1,Box.weight,float,10
EOF
run sample "$BOX" --at 1,0.5,0,0.5
check_ok "sample --at (unsorted, repeated)"
check_same "$TMP/expected.csv" "sample CSV, sorted by time then channel"

run sample "$BOX" --at 0,0.5,1 -o "$TMP/written.csv"
check_ok "sample -o"
if cmp -s "$TMP/expected.csv" "$TMP/written.csv"; then pass; else fail "sample -o: file differs"; fi

# Time selection: T0, T0+DT, ... while <= T1, then T1.
run sample "$BOX" --from 0 --to 1 --step 0.3 --channel Box.weight
check_ok "sample --from --to --step"
printf 'time,channel,type,value\n0,Box.weight,float,0\n0.3,Box.weight,float,3\n0.6,Box.weight,float,6\n0.9,Box.weight,float,9\n1,Box.weight,float,10\n' >"$TMP/steps.csv"
check_same "$TMP/steps.csv" "time selection rule"
run sample "$BOX" --channel 'Box.w*'
check_ok "sample default times"
if [ "$(wc -l <"$OUT")" -eq 32 ]; then pass; else fail "default times: begin to end by 1/30 s is 31 rows"; fi
run sample "$BOX" --from 0.25 --to 0.25 --channel Box.weight
check_contains "^0.25,Box.weight,float,2.5$" "--from = --to"
run sample "$BOX" --at 2 --channel Box.weight
check_contains "^2,Box.weight,float,10$" "default wrap clamp"
run sample "$BOX" --at 1.5 --wrap repeat --channel Box.weight
check_contains "^1.5,Box.weight,float,5$" "--wrap repeat"
run sample "$BOX" --anim hold --at 1
check_contains "^1,Box.weight,float,20$" "--anim"
run sample "$BOX" --at 0.5 --format json
check_ok "sample --format json"
check_json "sample JSON"
check_contains '"Box.label": "a \\"quoted\\", text"' "sample JSON strings"
check_contains '"Box.pos": \[0.5, 1, -2\]' "sample JSON vectors"

# ---- sample: errors ----
run sample "$TMP/missing.json"
check_error 1 "^animix: $TMP/missing.json: cannot read: " "missing file"
run sample "$BOX" --anim Jump
# The file's animations, closest first (edit distances, case ignored, counted
# by hand: Jump-hold 4, Jump-slide 5; nope-hold 3, nope-slide 4; Jump-run 3,
# Jump-walk 4, Jump-bow 4 (walk comes first in the file), Jump-shoot 5;
# Jump-Run 3, Jump-Walk 4, Jump-Survey 5).
check_error 1 "^animix: $BOX: animation 'Jump' not found; the file has 'hold', 'slide' \(closest first\)$" "unknown animation"
run sample "$BOX" --channel 'Nothing*'
check_error 1 "no animated channel matches 'Nothing\*'" "no matching channel"
run sample
check_error 2 "^animix: sample: missing FILE" "sample without FILE"
run sample "$BOX" "$BOX"
check_error 2 "unexpected argument" "sample with two files"
run sample "$BOX" --format xml
check_error 2 "--format: 'xml' is not one of csv, json" "bad --format"
run sample "$BOX" --wrap sideways
check_error 2 "--wrap: 'sideways' is not one of clamp, repeat" "bad --wrap"
run sample "$BOX" --at 0,x
check_error 2 "--at: 'x' is not a finite number" "bad --at"
run sample "$BOX" --step 0
check_error 2 "--step: must be greater than 0" "zero --step"
run sample "$BOX" --from 2 --to 1
check_error 2 "--from 2 is after --to 1" "--from after --to"
run sample "$BOX" --at 1 --from 0
check_error 2 "--at cannot be combined" "--at with --from"
run sample "$BOX" --anim slide --anim hold
check_error 2 "--anim given twice" "repeated option"
run sample "$BOX" --from
check_error 2 "--from needs a value" "missing value"
run sample "$BOX" --at nan
check_error 2 "not a finite number" "NaN time"

# ---- mix ----
run mix "$BOX" --slot slide:0.25 --slot hold:0.75 --at 0.5 --channel Box.weight --channel Box.pos
check_ok "mix two slots"
printf 'time,channel,type,value\n0.5,Box.pos,vec3,0.125 0.25 -0.5\n0.5,Box.weight,float,16.25\n' >"$TMP/mix.csv"
check_same "$TMP/mix.csv" "mix weighted mean (a missing track counts as the rest value)"
run mix "$BOX" --slot slide:1:0.25 --at 0.5 --channel Box.weight
check_contains "^0.5,Box.weight,float,2.5$" "mix offset: begin + (t - OFFSET)"
run mix "$BOX" --slot slide --at 1.5 --channel Box.weight
check_contains "^1.5,Box.weight,float,5$" "mix default wrap repeat"
run mix "$BOX" --slot slide --at 1.5 --wrap clamp --channel Box.weight
check_contains "^1.5,Box.weight,float,10$" "mix --wrap clamp"
run mix "$BOX" --slot slide:0.5 --slot hold:0.5 --sync --at 0,0.5 --format json
check_ok "mix --sync --format json"
check_json "mix JSON"
check_contains '"sync": true' "mix JSON header"
run mix "$BOX"
check_error 2 "at least one --slot" "mix without --slot"
run mix "$BOX" --slot slide --slot hold --slot slide --slot hold --slot slide --slot hold --slot slide --slot hold --slot slide
check_error 2 "at most 8 --slot" "mix with 9 slots"
run mix "$BOX" --slot Jump:0.5
check_error 1 "^animix: $BOX: animation 'Jump' not found; the file has 'hold', 'slide' \(closest first\)$" "mix unknown animation"
run mix "$BOX" --slot slide --template upper@0
check_error 1 "template 'upper' not found" "mix unknown template"
run mix "$BOX" --slot slide --template upper@1
check_error 2 "there is no slot 1" "mix template on a missing slot"
run mix "$BOX" --slot slide --mask Spine@9
check_error 2 "--mask: '9' is not a whole number from 0 to 7" "mix bad slot number"
run mix "$BOX" --slot slide --mask Spine
check_error 2 "expected NAME@SLOT" "mix mask without slot"
run mix "$BOX" --slot slide --mask Spine@0
check_error 1 "bone 'Spine': the file has no skeleton" "mix mask without skeleton"

# ---- the embedded character ----
run demo --save "$TMP/char.amx"
check_ok "demo --save .amx"
run demo --save "$TMP/char.json"
check_ok "demo --save .json"
run demo --save "$TMP/char.txt"
check_error 2 "OUT must end in .amx or .json" "demo --save bad extension"
CHAR=$TMP/char.amx

run info "$CHAR"
check_ok "info .amx"
check_contains "^format: amx$" "info format"
check_contains "^animations: 4$" "info animations"
check_contains "^  walk +0 +1 +13 " "info walk row"
check_contains "^  character: 28 bones$" "info skeleton"
check_contains "^  upper_body: " "info template"
check_contains "LeftUpLeg.rotquat +quat +bezier,tcb$" "info track kinds"
check_contains "RightForeArm.rotquat +quat +constant,linear$" "info constant keys"
run info "$CHAR" --format json
check_ok "info --format json"
check_json "info JSON"
run info "$CHAR" -o "$TMP/info.txt"
check_ok "info -o"
run info "$CHAR" --format yaml
check_error 2 "not one of text, json" "info bad format"

# Per-bone mix: the masked slots give each animation's own values on its part.
run mix "$CHAR" --slot run --slot shoot --mask-invert Spine@0 --mask Spine@1 --at 0.3 \
    --channel LeftUpLeg.rotquat --channel RightArm.rotquat
check_ok "mix --mask / --mask-invert"
cp "$OUT" "$TMP/masked.csv"
run sample "$CHAR" --anim run --at 0.3 --channel LeftUpLeg.rotquat
lower=$(tail -n 1 "$OUT")
run sample "$CHAR" --anim shoot --at 0.3 --channel RightArm.rotquat
upper=$(tail -n 1 "$OUT")
if grep -qxF -- "$lower" "$TMP/masked.csv" && grep -qxF -- "$upper" "$TMP/masked.csv"; then pass; else
    fail "per-bone mix differs from the animations alone"
fi
run mix "$CHAR" --slot run --slot shoot --template upper_body@1 --at 0.3 --channel RightArm.rotquat
check_ok "mix --template"
run mix "$CHAR" --slot run --template upper_body@0 --mask Spine@0
check_error 2 "not both" "mix template and mask on one slot"
run mix "$CHAR" --slot run --mask NoSuchBone@0
check_error 1 "bone 'NoSuchBone' not found" "mix unknown bone"

# ---- convert: lossless between .amx and .json ----
run convert "$CHAR" "$TMP/c.json"
check_ok "convert amx -> json"
run convert "$TMP/c.json" "$TMP/c.amx"
check_ok "convert json -> amx"
if cmp -s "$CHAR" "$TMP/c.amx"; then pass; else fail "amx -> json -> amx changed the bytes"; fi
run convert "$TMP/c.amx" "$TMP/c2.json"
if cmp -s "$TMP/c.json" "$TMP/c2.json"; then pass; else fail "json -> amx -> json changed the text"; fi
run convert "$BOX" "$TMP/box.amx"
check_ok "convert hand-written json"
run sample "$TMP/box.amx" --at 0,0.5,1
check_same "$TMP/expected.csv" "converted file samples the same"
run convert "$CHAR" "$TMP/c.bin"
check_error 2 "OUT must end in .amx, .json, .gltf, .glb or .bvh" "convert bad extension"
run convert "$CHAR"
check_error 2 "missing IN and OUT" "convert one argument"
run convert "$TMP/missing.amx" "$TMP/x.amx"
check_error 1 "missing.amx: cannot read" "convert missing input"
run convert "$CHAR" "$TMP/no/such/dir/x.amx"
check_error 1 "x.amx: cannot write" "convert unwritable output"

# ---- convert to glTF: what glTF cannot hold is refused, or dropped on request ----
run convert "$BOX" "$TMP/box.glb"
check_error 1 "box.glb: cannot write glTF: .*'slide' track 'Box\.[a-z]+': .*drop_unsupported" "convert to glTF: unsupported track"
if [ -e "$TMP/box.glb" ] || [ -e "$TMP/box.glb.partial" ]; then fail "convert to glTF: a failed write left a file"; else pass; fi
run convert "$BOX" "$TMP/box.glb" --drop-unsupported
check_ok "convert to glTF --drop-unsupported"
check_contains "^wrote .*box.glb: 1 nodes, 0 skins, 1 animations, 2 channels \(2 key for key\)$" "convert to glTF: summary"
check_contains "^  6 tracks left out \(--drop-unsupported\), the first: slide: Box\." "convert to glTF: dropped tracks"
check_contains "^  1 animations left out: no track glTF can hold$" "convert to glTF: empty animation"
if [ "$(head -c 4 "$TMP/box.glb")" = "glTF" ]; then pass; else fail "convert to glTF: no GLB magic"; fi
run convert "$TMP/box.glb" "$TMP/box2.gltf"
check_ok "convert glb -> gltf"
if [ -s "$TMP/box2.bin" ]; then pass; else fail "convert to .gltf: no .bin beside it"; fi
run sample "$TMP/box2.gltf" --at 0,0.25,0.5,1 --channel "Box.pos"
check_contains "^0.25,Box.pos,vec3,0.25 0.5 -1$" "glTF output samples as the source"
run convert "$BOX" "$TMP/box.glb" --rate 0
check_error 2 "--rate must be a number of Hz" "convert --rate 0"
run convert "$BOX" "$TMP/box.amx" --drop-unsupported
check_error 2 "apply to glTF and BVH output only" "convert --drop-unsupported to .amx"
run convert "$BOX" "$TMP/box.bvh"
check_error 1 "box.bvh: cannot write BVH: BVH write: the asset has no skeleton" "convert to BVH without a skeleton"
run convert "$BOX" "$TMP/box.glb" --euler XYZ
check_error 2 "apply to BVH output" "convert --euler to .glb"

printf 'hello world\n' >"$TMP/notes.txt"
run info "$TMP/notes.txt"
check_error 1 "notes.txt: not a file animix reads: neither .amx, .json, .gltf, .glb" "info: a text file"

# ---- hostile files: buffers outside the folder, FIFOs, names that are terminal escapes ----
# One translation channel of 2 keys: times 0 and 1, values (0,0,0) and (1,2,3),
# little-endian floats in a 32-byte buffer.
H=$TMP/hostile
mkdir -p "$H/doc/sub"
printf '\000\000\000\000\000\000\200\077\000\000\000\000\000\000\000\000\000\000\000\000\000\000\200\077\000\000\000\100\000\000\100\100' >"$H/secret.bin"
cp "$H/secret.bin" "$H/doc/inside.bin"
# hostile_gltf FILE URI NODE_NAME ANIMATION_NAME: the document (names as JSON string contents).
hostile_gltf() {
    printf '{"asset":{"version":"2.0"},"buffers":[{"byteLength":32,"uri":"%s"}],"bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],"accessors":[{"bufferView":0,"componentType":5126,"type":"SCALAR","count":2,"min":[0],"max":[1]},{"bufferView":1,"componentType":5126,"type":"VEC3","count":2}],"nodes":[{"name":"%s"}],"animations":[{"name":"%s","samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}]}]}' "$2" "$3" "$4" >"$1"
}
hostile_gltf "$H/doc/out.gltf" "../secret.bin" N A
run info "$H/doc/out.gltf"
check_error 1 "out.gltf: .*buffer 0: uri '../secret.bin' leads outside the folder of the file, refused" "info: a buffer outside the file's folder"
run info "$H/doc/out.gltf" --allow-outside-paths
check_ok "info --allow-outside-paths"
hostile_gltf "$H/doc/enc.gltf" "..%2Fsecret.bin" N A
run sample "$H/doc/enc.gltf" --anim A --at 0.5
check_error 1 "uri '..%2Fsecret.bin' leads outside" "sample: a percent-encoded '..'"
hostile_gltf "$H/doc/abs.gltf" "$H/secret.bin" N A
run convert "$H/doc/abs.gltf" "$TMP/abs.glb"
check_error 1 "is an absolute path, refused" "convert: an absolute buffer path"
if [ -e "$TMP/abs.glb" ]; then fail "convert: output written for a refused input"; else pass; fi
ln -s ../secret.bin "$H/doc/link.bin"
hostile_gltf "$H/doc/link.gltf" "link.bin" N A
run info "$H/doc/link.gltf"
check_error 1 "through a symbolic link, refused" "info: a symbolic link out of the folder"
hostile_gltf "$H/doc/ok.gltf" "sub/../inside.bin" N A
run sample "$H/doc/ok.gltf" --anim A --at 0.5
check_ok "sample: '..' that stays inside the folder"
check_contains "^0.5,N.pos,vec3,0.5 1 1.5$" "sample: the buffer inside the folder read"
if mkfifo "$H/doc/fifo.bin" 2>/dev/null; then
    hostile_gltf "$H/doc/fifo.gltf" "fifo.bin" N A
    # A reader that opened the FIFO would block forever: timeout turns that into a failure.
    if command -v timeout >/dev/null 2>&1; then T="timeout 20"; else T=""; fi
    $T "$ANIMIX" info "$H/doc/fifo.gltf" >"$OUT" 2>"$ERR"
    rc=$?
    check_error 1 "fifo.bin.*not a regular file" "info: a FIFO as buffer"
    $T "$ANIMIX" info "$H/doc/fifo.bin" >"$OUT" 2>"$ERR"
    rc=$?
    check_error 1 "not a regular file" "info: a FIFO as input"
fi
# Names: ESC sequences, a C1 control (U+009B, 8-bit CSI) and invalid UTF-8 (raw 0xFF).
ESC=$(printf '\033')
CSI=$(printf '\302\233')
hostile_gltf "$H/doc/names.gltf" "inside.bin" 'N\u001b[2J\u001b]0;owned\u0007' "$(printf 'A\377')${CSI}31m"
run info "$H/doc/names.gltf"
check_ok "info: hostile names"
if grep -q "$ESC" "$OUT" || grep -q "$CSI" "$OUT" || LC_ALL=C grep -q "$(printf '\377')" "$OUT"; then
    fail "info: raw control bytes reach the terminal"
else pass; fi
check_contains 'N\\x1b\[2J\\x1b\]0;owned\\x07\.pos' "info: channel name escaped"
check_contains 'A\\xff\\xc2\\x9b31m' "info: animation name escaped (invalid byte, C1 control)"
run info "$H/doc/names.gltf" --format json
check_ok "info --format json: hostile names"
check_json "info --format json: hostile names"
check_contains '"N\\u001b\[2J\\u001b\]0;owned\\u0007\.pos"' "info json: control characters as \\u escapes"
check_contains '"A\\ufffd\\u009b31m"' "info json: invalid UTF-8 as U+FFFD, C1 as \\u009b"
run sample "$H/doc/names.gltf" --at 0.5
check_ok "sample: hostile names"
if grep -q "$ESC" "$OUT"; then fail "sample: raw ESC in CSV"; else pass; fi
check_contains '^0.5,N\\x1b\[2J\\x1b\]0;owned\\x07\.pos,vec3,0.5 1 1.5$' "sample: CSV channel name escaped"
hostile_gltf "$H/doc/bad.gltf" 'missing\u001b[2J.bin' N A
run info "$H/doc/bad.gltf"
check_error 1 "missing\\\\x1b\[2J\.bin" "info: a control character in an error message escaped"

# ---- additive: deltas from a reference pose, worked out by hand ----
# slide against itself at 0.5 (weight 5, pos (0.5, 1, -2), rotation (0, 1, 0, 0),
# count 50, colour (128, 64, 0, 255)): values minus the reference, rotations
# conj(ref) q, colours biased by 128; bool and string tracks copied.
cat >"$TMP/expected.csv" <<'EOF'
time,channel,type,value
0,Box.color,rgba,0 64 128 128
0,Box.count,int,-50
0,Box.label,string,start
0,Box.pos,vec3,-0.5 -1 2
0,Box.rotquat,quat,0 -1 0 0
0,Box.visible,bool,true
0,Box.weight,float,-5
0.5,Box.color,rgba,128 128 128 128
0.5,Box.count,int,0
0.5,Box.label,string,"a ""quoted"", text"
0.5,Box.pos,vec3,0 0 0
0.5,Box.rotquat,quat,0 0 0 1
0.5,Box.visible,bool,false
0.5,Box.weight,float,0
1,Box.color,rgba,255 192 128 128
1,Box.count,int,50
1,Box.label,string,"a ""quoted"", text"
1,Box.pos,vec3,0.5 1 -2
1,Box.rotquat,quat,0 0 0 1
1,Box.visible,bool,false
1,Box.weight,float,5
EOF
run additive "$BOX" -o "$TMP/add.json" --anim slide --reference-time 0.5
check_ok "additive --reference-time"
run sample "$TMP/add.json" --anim slide_additive --at 0,0.5,1
check_same "$TMP/expected.csv" "additive deltas"
# hold (weight 20) against another animation of the file, then of another file: 20 - 5, 20 - 10
run additive "$BOX" -o "$TMP/add.amx" --anim hold --reference-anim slide --reference-time 0.5
check_ok "additive --reference-anim"
run sample "$TMP/add.amx" --anim hold_additive --at 0
check_contains "^0,Box.weight,float,15$" "additive against another animation"
run additive "$BOX" --output "$TMP/add2.json" --anim hold --reference "$BOX" --reference-anim slide \
    --reference-time 1
check_ok "additive --reference"
run sample "$TMP/add2.json" --anim hold_additive --at 0
check_contains "^0,Box.weight,float,10$" "additive against another file"
# The output keeps the input's animations, so it mixes at once. bow bends
# Spine and Spine1 by 12 (1 - cos(2 pi t / 2)) / 2 degrees about X: 6 degrees
# at t = 0.5; its first frame is the rest pose, so its delta is the bow
# itself. At weight 0.5 the layer adds 3 degrees: walk does not animate
# Spine1 (rest, identity) -> 3 degrees, quaternion (sin 1.5, 0, 0, cos 1.5);
# walk's Spine leans 3 + 1.5 cos(4 pi 0.5) = 4.5 degrees at 0.5 s -> 7.5.
run additive "$CHAR" --anim bow -o "$TMP/bow.amx"
check_ok "additive keeps the input"
run info "$TMP/bow.amx"
check_contains "^animations: 5$" "additive output: the 4 animations and bow_additive"
check_contains "^skeletons: 1$" "additive output keeps the skeleton"
run mix "$TMP/bow.amx" --slot walk --slot bow_additive:0.5 --additive 1 --at 0.5 --channel Spine.rotquat \
    --channel Spine1.rotquat
check_ok "mix --additive"
check_quat() { # LINE_REGEX X W WHAT: the quaternion (X, 0, 0, W) within 1e-6
    if awk -F, -v x="$2" -v w="$3" "/$1/"' { split($4, q, " "); d = (q[1] - x) ^ 2 + q[2] ^ 2 + q[3] ^ 2 + (q[4] - w) ^ 2;
        found = 1; if (d > 1e-12) exit 1 } END { exit !found }' "$OUT"; then pass; else fail "$4"; fi
}
check_quat "^0.5,Spine1.rotquat," 0.0261769483 0.9996573250 "mix --additive: 3 degrees on a rest bone"
check_quat "^0.5,Spine.rotquat," 0.0654031292 0.9978589232 "mix --additive: 4.5 + 3 degrees"
run mix "$TMP/bow.amx" --slot walk --slot bow_additive:0 --additive 1 --at 0.5 --channel Spine.rotquat
check_quat "^0.5,Spine.rotquat," 0.0392598158 0.9992290362 "mix --additive weight 0: walk alone (4.5 degrees)"
run mix "$TMP/bow.amx" --slot walk --additive 3
check_error 2 "--additive 3: there is no slot 3 \(1 --slot given\)" "mix --additive beyond the slots"
run mix "$TMP/bow.amx" --slot walk --additive 9
check_error 2 "--additive: '9' is not a whole number from 0 to 7" "mix --additive 9"
run render "$TMP/bow.amx" --slot walk --slot bow_additive --additive 1 --frames 3 -o "$TMP/bow.png"
check_ok "render --additive"
check_png "$TMP/bow.png" "render --additive picture"
run additive "$BOX" -o "$TMP/add3.json"
check_error 1 "box.json: animation 'slide': track 'Box.color': key 1: rgba delta 255 outside \[-128, 127\]" \
    "additive rgba delta out of range"
run additive "$BOX" -o "$TMP/add3.json" --reference-anim hold
check_error 1 "track 'Box.color': the reference animation 'hold' has no such track" "additive missing reference track"
run additive "$BOX" -o "$TMP/add3.json" --anim nope
check_error 1 "box.json: animation 'nope' not found; the file has 'hold', 'slide' \(closest first\)$" "additive unknown animation"
run additive "$BOX"
check_error 2 "missing -o OUT" "additive without -o"
run additive "$BOX" -o "$TMP/add3.txt"
check_error 2 "OUT must end in .amx or .json" "additive bad extension"
run additive "$BOX" -o "$TMP/add3.json" --reference-time nan
check_error 2 "--reference-time: 'nan' is not a finite number" "additive NaN reference time"
if [ -e "$TMP/add3.json" ]; then fail "additive: output written on failure"; else pass; fi

# ---- compress: figures worked out by hand, the error within the tolerances ----
# field NAME: the number after "NAME: " in stdout.
field() { sed -n "s/^$1: \([0-9.]*\).*/\1/p" "$OUT"; }
# check_at_most VALUE LIMIT WHAT
check_at_most() {
    if [ -n "$1" ] && awk -v v="$1" -v l="$2" 'BEGIN { exit !(v + 0 <= l + 0) }'; then pass; else
        fail "$3: '$1' is not <= $2"
    fi
}
# check_clip_file FILE WHAT: AMXC, version 2, the header's size = the file's = the printed one.
check_clip_file() {
    size=$(wc -c <"$1")
    magic=$(head -c 4 "$1")
    header=$(od -An -t u4 -j 4 -N 12 "$1" | tr -s ' ')
    if [ "$magic" = AMXC ] && [ "$header" = " 2 $size 0" ]; then pass; else
        fail "$2: header '$magic$header', $size bytes"
    fi
    check_contains "^bytes: [0-9]+ \(file $size\)$" "$2: printed file size"
    check_contains "^wrote $1 \($size bytes\)$" "$2: wrote line"
}
# A rig: Root.pos on a straight line, 11 keys at 10 Hz: 2 kept keys, exact.
cat >"$TMP/rig.json" <<'EOF'
{
  "format": "animix", "version": 1,
  "animations": [
    {"name": "slide", "tracks": {"Root.pos": {"kind": "linear", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 0, 0]}, {"t": 0.1, "v": [0.1, 0, 0]}, {"t": 0.2, "v": [0.2, 0, 0]}, {"t": 0.3, "v": [0.3, 0, 0]},
      {"t": 0.4, "v": [0.4, 0, 0]}, {"t": 0.5, "v": [0.5, 0, 0]}, {"t": 0.6, "v": [0.6, 0, 0]}, {"t": 0.7, "v": [0.7, 0, 0]},
      {"t": 0.8, "v": [0.8, 0, 0]}, {"t": 0.9, "v": [0.9, 0, 0]}, {"t": 1, "v": [1, 0, 0]}]}}},
    {"name": "typo", "tracks": {"Arm.pos": {"kind": "linear", "type": "float", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}}},
    {"name": "elsewhere", "tracks": {"Box.weight": {"kind": "linear", "type": "float", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}}}
  ],
  "skeletons": [{"name": "rig", "bones": [{"name": "Root", "pos": [0, 1, 0]}, {"name": "Arm", "parent": "Root", "pos": [0, 0.5, 0]}]}]
}
EOF
RIG=$TMP/rig.json
run compress "$RIG" -o "$TMP/rig.amxc"
check_ok "compress rig"
check_contains "^animation 'slide' of rig.json, skeleton 'rig' \(2 bones\)$" "compress rig: first animation"
check_contains "^frames: 11 at 10 Hz$" "compress rig: frames"
check_contains "^channels: 1 animated \(0 raw\), 0 constant, 5 rest$" "compress rig: channels"
check_contains "^source keys: 11$" "compress rig: source keys"
check_contains "^stored keys: 2$" "compress rig: a straight line keeps its ends"
check_at_most "$(field 'max position error')" 0.1 "compress rig: max mm"
check_clip_file "$TMP/rig.amxc" "compress rig"
run compress "$RIG" -o "$TMP/rig-all.amxc" --no-reduction
check_contains "^stored keys: 11$" "compress --no-reduction keeps every frame"
run compress "$RIG" -o "$TMP/rig-rate.amxc" --rate 20
check_contains "^frames: 21 at 20 Hz$" "compress --rate"
# The embedded character (curves: the error between frames shrinks with the rate).
run compress "$CHAR" -o "$TMP/walk.amxc" --mm 1 --deg 0.1 --rate 480
check_ok "compress character"
check_contains "^animation 'walk' of char.amx, skeleton 'character' \(28 bones\)$" "compress character: names"
check_contains "^tolerances: 1 mm, 0.1 deg \(tips at 100 mm, 1 units per metre\)$" "compress character: tolerances"
check_contains "^frames: 481 at 480 Hz$" "compress character: frames"
check_contains "^source keys: 117$" "compress character: walk's 117 keys"
check_at_most "$(field 'max position error')" 1 "compress character: max mm"
check_at_most "$(field 'max rotation error')" 0.1 "compress character: max deg"
check_contains "^max position error: [0-9.]+ mm \(bone '[A-Za-z]+', (tip|origin), at [0-9.e-]+ s\)$" "compress: where"
check_contains "^within tolerances: yes$" "compress character: within"
check_clip_file "$TMP/walk.amxc" "compress character"
bytes=$(field bytes)
keys=$(field 'stored keys')
per=$(field 'bytes per stored key')
if awk -v b="$bytes" -v k="$keys" -v p="$per" 'BEGIN { d = b / k - p; exit !(d < 0.005 && d > -0.005) }'; then pass; else
    fail "compress: bytes per stored key $per != $bytes / $keys"
fi
# Defaults: shoot's stepped recoil (a CONSTANT track) is held between its keys, at
# the 8 distinct key times; walk (TCB legs) gets the first curve rate of 30, 60, 120,
# 240, 480 Hz within the tolerances between frames (480); run (Bezier) departs
# between frames even at 480 Hz, and says so.
run compress "$CHAR" -o "$TMP/shoot.amxc" --anim shoot
check_ok "compress shoot"
check_contains "^frames: 8 \(time table\)$" "compress shoot: the key times"
check_at_most "$(field 'max position error')" 0.1 "compress shoot: max mm"
check_at_most "$(field 'max rotation error')" 0.01 "compress shoot: max deg"
check_contains "^within tolerances: yes$" "compress shoot: within"
check_clip_file "$TMP/shoot.amxc" "compress shoot"
run compress "$CHAR" -o "$TMP/walk-auto.amxc" --anim walk
check_ok "compress walk"
check_contains "^frames: 481 at 480 Hz$" "compress walk: the first curve rate within the tolerances"
check_at_most "$(field 'max position error')" 0.1 "compress walk: max mm"
check_at_most "$(field 'max rotation error')" 0.01 "compress walk: max deg"
check_contains "^within tolerances: yes$" "compress walk: within"
run compress "$CHAR" -o "$TMP/run-auto.amxc" --anim run
check_ok "compress run"
check_contains "^frames: 337 at 480 Hz$" "compress run: the cap of the curve rates"
check_contains "^within tolerances: at the frames only \(.*stops at 480 Hz\)$" "compress run: not within, said"
run compress "$CHAR" -o "$TMP/run.amxc" --anim run --no-reduction --units-per-meter 100 --tip-mm 50
check_ok "compress --anim --no-reduction"
frames=$(sed -n 's/^frames: \([0-9]*\) .*/\1/p' "$OUT")
animated=$(sed -n 's/^channels: \([0-9]*\) animated.*/\1/p' "$OUT")
check_contains "^stored keys: $((frames * animated))$" "compress --no-reduction: every frame of every animated channel"
check_contains "^tolerances: 0.1 mm, 0.01 deg \(tips at 50 mm, 100 units per metre, no reduction\)$" \
    "compress options echoed"
# Errors: usage (2), data (1); the output stays untouched.
echo keep >"$TMP/keep.amxc"
run compress "$CHAR" -o "$TMP/keep.amxc" --anim Jump
check_error 1 "^animix: $CHAR: animation 'Jump' not found; the file has 'run', 'walk', 'bow', 'shoot' \(closest first\)$" "compress unknown animation"
run compress "$CHAR" -o "$TMP/keep.amxc" --skeleton nope
check_error 1 "^animix: $CHAR: skeleton 'nope' not found$" "compress unknown skeleton"
run compress "$BOX" -o "$TMP/keep.amxc"
check_error 1 "box.json: the file has no skeleton to compress for$" "compress without skeleton"
run compress "$RIG" -o "$TMP/keep.amxc" --anim typo
check_error 1 "rig.json: cannot compress animation 'typo': track 'Arm.pos': type float, expected vec3$" \
    "compress track of the wrong type"
run compress "$RIG" -o "$TMP/keep.amxc" --anim elsewhere
check_error 1 "rig.json: animation 'elsewhere' animates no bone of skeleton 'rig'$" "compress nothing bound"
run compress "$TMP/no-such-file.amx" -o "$TMP/keep.amxc"
check_error 1 "^animix: $TMP/no-such-file.amx: " "compress missing input"
run compress "$CHAR" -o "$TMP/keep.amxc" --mm 0
check_error 2 "^animix: compress: --mm: must be greater than 0, got 0 \(see 'animix compress --help'\)$" \
    "compress --mm 0"
run compress "$CHAR" -o "$TMP/keep.amxc" --deg -1
check_error 2 "--deg: must be greater than 0, got -1" "compress negative --deg"
run compress "$CHAR" -o "$TMP/keep.amxc" --tip-mm 1e-60
check_error 2 "--tip-mm: must be greater than 0, got 1e-60" "compress --tip-mm below the float range"
run compress "$CHAR" -o "$TMP/keep.amxc" --units-per-meter 1e40
check_error 2 "--units-per-meter: 1e\+40 is beyond the float range" "compress --units-per-meter too large"
run compress "$CHAR" -o "$TMP/keep.amxc" --rate 20000
check_error 2 "--rate: must be at most 10000, got 20000" "compress --rate too high"
run compress "$CHAR" -o "$TMP/keep.amxc" --mm nan
check_error 2 "--mm: 'nan' is not a finite number" "compress NaN --mm"
run compress "$CHAR" -o "$TMP/keep.amxc" --no-reduction=1
check_error 2 "--no-reduction takes no value" "compress flag with a value"
run compress "$CHAR"
check_error 2 "missing -o OUT.amxc" "compress without -o"
run compress -o "$TMP/keep.amxc"
check_error 2 "missing IN" "compress without IN"
run compress "$CHAR" -o "$TMP/walk.amx"
check_error 2 "OUT must end in .amxc, got '$TMP/walk.amx'" "compress bad extension"
if [ "$(cat "$TMP/keep.amxc")" = keep ]; then pass; else fail "compress: output changed on failure"; fi
run compress "$CHAR" -o "$TMP/no/such/dir/walk.amxc"
check_error 1 "walk.amxc: cannot write: " "compress unwritable output"

# ---- plot, render ----
run plot "$CHAR" --anim walk --channel 'LeftUpLeg.*' --channel Hips.pos -o "$TMP/plot.png"
check_ok "plot"
check_png "$TMP/plot.png" "plot"
run plot "$BOX" -o "$TMP/box.png" --from 0 --to 2
check_ok "plot every channel"
check_png "$TMP/box.png" "plot every channel"
run plot "$CHAR" --anim walk
check_error 2 "missing -o OUT.png" "plot without -o"
run plot "$CHAR" --anim Jump -o "$TMP/x.png"
check_error 1 "animation 'Jump' not found" "plot unknown animation"
run render "$CHAR" --anim run -o "$TMP/render.png" --frames 4
check_ok "render --anim"
check_png "$TMP/render.png" "render"
run render "$CHAR" --slot run --slot shoot --mask-invert Spine@0 --mask Spine@1 -o "$TMP/render2.png"
check_ok "render --slot with masks"
check_png "$TMP/render2.png" "render mix"
# --ik: LeftFoot's joint is 0.06 m above the ground at rest, 0.1 m beside the
# centre; walk never stretches the leg, so a point 10 cm up and 20 cm ahead
# of the hip is in reach in every pose, and one 5 m away in none.
run render "$CHAR" --anim walk --ik LeftFoot@0.1,0.3,0.2 --frames 5 -o "$TMP/ik.png"
check_ok "render --ik"
check_png "$TMP/ik.png" "render --ik"
check_contains "^ik: targets reached in 5 of 5 poses, largest joint-to-target distance [0-9.e+-]+$" "render --ik reached"
if awk '/^ik:/ { exit !($NF < 1e-4) }' "$OUT"; then pass; else fail "render --ik: distance not below 1e-4"; fi
run render "$CHAR" --anim walk --ik LeftFoot@0.1,0.3,5:0.5 --frames 3 -o "$TMP/ik.png"
check_contains "^ik: targets reached in 0 of 3 poses" "render --ik unreachable"
run render "$CHAR" --anim walk --ik Nope@0,0,0 -o "$TMP/x.png"
check_error 1 "bone 'Nope' not found" "render --ik unknown bone"
run render "$CHAR" --anim walk --ik LeftFoot@0,0 -o "$TMP/x.png"
check_error 2 "--ik: expected BONE@X,Y,Z" "render --ik two coordinates"
run render "$CHAR" --anim walk --ik LeftFoot@0,0,0:2 -o "$TMP/x.png"
check_error 2 "--ik: the weight '2' is not a number from 0 to 1" "render --ik weight 2"
run render "$CHAR" --anim walk --ik LeftFoot@0,nan,0 -o "$TMP/x.png"
check_error 2 "--ik: 'nan' is not a finite coordinate" "render --ik NaN"
run render "$CHAR" --anim run --slot walk -o "$TMP/x.png"
check_error 2 "--anim or --slot, not both" "render --anim and --slot"
run render "$BOX" -o "$TMP/x.png"
check_error 1 "no skeleton to render" "render without skeleton"
run render "$CHAR" --frames 0 -o "$TMP/x.png"
check_error 2 "--frames: '0' is not a whole number" "render --frames 0"
run render "$CHAR" --anim walk -o "$TMP/no/such/dir/x.png"
check_error 1 "x.png: cannot write the PNG" "render unwritable output"

# ---- bench ----
run bench "$CHAR" --slot walk:0.25 --slot run:0.75 --sync --frames 30 --repeat 3 --format json
check_ok "bench --format json"
check_json "bench JSON"
for field in frames channels bones slots ns_per_frame_mix ns_per_frame_total; do
    check_contains "\"$field\": [0-9]" "bench field $field"
done
check_contains '"bones": 28,' "bench bones"
check_contains '"slots": 2,' "bench slots"
check_contains '"frames": 30,' "bench frames"
run bench "$CHAR" --frames 10 --repeat 1 --characters 4 --threads 2
check_ok "bench text, threads"
check_contains "ns/frame" "bench text"
run bench "$CHAR" --characters 1 --threads 2
check_error 2 "--threads 2 is more than --characters 1" "bench more threads than characters"
run bench "$BOX" --frames 10 --repeat 1 --format json
check_contains '"bones": 0,' "bench without skeleton"
ANIMIX_PROGRESS=always "$ANIMIX" bench "$CHAR" --frames 10 --repeat 2 >"$OUT" 2>"$ERR"
if grep -q "benchmarking" "$ERR"; then pass; else fail "progress bar on a terminal"; fi
ANIMIX_PROGRESS= "$ANIMIX" bench "$CHAR" --frames 10 --repeat 2 >"$OUT" 2>"$ERR"
if [ -s "$ERR" ]; then fail "progress bar when stderr is not a terminal"; else pass; fi

# ---- demo ----
mkdir "$TMP/demo"
(cd "$TMP/demo" && "$ANIMIX" demo >"$OUT" 2>"$ERR")
rc=$?
check_ok "demo"
check_png "$TMP/demo/animix-demo.png" "demo picture"
size=$(wc -c <"$TMP/demo/animix-demo.png")
if [ "$size" -le 327680 ]; then pass; else fail "demo picture is $size bytes (> 320 KB)"; fi
check_contains "^temporal blend: walk -> run " "demo table: temporal"
check_contains "^layer blend: walk 25% \+ run 75% \(phase-synchronised\)" "demo table: layer"
check_contains "^per-bone blend: upper body shoots, lower body runs .*max 0 deg.*max 0 deg" "demo table: per-bone"
# IK: the pose equals walk alone while the IK weight is 0; from 0.8 s (weight 1)
# to 2 s the foot is on its target: samples 96..240 of 0..240, 145 of them.
check_contains "^IK: LeftFoot on a step while walk plays .*IK weight 0: pose = walk alone \(max 0 deg\)" "demo table: IK at weight 0"
check_contains "foot on the target in 145 of 145 samples \(max (0|[0-9.]+e-0[5-9]) from it\)" "demo table: IK at weight 1 (within 1e-4 m)"
# additive: walk alone while the layer's weight is 0; at weight 1 (0.8 s to
# 2 s, samples 96..240) every bone equals q_walk conj(q_bow(0)) q_bow(t),
# computed by the demo from the source tracks in double precision.
check_contains "^additive layer: bow on top of walk .*layer weight 0: pose = walk alone \(max 0 deg\)" "demo table: additive at weight 0"
check_contains "weight 1: = walk conj\(ref\) layer in 145 samples \(max (0|[0-9.]+e-0[5-9]) deg\)" "demo table: additive at weight 1 (within 1e-4 deg)"
run demo "$CHAR" -o "$TMP/demo-file.png"
check_ok "demo FILE"
check_png "$TMP/demo-file.png" "demo FILE picture"
run demo "$BOX" -o "$TMP/x.png"
check_error 1 "no skeleton to show" "demo FILE without skeleton"
run demo "$CHAR" --upper Nope -o "$TMP/x.png"
check_error 1 "bone 'Nope' not found" "demo unknown --upper"

# ---- corrupted and odd inputs: exit 1, one line naming the file, no crash ----
: >"$TMP/empty.amx"
run info "$TMP/empty.amx"
check_error 1 "^animix: $TMP/empty.amx: empty file$" "empty file"
head -c 100 "$CHAR" >"$TMP/cut.amx"
run info "$TMP/cut.amx"
check_error 1 "^animix: $TMP/cut.amx: " "truncated .amx"
# one byte changed in the middle: the checksum no longer matches
size=$(wc -c <"$CHAR")
half=$((size / 2))
{ head -c "$half" "$CHAR"; printf 'Z'; tail -c +"$((half + 2))" "$CHAR"; } >"$TMP/flip.amx"
run sample "$TMP/flip.amx"
check_error 1 "^animix: $TMP/flip.amx: " "corrupted .amx"
head -c 2000 "$TMP/char.json" >"$TMP/cut.json"
run info "$TMP/cut.json"
check_error 1 "^animix: $TMP/cut.json: " "truncated .json"
printf '{"format": "animix", "version": 7}' >"$TMP/v7.json"
run info "$TMP/v7.json"
check_error 1 "^animix: $TMP/v7.json: " "JSON of another version"
printf 'glTF\002\000\000\000\377\377\000\000' >"$TMP/bad.glb"
run info "$TMP/bad.glb"
check_error 1 "^animix: $TMP/bad.glb: " "corrupted .glb"
printf '{"asset": {"version": "2.0"}, "nodes": [{"children": [0]}]}' >"$TMP/cycle.gltf"
run info "$TMP/cycle.gltf"
check_error 1 "^animix: $TMP/cycle.gltf: " "invalid .gltf"
printf 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n' >"$TMP/bad.bvh"
run info "$TMP/bad.bvh"
check_error 1 "^animix: $TMP/bad.bvh: " "corrupted .bvh"
printf '\000\001\002garbage' >"$TMP/noise.bin"
run info "$TMP/noise.bin"
check_error 1 "^animix: $TMP/noise.bin: " "unknown format"
mkdir "$TMP/folder.amx"
run info "$TMP/folder.amx"
check_error 1 "^animix: $TMP/folder.amx: cannot read: is a directory$" "a directory"
# Every prefix of a valid file: never a crash (status 0 or 1, never a signal).
step=$((size / 40 + 1))
n=1
crashes=0
while [ "$n" -lt "$size" ]; do
    head -c "$n" "$CHAR" >"$TMP/prefix.amx"
    "$ANIMIX" info "$TMP/prefix.amx" >/dev/null 2>&1
    s=$?
    [ "$s" -le 1 ] || crashes=$((crashes + 1))
    head -c "$n" "$TMP/char.json" >"$TMP/prefix.json"
    "$ANIMIX" info "$TMP/prefix.json" >/dev/null 2>&1
    s=$?
    [ "$s" -le 1 ] || crashes=$((crashes + 1))
    n=$((n + step))
done
if [ "$crashes" -eq 0 ]; then pass; else fail "$crashes truncated inputs crashed"; fi

# ---- hostile sizes (issue 14; the big ones are in test_scaling.c): answered, not hung ----
# glTF head: buffer 0 = times {0, 1}, translations (0,0,0), (1,2,3) (accessors 0 and 1).
GLTF_HEAD='{"asset":{"version":"2.0"},"buffers":[{"byteLength":32,"uri":"data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAQAAAQEA="}],"bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],"accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},{"bufferView":1,"componentType":5126,"count":2,"type":"VEC3"}]'
SAMPLER='"samplers":[{"input":0,"output":1}]'
# A 2000-node chain n0 > n1 > ... (one skin of all), a translation channel on n1999.
awk -v head="$GLTF_HEAD" -v sampler="$SAMPLER" 'BEGIN {
    n = 2000; printf "%s,\"nodes\":[", head
    for (i = 0; i < n; i++) printf "%s{\"name\":\"n%d\"%s}", i ? "," : "", i, i + 1 < n ? ",\"children\":[" i + 1 "]" : ""
    printf "],\"skins\":[{\"name\":\"chain\",\"joints\":["
    for (i = 0; i < n; i++) printf "%s%d", i ? "," : "", i
    printf "]}],\"animations\":[{\"name\":\"a0\",%s,\"channels\":[{\"sampler\":0,\"target\":{\"node\":%d,\"path\":\"translation\"}}]}]}", sampler, n - 1
}' >"$TMP/chain.gltf"
# Four masks multiplied: n1999 lies under all four roots, so slot 0 keeps weight 1 there.
run mix "$TMP/chain.gltf" --slot a0 --mask n0@0 --mask n500@0 --mask n1000@0 --mask n1500@0 --at 0.5
check_ok "mix: 4 masks on a 2000-bone chain"
check_contains "^0.5,n1999.pos,vec3,0.5 1 1.5$" "mix: 4 masks on a 2000-bone chain"
# 3000 skins of one joint each.
awk -v head="$GLTF_HEAD" 'BEGIN {
    n = 3000; printf "%s,\"nodes\":[", head
    for (i = 0; i < n; i++) printf "%s{\"name\":\"n%d\"}", i ? "," : "", i
    printf "],\"skins\":["
    for (i = 0; i < n; i++) printf "%s{\"joints\":[%d]}", i ? "," : "", i
    printf "]}"
}' >"$TMP/skins.gltf"
run info "$TMP/skins.gltf"
check_ok "info: 3000 skins"
check_contains "^skeletons: 3000$" "info: 3000 skins"
# 2000 channels on one node: refused at the second.
awk -v head="$GLTF_HEAD" -v sampler="$SAMPLER" 'BEGIN {
    printf "%s,\"nodes\":[{\"name\":\"n0\"}],\"animations\":[{%s,\"channels\":[", head, sampler
    for (i = 0; i < 2000; i++) printf "%s{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}", i ? "," : ""
    printf "]}]}"
}' >"$TMP/channels.gltf"
run info "$TMP/channels.gltf"
check_error 1 "channel 1: node 0 translation is already animated by another channel" "info: 2000 channels on one node"
# A BVH frame line of 1 000 000 values for 6 channels.
{
    printf 'HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n'
    printf 'End Site\n{\n OFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n'
    awk 'BEGIN { for (i = 0; i < 1000000; i++) printf "0 "; printf "\n" }'
} >"$TMP/longline.bvh"
run info "$TMP/longline.bvh"
check_error 1 "frame 0 has 1000000 values, expected 6" "info: a BVH line of 1 000 000 values"

# ---------------------------------------------------------------------------
# Part two: the shared test files.

if [ -z "$DATA" ] || [ ! -d "$DATA" ]; then
    echo "test_cli: shared data folder '${DATA}' absent: skipping the tests on real files"
    echo "test_cli: $passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    exit $?
fi

assimp=no
"$ANIMIX" --help | grep -q "Assimp" && assimp=yes

for f in "$DATA"/gltf/*.gltf "$DATA"/gltf/*.glb "$DATA"/bvh/*.bvh "$DATA"/fbx/*.fbx "$DATA"/collada/*.dae; do
    [ -f "$f" ] || continue
    case $f in *.fbx | *.dae) [ "$assimp" = yes ] || continue ;; esac
    run info "$f"
    check_ok "info $(basename "$f")"
    run info "$f" --format json
    check_json "info --format json $(basename "$f")"
done

LIN=$DATA/gltf/animation_interpolation_linear.gltf
if [ -f "$LIN" ]; then
    run sample "$LIN" --at 0,0.25,1
    printf 'time,channel,type,value\n0,Mover.pos,vec3,0 0 0\n0.25,Mover.pos,vec3,0.25 0 0\n1,Mover.pos,vec3,1 0 0\n' >"$TMP/lin.csv"
    check_same "$TMP/lin.csv" "glTF LINEAR sample"
fi
STEP=$DATA/gltf/animation_interpolation_step.gltf
if [ -f "$STEP" ]; then
    run sample "$STEP" --at 0.5
    check_contains "^0.5,Mover.pos,vec3,0 0 0$" "glTF STEP sample"
fi
CUBIC=$DATA/gltf/animation_interpolation_cubic.gltf
if [ -f "$CUBIC" ]; then
    run sample "$CUBIC" --at 0.5
    check_contains "^0.5,Mover.pos,vec3,0.5 0 0$" "glTF CUBICSPLINE sample (3t^2 - 2t^3)"
fi

FOX=$DATA/gltf/Fox.glb
if [ -f "$FOX" ]; then
    run sample "$FOX" --anim Jump
    check_error 1 "^animix: $FOX: animation 'Jump' not found; the file has 'Run', 'Walk', 'Survey' \(closest first\)$" "Fox unknown animation"
    # Survey ends at 3.41666675 (a float); 3.3 + 2 x 0.058333... = 3.41666667
    # is that end, listed once.
    run sample "$FOX" --anim Survey --channel 'b_Hip_01.pos' --from 3.3 --step 0.0583333333333333
    check_ok "sample --from --step reaching the end"
    if [ "$(cut -d, -f1 "$OUT" | tail -n +2 | tr '\n' ' ')" = "3.3 3.35833333 3.41666675 " ]; then pass; else
        fail "sample: times near the end listed twice: $(cut -d, -f1 "$OUT" | tr '\n' ' ')"; fi
    run sample "$FOX" --anim Walk --channel 'b_Hip_01.*' --format json
    check_ok "Fox sample JSON"
    check_json "Fox sample JSON"
    run mix "$FOX" --slot Walk:0.5 --slot Run:0.3 --slot Survey:0.2 --sync --from 0 --to 1 --step 0.25
    check_ok "Fox mix three slots"
    run mix "$FOX" --slot Run --slot Survey --mask-invert b_Spine01_02@0 --mask b_Spine01_02@1 --at 0.5
    check_ok "Fox mix masks"
    run convert "$FOX" "$TMP/fox.amx"
    check_ok "convert glb -> amx"
    run convert "$TMP/fox.amx" "$TMP/fox.json"
    run convert "$TMP/fox.json" "$TMP/fox2.amx"
    if cmp -s "$TMP/fox.amx" "$TMP/fox2.amx"; then pass; else fail "Fox amx -> json -> amx changed the bytes"; fi
    run sample "$FOX" --anim Run --from 0 --to 1 --step 0.1
    cp "$OUT" "$TMP/fox-glb.csv"
    run sample "$TMP/fox.json" --anim Run --from 0 --to 1 --step 0.1
    check_same "$TMP/fox-glb.csv" "converted Fox samples the same"
    run convert "$FOX" "$TMP/fox-out.glb"
    check_ok "convert glb -> glb"
    check_contains "^wrote .*fox-out.glb: 24 nodes, 1 skins, 3 animations, 63 channels \(63 key for key\)$" "Fox to glTF: summary"
    run sample "$TMP/fox-out.glb" --anim Run --from 0 --to 1 --step 0.1
    check_same "$TMP/fox-glb.csv" "Fox written as glTF samples the same"
    run convert "$TMP/fox.amx" --onto "$FOX" -o "$TMP/fox-onto.glb"
    check_ok "convert --onto a character"
    check_contains "^wrote .*fox-onto.glb: 26 nodes, 0 skins, 3 animations, 63 channels \(63 key for key\)$" "onto: summary"
    run info "$TMP/fox-onto.glb"
    check_contains "^animations: 6$" "onto: the character's animations and the added ones"
    run convert "$TMP/fox.amx" --onto "$FOX" -o "$TMP/fox-onto.gltf"
    check_error 2 "--onto writes a .glb" "convert --onto to .gltf"
    # --map: other bone names bound to Fox's nodes. Expected: the 22.5 degree
    # half-way slerp of a 45 degree turn about X (sin, cos of 11.25 degrees)
    # and half of the 10-unit rise.
    cat >"$TMP/nod.json" <<'EOF2'
{"format": "animix", "version": 1,
 "animations": [{"name": "nod", "tracks": {
   "Head.rotquat": {"kind": "linear", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1]}, {"t": 1, "v": [0.38268343, 0, 0, 0.92387953]}]},
   "Hip.pos": {"kind": "linear", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}, {"t": 1, "v": [0, 10, 0]}]}}}]}
EOF2
    printf '# Fox bones\nHead b_Head_05\n\n  Hip\tb_Hip_01\n' >"$TMP/nod.map"
    run convert "$TMP/nod.json" --onto "$FOX" --map "$TMP/nod.map" -o "$TMP/nod.glb"
    check_ok "onto --map"
    check_contains "^wrote .*nod.glb: 26 nodes, 0 skins, 1 animations, 2 channels \(2 key for key\)$" "onto --map: summary"
    run sample "$TMP/nod.glb" --anim nod --at 0.5 --channel 'b_H*'
    check_contains "^0.5,b_Head_05.rotquat,quat,0.1950903[0-9]* 0 0 0.980785[0-9]*$" "onto --map: the head turns"
    check_contains "^0.5,b_Hip_01.pos,vec3,0 5 0$" "onto --map: the hip rises"
    bad_map() { # bad_map TEXT REGEX WHAT: refused with the line's message, nothing written
        printf "$1" >"$TMP/bad.map"
        run convert "$TMP/nod.json" --onto "$FOX" --map "$TMP/bad.map" -o "$TMP/map-out.glb"
        check_error 1 "^animix: $TMP/bad.map$2" "$3"
        if [ -e "$TMP/map-out.glb" ] || [ -e "$TMP/map-out.glb.partial" ]; then fail "$3: left a file"; else pass; fi
    }
    bad_map 'Head b_Head_05 x\n' ":1: expected 'SOURCE TARGET' \(two names\), got more$" "map: three words"
    bad_map '# c\nHead\n' ":2: expected 'SOURCE TARGET' \(two names\), got one$" "map: one word"
    bad_map 'Head b_Head_05\nHead b_Hip_01\n' ":2: 'Head' is mapped twice \(also on line 1\)$" "map: source twice"
    bad_map 'Head b_Head_05\nHip b_Head_05\n' ":2: two bones onto 'b_Head_05' \('Head' on line 1, 'Hip' here\)$" "map: target twice"
    bad_map 'Neck b_Head_05\n' ":1: 'Neck' is no bone or animated node of the animations' file$" "map: unknown source"
    bad_map 'Head b_Nose\n' ":1: the character has no node 'b_Nose'$" "map: unknown target"
    run convert "$TMP/nod.json" --onto "$FOX" --map "$TMP/no.map" -o "$TMP/map-out.glb"
    check_error 1 "^animix: $TMP/no.map: cannot read the bone map: No such file or directory$" "map: missing file"
    run convert "$TMP/nod.json" "$TMP/map-out.glb" --map "$TMP/nod.map"
    check_error 2 "--map and --retarget apply to --onto CHARACTER.glb only" "map without --onto"
    # --retarget: Fox's clips onto Fox itself (same rest pose: the same
    # motion, within float rounding); without a skeleton it is refused.
    run convert "$TMP/fox.amx" --onto "$FOX" --retarget -o "$TMP/fox-retarget.glb"
    check_ok "onto --retarget"
    check_contains "^wrote .*fox-retarget.glb: 26 nodes, 0 skins, 3 animations, 63 channels \(63 key for key\)$" "onto --retarget: summary"
    run sample "$FOX" --anim Run --from 0 --to 1 --step 0.1
    cp "$OUT" "$TMP/fox-run.csv"
    run sample "$TMP/fox-retarget.glb" --anim 'Run#5' --from 0 --to 1 --step 0.1
    check_close "$TMP/fox-run.csv" 1e-4 "onto --retarget onto the same rest pose samples as the source"
    run convert "$TMP/nod.json" --onto "$FOX" --retarget -o "$TMP/retarget-out.glb"
    check_error 1 "nod.json: --retarget needs the skeleton the animations were made for, and the file has none" "onto --retarget without a skeleton"
    if [ -e "$TMP/retarget-out.glb" ]; then fail "onto --retarget without a skeleton: left a file"; else pass; fi
    # mix --bake: the mixer's pose (slots, weights, sync, masks) as one
    # animation; read back at its key times it is the mix (the table's
    # per-channel path and the bake's pose path round differently: 1e-6).
    MIX="--slot Walk:0.5 --slot Run:0.5 --sync --mask-invert b_Spine01_02@0 --mask b_Spine01_02@1"
    run mix "$FOX" $MIX --bake "$TMP/fox-mix.glb" --rate 30
    check_ok "mix --bake"
    check_contains "^wrote .*fox-mix.glb: 24 nodes, 1 skins, 1 animations, 21 channels \(21 key for key\)$" "mix --bake: summary"
    run mix "$FOX" $MIX --at 0,0.5,1 --channel 'b_Spine01_02.*' --channel 'b_Hip_01.*' --channel 'b_Head*'
    cp "$OUT" "$TMP/fox-mix.csv"
    run sample "$TMP/fox-mix.glb" --at 0,0.5,1 --channel 'b_Spine01_02.*' --channel 'b_Hip_01.*' --channel 'b_Head*'
    check_close "$TMP/fox-mix.csv" 1e-6 "mix --bake reads back as the mix"
    run mix "$FOX" $MIX --bake "$TMP/fox-mix.bvh" --rate 30
    check_ok "mix --bake to BVH"
    check_contains "^wrote .*fox-mix.bvh: 24 joints, 36 frames at 0.0333333333 s \(30 Hz\)$" "mix --bake to BVH: summary"
    run mix "$FOX" $MIX --bake "$TMP/fox-mix.gltf" --rate 10 --from 0.5 --to 1
    check_contains "^wrote .*fox-mix.gltf: .*" "mix --bake to .gltf"
    run info "$TMP/fox-mix.gltf"
    check_contains "^  mix +0.5 +1 +21 +126 +no$" "mix --bake --from --to: 6 keys a track from 0.5 to 1"
    run mix "$FOX" $MIX --bake "$TMP/bake-out.glb" --rate 0
    check_error 2 "--rate must be a number of Hz in \(0, 1e6\], got 0" "mix --bake --rate 0"
    run mix "$FOX" $MIX --bake "$TMP/bake-out.txt"
    check_error 2 "--bake OUT must end in .glb, .gltf, .bvh, .amx or .json" "mix --bake bad extension"
    run mix "$FOX" $MIX --rate 30
    check_error 2 "--rate, --skeleton and --ik apply to --bake OUT only" "mix --rate without --bake"
    run mix "$FOX" --slot Walk --ik b_LeftFoot01_017@10,5,20 --at 0
    check_error 2 "--rate, --skeleton and --ik apply to --bake OUT only" "mix --ik without --bake"
    run mix "$FOX" --slot Walk --ik b_LeftFoot01_017@10,5,20 --bake "$TMP/fox-ik.glb"
    check_ok "mix --bake --ik"
    run mix "$FOX" --slot Walk --ik nope@1,2,3 --bake "$TMP/bake-out.glb"
    check_error 1 "bone 'nope' not found" "mix --bake --ik unknown bone"
    run mix "$FOX" $MIX --bake "$TMP/bake-out.glb" --at 1
    check_error 2 "--at, --step, --channel, --format and -o do not apply" "mix --bake --at"
    run mix "$TMP/nod.json" --slot nod --bake "$TMP/bake-out.glb"
    check_error 1 "nod.json: --bake needs a skeleton to pose, and the file has none" "mix --bake without a skeleton"
    run mix "$FOX" $MIX --bake "$TMP/no/such/dir/bake-out.glb"
    check_error 1 "bake-out.glb: cannot write glTF" "mix --bake unwritable"
    if ls "$TMP"/bake-out.* "$TMP"/no 2>/dev/null | grep -q .; then fail "mix --bake errors left a file"; else pass; fi
    run convert "$FOX" "$TMP/fox-run.bvh" --anim Run --rate 30 --euler XYZ
    check_ok "convert glb -> bvh"
    check_contains "^wrote .*fox-run.bvh: 24 joints, 36 frames at 0.0333333333 s \(30 Hz\)$" "Fox to BVH: summary"
    if grep -q "CHANNELS 3 Xrotation Yrotation Zrotation" "$TMP/fox-run.bvh"; then pass; else fail "Fox to BVH: --euler XYZ"; fi
    run plot "$FOX" --anim Walk --channel 'b_Hip_01.*' -o "$TMP/fox-plot.png"
    check_ok "plot Fox"
    run render "$FOX" --anim Walk -o "$TMP/fox-render.png"
    check_ok "render Fox"
    run bench "$FOX" --slot Walk --slot Run --sync --frames 30 --repeat 2 --format json
    check_ok "bench Fox"
    run demo "$FOX" -o "$TMP/fox-demo.png"
    check_ok "demo Fox"
    check_png "$TMP/fox-demo.png" "demo Fox"
    run compress "$FOX" --anim Walk --units-per-meter 100 -o "$TMP/fox-walk.amxc"
    check_ok "compress Fox"
    check_contains "^source keys: 378$" "compress Fox: Walk's 378 keys"
    check_at_most "$(field 'max position error')" 0.1 "compress Fox: max mm"
    check_at_most "$(field 'max rotation error')" 0.01 "compress Fox: max deg"
    check_contains "^within tolerances: yes$" "compress Fox: within"
    check_clip_file "$TMP/fox-walk.amxc" "compress Fox"
    # What animix makes converts too: an additive animation (key for key:
    # the same samples), a compressed clip decoded on the skeleton it was
    # made for (exact at its frames: the decoded .amx and the .glb sample
    # alike; the source Walk within the compression's error).
    run additive "$FOX" --anim Walk -o "$TMP/fox-add.amx"
    run convert "$TMP/fox-add.amx" "$TMP/fox-add.glb"
    check_ok "convert additive output to glTF"
    run sample "$TMP/fox-add.amx" --anim Walk_additive --from 0 --to 0.7 --step 0.05
    cp "$OUT" "$TMP/fox-add.csv"
    run sample "$TMP/fox-add.glb" --anim Walk_additive --from 0 --to 0.7 --step 0.05
    check_same "$TMP/fox-add.csv" "additive output written as glTF samples the same"
    run convert "$TMP/fox-walk.amxc" "$TMP/fox-walk-clip.glb" --skeleton-from "$FOX"
    check_ok "convert a compressed clip to glTF"
    check_contains "^wrote .*fox-walk-clip.glb: 24 nodes, 1 skins, 1 animations, 21 channels \(21 key for key\)$" "compressed clip to glTF: summary"
    run convert "$TMP/fox-walk.amxc" "$TMP/fox-walk-clip.amx" --skeleton-from "$FOX"
    run sample "$TMP/fox-walk-clip.amx" --anim fox-walk --from 0 --to 0.7 --step 0.05
    cp "$OUT" "$TMP/fox-clip.csv"
    run sample "$TMP/fox-walk-clip.glb" --anim fox-walk --from 0 --to 0.7 --step 0.05
    check_same "$TMP/fox-clip.csv" "decoded clip: .glb and .amx sample alike"
    run sample "$FOX" --anim Walk --from 0 --to 0.7 --step 0.05
    cp "$OUT" "$TMP/fox-walk.csv"
    run sample "$TMP/fox-walk-clip.glb" --anim fox-walk --from 0 --to 0.7 --step 0.05
    check_close "$TMP/fox-walk.csv" 0.01 "decoded clip samples as its source within the compression's error (Fox: cm)"
    run convert "$TMP/fox-walk.amxc" "$TMP/clip-out.glb"
    check_error 2 "a compressed clip holds no skeleton: give --skeleton-from FILE" "convert a clip without --skeleton-from"
    run convert "$TMP/fox-walk.amxc" "$TMP/clip-out.glb" --skeleton-from "$TMP/nod.json"
    check_error 1 "nod.json: the file has no skeleton to decode the clip on" "convert a clip onto a file without skeleton"
    run convert "$TMP/fox-walk.amxc" "$TMP/clip-out.glb" --skeleton-from "$CHAR"
    check_error 1 "fox-walk.amxc: no skeleton of .* is the one the clip was compressed for" "convert a clip onto another skeleton"
    run convert "$FOX" "$TMP/clip-out.glb" --skeleton-from "$FOX"
    check_error 2 "--skeleton-from applies to a compressed clip" "convert --skeleton-from a non-clip"
    if ls "$TMP"/clip-out.* 2>/dev/null | grep -q .; then fail "clip conversion errors left a file"; else pass; fi
    head -c 3000 "$FOX" >"$TMP/fox-cut.glb"
    run info "$TMP/fox-cut.glb"
    check_error 1 "^animix: $TMP/fox-cut.glb: " "truncated Fox.glb"
fi

MORPH=$DATA/gltf/AnimatedMorphCube.gltf
if [ -f "$MORPH" ]; then
    # morph weights: refused by a plain conversion with the way out, written onto the file with the mesh
    run convert "$MORPH" "$TMP/morph.glb"
    check_error 1 "^animix: $TMP/morph.glb: cannot write glTF: animation 'Square' track 'AnimatedMorphCube.morph0': morph target weights need the meshes, .*animix convert IN --onto CHARACTER.glb -o OUT.glb .*--drop-unsupported$" "convert morph weights without --onto"
    if [ -e "$TMP/morph.glb" ]; then fail "convert morph weights: left a file"; else pass; fi
    run convert "$MORPH" --onto "$MORPH" -o "$TMP/morph.glb"
    check_ok "convert morph weights --onto the file with the mesh"
    run sample "$MORPH" --anim Square --at 0.5,1.5
    cp "$OUT" "$TMP/morph.csv"
    run sample "$TMP/morph.glb" --anim 'Square#1' --at 0.5,1.5
    check_same "$TMP/morph.csv" "morph weights onto the mesh sample as the source"
fi

BVH=$DATA/bvh/01_01.bvh
if [ -f "$BVH" ]; then
    run sample "$BVH" --at 0,1 --channel 'Hips.*'
    check_ok "sample BVH"
    run render "$BVH" -o "$TMP/bvh.png" --frames 6
    check_ok "render BVH"
    head -c 5000 "$BVH" >"$TMP/bvh-cut.bvh"
    run info "$TMP/bvh-cut.bvh"
    check_error 1 "^animix: $TMP/bvh-cut.bvh: " "truncated BVH"
fi

WALK=$DATA/fbx/walk.fbx
if [ -f "$WALK" ] && [ "$assimp" = yes ]; then
    run render "$WALK" -o "$TMP/fbx.png" --frames 4
    check_ok "render FBX"
    run convert "$WALK" "$TMP/walk.amx"
    check_ok "convert FBX -> amx"
fi

# Truncated real files: never a crash.
crashes=0
for f in "$FOX" "$DATA/gltf/cesium_man.gltf" "$BVH"; do
    [ -f "$f" ] || continue
    size=$(wc -c <"$f")
    for cut in 1 12 20 100 1000 $((size / 3)) $((size / 2)) $((size - 1)); do
        [ "$cut" -lt "$size" ] || continue
        name=$TMP/prefix-$(basename "$f")
        head -c "$cut" "$f" >"$name"
        "$ANIMIX" info "$name" >/dev/null 2>&1
        s=$?
        [ "$s" -le 1 ] || crashes=$((crashes + 1))
    done
done
if [ "$crashes" -eq 0 ]; then pass; else fail "$crashes truncated real files crashed"; fi

echo "test_cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
