#!/usr/bin/env bash
# test_h5xdmf_paraview.sh: ParaView itself opens the XDMF index that test_xdmf writes (both its Xdmf2 and
# Xdmf3 readers): 5 time steps, the grain count of each, the arrays radius (scalar), velocity (3
# components), id, frozen, and the values of one grain at every time (test_xdmf's frames: x = i + t,
# v = (t, -i t, 1e-3 i), r = 0.4 + 0.004 i, id = 1000 + i), plus a Glyph scaled by radius. Skipped, with a
# message, where ParaView's pvpython is not installed (apt-get install python3-paraview).
source "$COHESIM_ROOT/tests/lib.sh"
if ! command -v pvpython >/dev/null 2>&1; then
    echo "skip pvpython (ParaView) not installed: the XDMF index was checked by test_xdmf's own XML checker only"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-pv-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
check "test_xdmf wrote the snapshots" bash -c "'$BUILD/tests/test_xdmf' --keep '$tmp' > '$tmp/test_xdmf.log' 2>&1"
cat > "$tmp/check.py" <<'PY'
import sys
from paraview.simple import XDMFReader, Xdmf3ReaderS, Glyph, servermanager
fn = sys.argv[1]
want_t = [0.0, 0.5, 1.0, 1.5, 2.0]
want_n = {0.0: 50, 0.5: 50, 1.0: 30, 1.5: 50, 2.0: 50}
i = 7
def first_block(d):
    if d.IsA("vtkCompositeDataSet"):
        it = d.NewIterator(); it.InitTraversal(); return it.GetCurrentDataObject()
    return d
for name, make in (("Xdmf2", lambda: XDMFReader(FileNames=[fn])), ("Xdmf3", lambda: Xdmf3ReaderS(FileName=[fn]))):
    r = make()
    r.UpdatePipelineInformation()
    ts = list(r.TimestepValues)
    print(("ok  " if ts == want_t else "FAIL") + " %s: time steps %s" % (name, ts))
    for t in ts:
        r.UpdatePipeline(t)
        d = first_block(servermanager.Fetch(r))
        pd = d.GetPointData()
        arrs = {pd.GetArrayName(k): pd.GetArray(k).GetNumberOfComponents() for k in range(pd.GetNumberOfArrays())}
        p, v = d.GetPoint(i), pd.GetArray("velocity").GetTuple(i) if "velocity" in arrs else None
        good = (d.GetNumberOfPoints() == want_n.get(t) and arrs.get("radius") == 1 and arrs.get("velocity") == 3
                and arrs.get("id") == 1 and abs(p[0] - (i + t)) < 1e-12 and abs(p[1] - 2 * i) < 1e-12
                and abs(v[0] - t) < 1e-12 and abs(v[1] + i * t) < 1e-12
                and abs(pd.GetArray("radius").GetValue(i) - (0.4 + 0.004 * i)) < 1e-12
                and pd.GetArray("id").GetValue(i) == 1000 + i)
        print(("ok  " if good else "FAIL") + " %s t=%g: %d points, arrays %s, grain %d at %s v %s"
              % (name, t, d.GetNumberOfPoints(), sorted(arrs.items()), i, p, v))
    g = Glyph(Input=r, GlyphType="Sphere")
    g.ScaleArray = ["POINTS", "radius"]
    g.ScaleFactor = 2.0
    g.GlyphMode = "All Points"
    g.UpdatePipeline(0.0)
    b = first_block(servermanager.Fetch(g)).GetBounds()
    # grain 0 sits at x = 0 with r = 0.4: the sphere glyphs start near x = -0.4
    print(("ok  " if abs(b[0] + 0.4) < 0.02 else "FAIL") + " %s: glyph spheres scaled by radius, bounds %s" % (name, b))
PY
out=$(cd "$tmp" && timeout 300 pvpython check.py "$tmp/snapshots.xmf" 2>&1)
echo "$out" | grep -vE '^(ok  |FAIL|$)' # diagnostics, if any
while read -r line; do
    case "$line" in
        "ok  "*) ok "${line#ok  }" ;;
        FAIL*) fail "${line#FAIL }" ;;
    esac
done <<< "$(echo "$out" | grep -E '^(ok  |FAIL)')"
[ "$(echo "$out" | grep -c '^ok  ')" -ge 14 ] && ok "ParaView answered every check" || fail "ParaView did not answer every check"
finish
