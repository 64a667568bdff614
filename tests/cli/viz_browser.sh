#!/usr/bin/env bash
# `nova viz` in a real browser: headless Chromium opens OUT/index.html#frame=N at two frames of
# KITTI sequence 0000 and the screenshots' PIXELS are checked — the GT colour, the colours of the
# tracks present at that frame and the callout colours of its events must be drawn on the BEV
# canvas, and the two frames must differ. Skips (77) without Chromium, numpy or KITTI data.
# usage: viz_browser.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
SHARED=$3
CHROMIUM=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
[ -n "$CHROMIUM" ] || { echo "no chromium"; exit 77; }
PY=/usr/bin/python3   # the system interpreter, which has numpy (the python3 on PATH may not)
"$PY" -c 'import numpy' 2>/dev/null || { echo "no /usr/bin/python3 with numpy"; exit 77; }
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
die() { echo "FAIL: $*"; exit 1; }
cd "$SRC"
source "$SRC/tests/cli/lib/kitti_subset.sh"
kitti_subset "$SHARED" "$T/gt"
head -1 "$kitti/seqmap.txt" > "$T/gt/seqmap.txt"

"$NOVA" track --config configs/kitti.yaml --data "$T/gt" --out "$T/res" --scorer kinematic >/dev/null 2>"$T/err" \
  || die "track: $(tail -3 "$T/err")"
"$NOVA" viz --gt "$T/gt" --results "$T/res" --out "$T/v" >/dev/null 2>"$T/err" || die "viz: $(cat "$T/err")"

# Two frames: the one with the most kinds of event (then the most events), and the one with the
# most GT boxes besides it.
read -r F1 F2 < <("$PY" - "$T/v/index.html" <<'EOF'
import collections, json, re, sys
html = open(sys.argv[1]).read()
d = json.loads(re.search(r'id="nova-data">(.*?)</script>', html, re.S).group(1))
n = collections.Counter(e["f"] for e in d["events"])
kinds = collections.defaultdict(set)
for e in d["events"]:
    kinds[e["f"]].add(e["k"])
f1 = max(n, key=lambda f: (len(kinds[f]), n[f]))
f2 = max((f for f in d["frames"] if f["f"] != f1), key=lambda f: len(f["gt"]))["f"]
print(f1, f2)
EOF
)
[ -n "${F1:-}" ] || die "no event frame found in the viewer's data"
shot() {
  timeout 90 "$CHROMIUM" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$T/profile" \
    --window-size=1200,900 --screenshot="$2" "file://$T/v/index.html#frame=$1" >"$T/chromium.log" 2>&1
  [ -s "$2" ] || die "no screenshot of frame $1: $(tail -3 "$T/chromium.log")"
}
shot "$F1" "$T/f1.png"
shot "$F2" "$T/f2.png"
echo "screenshots of frames $F1 and $F2"

"$PY" - "$SRC/tests/cli/lib" "$T/v/index.html" "$T/f1.png" "$T/f2.png" "$F1" "$F2" <<'EOF'
import json, re, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from png_pixels import count_colour, read_png_rgb
html = open(sys.argv[2]).read()
d = json.loads(re.search(r'id="nova-data">(.*?)</script>', html, re.S).group(1))
frames = {f["f"]: f for f in d["frames"]}
pal = d["colours"]["palette"]
# The BEV canvas of a 1200 × 900 window: below the 44 px bar, left of the 360 px side panel,
# above the 44 px event strip.
crop = (slice(50, 850), slice(0, 830))
ok = True
def expect(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
shots = {}
for path, f in ((sys.argv[3], int(sys.argv[5])), (sys.argv[4], int(sys.argv[6]))):
    img = read_png_rgb(path)
    expect(img.shape == (900, 1200, 3), "frame %d: screenshot is 1200 x 900 (%s)" % (f, img.shape))
    bev = img[crop]
    shots[f] = bev
    fr = frames[f]
    if fr["gt"]:
        n = count_colour(bev, d["colours"]["gt"])
        expect(n >= 10 * len(fr["gt"]), "frame %d: %d GT-colour pixels for %d GT boxes" % (f, n, len(fr["gt"])))
    ids = sorted({b[0] for b in fr["tr"] if b[7] not in ("dropped", "not-evaluated")})
    n = sum(count_colour(bev, c) for c in {pal[i % len(pal)] for i in ids})
    expect(n >= 20 * len(ids), "frame %d: %d track-colour pixels for %d tracks" % (f, n, len(ids)))
    kinds = {e["k"] for e in d["events"] if e["f"] == f}
    for k in sorted(kinds):
        n = count_colour(bev, d["colours"]["events"][k])
        expect(n >= 150, "frame %d: %d pixels of the %s callout colour" % (f, n, k))
    # No callout colour where the frame has no event of that kind (palette colours are far from them).
    for k in sorted(set(d["colours"]["events"]) - kinds):
        n = count_colour(bev, d["colours"]["events"][k], tolerance=4)
        expect(n < 20, "frame %d: %d pixels of the %s colour, which has no event here" % (f, n, k))
a, b = shots.values()
diff = float(np.any(a != b, axis=2).mean())
expect(diff > 0.005, "the two frames differ in %.2f %% of the canvas" % (100 * diff))
sys.exit(0 if ok else 1)
EOF
rc=$?
[ $rc -eq 0 ] && echo PASS
exit $rc
