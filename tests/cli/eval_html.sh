#!/usr/bin/env bash
# `nova eval --html`: one self-contained page (no script, no external resource) holding the same
# numbers as --markdown — every cell of the per-class / Base / Novel / All table and of the
# per-sequence table — and the curves inline, for the KITTI protocol (simulated KITTI-layout set)
# and the nuScenes one (simulated nuScenes-layout set); a bad --html target is refused up front
# (one line, exit 2, nothing written).
# usage: eval_html.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
command -v python3 >/dev/null || exit 77
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; exit 1; }
cd "$SRC"
source "$SRC/tests/cli/lib/check_error.sh"

"$NOVA" simulate --preset configs/sim/kitti_demo.yaml --format kitti --scenes 2 --out "$T/kitti" --quiet || die "simulate kitti"
"$NOVA" track --config configs/kitti.yaml --data "$T/kitti" --detector sim_ov --scorer kinematic --out "$T/kres" \
  >/dev/null 2>&1 || die "track kitti"
"$NOVA" eval --protocol kitti --config configs/kitti.yaml --gt "$T/kitti" --results "$T/kres" --markdown "$T/k.md" \
  --html "$T/k.html" >/dev/null 2>"$T/k.err" || die "eval kitti --html: $(cat "$T/k.err")"
grep -q "wrote $T/k.html" "$T/k.err" || die "no 'wrote' line for the page"

"$NOVA" simulate --preset configs/sim/nuscenes.yaml --format nuscenes --seed 7 --scenes 2 --out "$T/nus" --quiet || die "simulate nus"
"$NOVA" track --config configs/nuscenes.yaml --data "$T/nus" --detector sim_ov --scorer kinematic --out "$T/nres" \
  >/dev/null 2>&1 || die "track nus"
"$NOVA" eval --protocol nuscenes --gt "$T/nus" --version v1.0-trainval --eval-set all \
  --results "$T/nres/tracking_submission.json" --markdown "$T/n.md" --html "$T/n.html" >/dev/null 2>"$T/n.err" \
  || die "eval nuscenes --html: $(cat "$T/n.err")"

python3 - "$T/k.md" "$T/k.html" Car sAMOTA "$T/n.md" "$T/n.html" car AMOTA <<'PY' || fail=1
import html.parser, re, sys

def md_tables(text):
    """Markdown tables as {section: [[cells]]}."""
    out, section = {}, None
    for line in text.splitlines():
        if line.startswith("## "): section = line[3:].strip()
        elif line.startswith("|") and not line.startswith("|---"):
            out.setdefault(section, []).append([c.strip().strip("*") for c in line.strip("|").split("|")])
    return out

class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(); self.tables, self.section, self.cell, self.row = {}, None, None, None
        self.in_h2, self.tags = False, set()
    def handle_starttag(self, tag, attrs):
        self.tags.add(tag)
        if tag == "h2": self.in_h2, self.section = True, ""
        elif tag == "tr": self.row = []
        elif tag in ("td", "th"): self.cell = ""
    def handle_endtag(self, tag):
        if tag == "h2": self.in_h2 = False
        elif tag in ("td", "th"): self.row.append(self.cell.strip()); self.cell = None
        elif tag == "tr": self.tables.setdefault(self.section, []).append(self.row)
    def handle_data(self, d):
        if self.in_h2: self.section += d
        if self.cell is not None: self.cell += d

args = sys.argv[1:]
for md_path, html_path, cls, metric in (args[0:4], args[4:8]):
    text = open(html_path, encoding="utf-8").read()
    # Self-contained: no script, no stylesheet or image link, no URL but the SVG namespace.
    assert "<script" not in text and "<link" not in text and "<img" not in text, html_path + ": loads something"
    urls = set(re.findall(r"https?://[^\"' )]+", text))
    assert urls <= {"http://www.w3.org/2000/svg"}, "%s: external URLs %s" % (html_path, urls)
    assert text.count("<svg") >= 3 and text.count("<svg") == text.count("</svg>"), html_path + ": curves not inline"
    assert len(set(re.findall(r'id="([^"]+)"', text))) == len(re.findall(r'id="([^"]+)"', text)), "duplicate ids"
    page = Page(); page.feed(text)
    md = md_tables(open(md_path, encoding="utf-8").read())
    for section in ("Per class", "Per sequence"):
        assert section in md, md_path + ": no " + section
        if page.tables.get(section) != md[section]:
            print("FAIL %s %s: html and markdown tables differ" % (html_path, section)); sys.exit(1)
    head = md["Per class"][0]
    col = next(i for i, h in enumerate(head) if h.split(" ")[0] == metric)
    row = next(r for r in md["Per class"] if r[0] == cls)
    for agg in ("Base", "Novel", "All"):
        assert any(r[0] == agg for r in page.tables["Per class"]), agg + " row missing"
    print("ok   %s: tables = markdown's (%d + %d rows), %s %s %s, %d inline charts" % (
        html_path.rsplit("/", 1)[1], len(md["Per class"]), len(md["Per sequence"]), cls, metric, row[col],
        text.count("<svg")))
PY

# A folder where the page should go: refused before evaluating, nothing written.
mkdir -p "$T/adir"
evalk() { local name=$1; shift; "$NOVA" eval --protocol kitti --config configs/kitti.yaml --gt "$T/kitti" --results "$T/kres" --json "$T/out_$name" "$@"; }
check html_folder "$T/adir" evalk html_folder --html "$T/adir"
# A missing folder for the page: exit 2 after the evaluation, and no report file at all (not the JSON alone).
err=$(evalk html_missing_dir --html "$T/nodir/r.html" 2>&1 >/dev/null); rc=$?
if [ $rc -ne 2 ] || ! printf '%s' "$err" | grep -qF "$T/nodir/r.html: folder $T/nodir does not exist (no report file written)" \
   || [ -e "$T/out_html_missing_dir" ] || [ -e "$T/nodir" ]; then
  echo "FAIL html_missing_dir: exit $rc, '$err'"; fail=1
else
  echo "ok   html_missing_dir: $(printf '%s' "$err" | tail -1)"
fi
"$NOVA" eval --protocol kitti --help | grep -q -- '--html' || { echo "FAIL kitti --help lacks --html"; fail=1; }
"$NOVA" eval --protocol nuscenes --help | grep -q -- '--html' || { echo "FAIL nuscenes --help lacks --html"; fail=1; }
[ $fail -eq 0 ] && echo PASS
exit $fail
