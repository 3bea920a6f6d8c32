# Peer benchmark script for YADE (Debian package "yade", 2023.02a): the system of
# bench/lammps_iso_compress.in as close as YADE expresses it. n = 4*NC^3 spheres (NC=10 -> 4000),
# diameter 1, mass 1 (density 6/pi), on an FCC lattice at solid fraction 0.45 in a periodic cell,
# Gaussian velocities at kT = 1 (zero momentum), Hertz-Mindlin contacts
# (Law2_ScGeom_MindlinPhys_Mindlin) with E = 7.0e6, nu = 0.3, mu = 0.3, dt = 2.5e-4, no
# gravity, no numerical damping; phase 1 (WARM steps) compresses, phase 2 (NSTEP steps) is the
# timed dense phase, whose rate it prints as "atom-steps/s:".
# Run:  NSTEP=20000 PHI=0.5827 yade -n -x -j1 bench/yade_iso_compress.py
#       (settings from the environment: NC, WARM, NSTEP, PHI, MU, STRESS)
# What differs from the LAMMPS input:
#  - STRESS=0 (the default): no stress control in the runs compared. YADE has a
#    stress-controlled periodic cell (PeriTriaxController, STRESS=1: goal P = 1, cell mass = the
#    total particle mass, as granpack's M), but its cell equation is not LAMMPS's nph nor
#    granpack's: with that mass 256 spheres reach Phi 0.577 at P = 1 in the 40000 steps, 4000
#    spheres only Phi 0.461 (0.476 after 60000), so its dense phase would not be the others'.
#    The default run instead shrinks the cell at a constant strain rate (Cell.velGrad) from
#    Phi = 0.45 to Phi = PHI in the WARM steps, PHI being the solid fraction granpack's
#    stress-controlled run reaches at P = 1 (0.5827 at n = 4000; bench/vs_peers.sh passes the
#    one of its own granpack run), then holds the cell fixed at that Phi during the timed
#    phase; the dense state's pressure is whatever the compression left;
#  - normal damping: MindlinPhys's viscous betan = 0.98 of critical, as granpack's zeta (LAMMPS:
#    Tsuji with restitution 0.5), no tangential damping; tangential: YADE's incremental Mindlin
#    spring (LAMMPS: mindlin_rescale; granpack: Walton's rescaling);
#  - the neighbour search: YADE's sort-and-sweep collider on bounds enlarged by verletDist =
#    0.05 each side (pairs within a gap of 0.1, as the others' skin 0.1), not a Verlet list;
#  - the velocities come from Python's Mersenne Twister seeded 4928459, not LAMMPS's or
#    granpack's generator (no code here draws the same numbers).
import math
import os
import random
import time

NC = int(os.environ.get('NC', '10'))
WARM = int(os.environ.get('WARM', '40000'))
NSTEP = int(os.environ.get('NSTEP', '20000'))
PHI = float(os.environ.get('PHI', '0.5827'))
MU = float(os.environ.get('MU', '0.3'))
STRESS = os.environ.get('STRESS', '0') == '1'
DT = 2.5e-4

a = (4.0 / 0.8594) ** (1.0 / 3.0)  # FCC lattice constant at reduced density 0.8594: Phi 0.45
L0 = NC * a
O.periodic = True
O.cell.setBox(L0, L0, L0)
mat = O.materials.append(
    FrictMat(young=7.0e6, poisson=0.3, frictionAngle=math.atan(MU), density=6.0 / math.pi))
basis = [(0.0, 0.0, 0.0), (0.5, 0.5, 0.0), (0.5, 0.0, 0.5), (0.0, 0.5, 0.5)]
for i in range(NC):
    for j in range(NC):
        for k in range(NC):
            for b in basis:
                O.bodies.append(
                    sphere(((i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a), 0.5, material=mat))
n = len(O.bodies)
rng = random.Random(4928459)
vs = [Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)) for _ in range(n)]
mean = sum(vs, Vector3.Zero) / n
vs = [v - mean for v in vs]
scale = math.sqrt(3.0 * n / sum(v.squaredNorm() for v in vs))  # kT = 1 exactly
for body, v in zip(O.bodies, vs):
    body.state.vel = v * scale

engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.05),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(betan=0.98, betas=0.0)],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
]
if STRESS:
    # maxUnbalanced, relStressTol tiny: the controller never declares itself done (it would
    # stop controlling the cell without a doneHook).
    engines.append(
        PeriTriaxController(goal=(-1.0, -1.0, -1.0), stressMask=7, dynCell=True, mass=float(n),
                            maxStrainRate=(10.0, 10.0, 10.0), maxUnbalanced=1e-12,
                            relStressTol=1e-12))
engines.append(NewtonIntegrator(damping=0.0))
O.engines = engines
O.dt = DT


def phi():
    return n * math.pi / 6.0 / O.cell.volume


def contacts():
    return sum(1 for i in O.interactions if i.isReal)


if not STRESS:
    # L(t) = L0 exp(-r t) reaches the side of Phi = PHI after WARM steps.
    r = math.log(L0 / (L0 * (0.45 / PHI) ** (1.0 / 3.0))) / (WARM * DT)
    O.cell.velGrad = Matrix3(-r, 0, 0, 0, -r, 0, 0, 0, -r)
O.run(WARM, True)
if not STRESS:
    O.cell.velGrad = Matrix3.Zero
print('after warm-up: phi %.4f, contacts %d' % (phi(), contacts()))
t0 = time.time()
O.run(NSTEP, True)
wall = time.time() - t0
print('n: %d' % n)
print('phi: %.4f' % phi())
print('contacts: %d' % contacts())
print('wall: %.3f s' % wall)
print('atom-steps/s: %.4g' % (n * NSTEP / wall))
