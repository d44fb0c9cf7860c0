"""The imaged box of a column's part: the periodic square, and z over the printed layers' bands (the lowest
centre of the last layer to the highest of the first)."""
import json
import sys

c = json.load(open(sys.argv[1]))["column"]
lo = min(l["band_low"] for l in c["layers"])
hi = max(l["band_high"] for l in c["layers"])
print(f"0,{c['width']!r},0,{c['width']!r},{lo!r},{hi!r}")
