#!/usr/bin/env python3
"""Oblique impacts with the tangential spring in granlab and in LAMMPS, side by side.

granlab: build/bench/oblique_impacts (a grain on an equal grain, a grain on a sphere of the
glued bottom row; spring matched to beta0, Verlet at t_c/50, 0.1 m/s). LAMMPS (Debian's `lmp`):
the same two spheres, masses, radii, velocities, dt and first touch, 2D (`enforce2d`, sphere
inertia), `pair_style granular` with `hooke KN GN damping velocity tangential linear_history KT
XGT MU`, GN and XGT * GN the pair's gamma_n and gamma_t as granlab derives them, the bottom sphere
held in place. Prints the markdown table of beta(psi) for docs/VALIDATION.md and the largest
difference between the two engines.
  python3 bench/lammps_oblique.py [BUILD_DIR] [--beta0 0.44]
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

ap = argparse.ArgumentParser()
ap.add_argument("build", nargs="?", default=os.path.join(os.path.dirname(__file__), "..", "build"))
ap.add_argument("--beta0", type=float, default=0.44)
ap.add_argument("--angles", default="1,3,5,8,10,12,15,18,20,22,24,26,28,30,34,40,50,60,70,80,88")
args = ap.parse_args()

out = subprocess.run([os.path.join(args.build, "bench", "oblique_impacts"), str(args.beta0)],
                     check=True, capture_output=True, text=True).stdout
rows, meta = {}, {}
for line in out.splitlines():
    if line.startswith("# partner"):
        partner = line.split()[2].rstrip(":")
        fields = dict(part.strip().split(" ")[:2] for part in line.split(":", 1)[1].split(","))
        meta[partner] = {"zeta_t": float(fields["zeta_t"]), "dt": float(fields["dt"])}
    elif line and not line.startswith("partner"):
        p, deg, e, beta, walton, spin, spin_w = line.split(",")
        rows[(p, float(deg))] = (float(e), float(beta), float(walton), float(spin))

# The scene of bench/oblique_impacts.cpp.
d, rho, kn, e_n = 0.56e-3, 2500.0, 1e4, 0.75
r, rb = d / 2, 0.07e-3
m = rho * math.pi * d ** 3 / 6
zeta_n = -math.log(e_n) / math.sqrt(math.pi ** 2 + math.log(e_n) ** 2)
kt_ratio, q = 2.0 / 7.0, 3.5
mu = {"grain": 0.10, "bottom": 0.13}


def lammps_beta(partner, deg):
    dt, zeta_t = meta[partner]["dt"], meta[partner]["zeta_t"]
    m_eff = m / 2 if partner == "grain" else m
    gamma_n = 2 * zeta_n * math.sqrt(kn * m_eff)
    gamma_t = 2 * zeta_t * math.sqrt(kt_ratio * kn * m_eff / q)
    psi = math.radians(deg)
    vn, vt = 0.1 * math.cos(psi), 0.1 * math.sin(psi)
    clearance = 10.0 * vn * dt
    if partner == "grain":
        atoms = [(2, 2 * r + clearance, 0.0, d, -0.5 * vn, 0.5 * vt), (2, 0.0, 0.0, d, 0.5 * vn, -0.5 * vt)]
        nx, ny = 1.0, 0.0
    else:
        atoms = [(1, 0.0, r + rb + clearance, d, -vt, -vn), (2, 0.0, 0.0, 2 * rb, 0.0, 0.0)]
        nx, ny = 0.0, 1.0
    lines = ["units si", "dimension 2", "boundary p p p", "atom_style sphere",
             "atom_modify map array", "comm_modify vel yes",
             "region box block -0.005 0.005 -0.005 0.005 -0.001 0.001", "create_box 2 box"]
    for k, (typ, x, y, diam, vx, vy) in enumerate(atoms, start=1):
        lines.append(f"create_atoms 1 single {x!r} {y!r} 0.0")
        lines.append(f"set atom {k} diameter {diam!r}")
        lines.append(f"set atom {k} mass {m!r}")
        lines.append(f"velocity all set NULL NULL 0.0")
    lines.append("group mobile id 1 2" if partner == "grain" else "group mobile id 1")
    for k, (typ, x, y, diam, vx, vy) in enumerate(atoms, start=1):
        lines.append(f"group a{k} id {k}")
        lines.append(f"velocity a{k} set {vx!r} {vy!r} 0.0")
    lines += [
        "pair_style granular",
        f"pair_coeff * * hooke {kn!r} {gamma_n!r} damping velocity tangential linear_history "
        f"{kt_ratio * kn!r} {gamma_t / gamma_n!r} {mu[partner]!r}",
        "neighbor 1e-4 bin", "neigh_modify delay 0 every 1 check yes",
        "fix nve mobile nve/sphere", "fix e2d all enforce2d", f"timestep {dt!r}",
        "thermo 0", "run 400",
        "write_dump all custom DUMP id vx vy omegaz modify sort id"]
    with tempfile.TemporaryDirectory() as tmp:
        dump = os.path.join(tmp, "end.dump")
        path = os.path.join(tmp, "impact.in")
        with open(path, "w") as f:
            f.write("\n".join(lines).replace("DUMP", dump) + "\n")
        subprocess.run(["lmp", "-in", path, "-log", "none"], capture_output=True, text=True,
                       check=True)
        atoms_out = [l.split() for l in open(dump).read().split("ITEM: ATOMS")[1].splitlines()[1:]]
    (_, vx1, vy1, w1), (_, vx2, vy2, w2) = [map(float, a) for a in atoms_out[:2]]
    sx, sy = -ny, nx
    if partner == "grain":
        dvx, dvy, spin = vx1 - vx2, vy1 - vy2, r * (w1 + w2)
    else:
        dvx, dvy, spin = vx1, vy1, r * w1
    vs1 = dvx * sx + dvy * sy - spin
    vn1 = dvx * nx + dvy * ny
    return -vs1 / vt, vn1 / vn


print(f"beta0 = {args.beta0}: tangential restitution beta(psi), granlab and LAMMPS "
      f"(hooke + linear_history), Walton's model")
print()
print("| partner | ψ (°) | Walton | granlab | LAMMPS | granlab − LAMMPS | granlab − Walton |")
print("|---|---:|---:|---:|---:|---:|---:|")
worst = {"engines": 0.0, "walton": 0.0}
for partner in ("grain", "bottom"):
    for deg in map(float, args.angles.split(",")):
        e, beta, walton, spin = rows[(partner, deg)]
        lb, le = lammps_beta(partner, deg)
        worst["engines"] = max(worst["engines"], abs(beta - lb))
        worst["walton"] = max(worst["walton"], abs(beta - walton))
        print(f"| {partner} | {deg:.0f} | {walton:.4f} | {beta:.4f} | {lb:.4f} | "
              f"{beta - lb:+.4f} | {beta - walton:+.4f} |")
print()
print(f"largest |granlab − LAMMPS| = {worst['engines']:.4f}; "
      f"largest |granlab − Walton| = {worst['walton']:.4f}")
