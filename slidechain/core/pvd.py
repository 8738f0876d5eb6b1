"""ParaView collections: a ``.pvd`` file listing VTU files with their times (s), so that
ParaView's time controls step through a stage's fields at their physical times.

Written next to the files it lists (relative paths): ``infiltration/fields.pvd`` by
slidechain/infiltration/solve.py, ``runout/sph_<law>/frames.pvd`` by slidechain/runout/sph.py.
"""
from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> Path:
    """Write ``path`` listing (time in s, file relative to the .pvd's folder), in time order."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, f in sorted(entries, key=lambda e: e[0]):
        lines.append(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(f)}/>')
    lines += ["  </Collection>", "</VTKFile>"]
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    os.replace(tmp, path)
    return path
