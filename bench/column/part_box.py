"""The imaged box of a column's part (column.h5): the periodic square, and z from the lowest to the highest
sphere centre of the printed layers (the layers' own band records were taken when each was printed; the part
has risen since)."""
import sys

import h5py

with h5py.File(sys.argv[1]) as f:
    w = float(f.attrs["width"])
    z = f["/z"][:]
print(f"0,{w!r},0,{w!r},{float(z.min())!r},{float(z.max())!r}")
