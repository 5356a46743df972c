#!/usr/bin/env python3
"""Reads a DXF written by infl_sheet_dxf_write with ezdxf (python3-ezdxf) and checks it
against a plain-text expectation file: one line per curve, "layer closed n x0 y0 x1 y1 ...".
Exit 0 when ezdxf reads it without structural errors, $INSUNITS is 4 (mm) and every
LWPOLYLINE matches (coordinates to 1e-9 mm). Usage: dxf_check.py FILE.dxf EXPECTED.txt"""
import sys

import ezdxf
from ezdxf import recover


def main():
    path, expected_path = sys.argv[1], sys.argv[2]
    doc = ezdxf.readfile(path)
    assert doc.header.get("$INSUNITS") == 4, "units: %r" % doc.header.get("$INSUNITS")
    _, auditor = recover.readfile(path)
    assert not auditor.has_errors, "audit errors: %r" % [str(e) for e in auditor.errors]
    polylines = list(doc.modelspace().query("LWPOLYLINE"))
    expected = [line.split() for line in open(expected_path) if line.strip()]
    assert len(polylines) == len(expected), "%d polylines, expected %d" % (len(polylines), len(expected))
    for k, (e, want) in enumerate(zip(polylines, expected)):
        layer, closed, n = want[0], int(want[1]), int(want[2])
        pts = [float(v) for v in want[3:]]
        assert e.dxf.layer == layer, "polyline %d layer %s, expected %s" % (k, e.dxf.layer, layer)
        assert bool(e.closed) == bool(closed), "polyline %d closed %r" % (k, e.closed)
        got = list(e.get_points("xy"))
        assert len(got) == n, "polyline %d has %d points, expected %d" % (k, len(got), n)
        for j, (x, y) in enumerate(got):
            assert abs(x - pts[2 * j]) <= 1e-9 and abs(y - pts[2 * j + 1]) <= 1e-9, \
                "polyline %d point %d (%r, %r) vs (%r, %r)" % (k, j, x, y, pts[2 * j], pts[2 * j + 1])
    print("dxf ok: %d polylines, ezdxf %s" % (len(polylines), ezdxf.__version__))


if __name__ == "__main__":
    main()
