#!/usr/bin/env python3
"""Convert a LAMMPS data file of the anchor deck (atom_style sphere) into granlab's grain-state
CSV, so granlab-sim --initial-state starts from exactly the layer LAMMPS starts from.
usage: lammps_data_to_csv.py DATA_FILE OUT.csv   (mobile grains: atom type 1)"""
import sys

data, out = sys.argv[1], sys.argv[2]
atoms, velocities, section = {}, {}, None
with open(data) as f:
    for line in f:
        words = line.split("#")[0].split()
        if not words:
            continue
        if words[0] in ("Atoms", "Velocities"):
            section = words[0]
            continue
        if words[0][0].isalpha():
            section = None
            continue
        if section == "Atoms":  # id type diameter density x y z [image flags]
            if words[1] == "1":
                atoms[int(words[0])] = (float(words[4]), float(words[5]), 0.5 * float(words[2]))
        elif section == "Velocities":  # id vx vy vz wx wy wz
            velocities[int(words[0])] = (float(words[1]), float(words[2]), float(words[6]))
with open(out, "w") as f:
    f.write("x,y,radius,vx,vy,w\n")
    for i in sorted(atoms):
        x, y, r = atoms[i]
        vx, vy, w = velocities.get(i, (0.0, 0.0, 0.0))
        f.write(f"{x:.17g},{y:.17g},{r:.17g},{vx:.17g},{vy:.17g},{w:.17g}\n")
print(f"{out}: {len(atoms)} grains")
