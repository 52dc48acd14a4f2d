# ESyS-Particle's side of the per-core comparison (issue 17 item 4;
# docs/benchmarks.md "CPU per core against the peers"): the bonded sheet of
# inputs/peer_sheet.toml, the same HCP lattice (icedem's HcpLattice: columns
# x rows x layers, boundary rows included), element size, stiffnesses and
# bond strengths, moving at 0.5 m/s towards a fixed 0.5 m cylinder (a
# triangle mesh), dt 1e-5 s. Rotational spheres, brittle rotational bonds
# between lattice neighbours (RotBondPrms), rotational friction elsewhere;
# no water: the sheet is in free space.
#   mpirun -np 2 esysparticle tools/peers/esys_sheet.py NX NY NZ STEPS
# (one master, one worker: the worker does the work; tools/bench-cpu.sh
# --peers runs it with 65 45 2 and 205 134 2). Prints particle-steps/s over
# the timed steps, after 10 warm-up steps. Each step is one call from Python
# (sim.run() did not return here), so a master-worker round trip is in it.
import math
import sys
import time

from esys.lsm import (LsmMpi, RotSphere, RotBondPrms, RotFrictionPrms, NRotElasticTriMeshPrms)
from esys.lsm.geometry import TaggedIdConnection
from esys.lsm.util import Vec3, BoundingBox

nx, ny, nz, steps = (int(a) for a in sys.argv[1:5])
D = 0.0448                      # element diameter [m] (inputs/peer_sheet.toml)
r = D / 2.0
kn = 1.72e7                     # normal stiffness [N/m]
ks = 0.1 * kn
mass = 920.0 * 4.0 / 3.0 * math.pi * r ** 3
area = math.pi * r * r          # bond disc, Rb = r
inert = math.pi * r ** 4 / 4.0
dy, dz = D * math.sqrt(3.0) / 2.0, D * math.sqrt(2.0 / 3.0)
nb = 3

pts = []
for ix in range(nx):
    for iy in range(ny):
        for iz in range(nz):
            odd_row, b_layer = iy % 2 == 1, iz % 2 == 1
            x = (ix - nb) * D + (0.5 * D if odd_row else 0.0) + (0.5 * D if b_layer else 0.0)
            y = (iy - nb) * dy + (D * math.sqrt(3.0) / 6.0 if b_layer else 0.0)
            pts.append((x, y, iz * dz))
x_edge = max(p[0] for p in pts) + r
y_mid = 0.5 * (ny - 2 * nb - 1) * dy
cx, rc = x_edge + D + 0.25, 0.25

sim = LsmMpi(numWorkerProcesses=1, mpiDimList=[1, 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * r, verletDist=0.2 * r)
lo = Vec3(min(p[0] for p in pts) - 2 * D, min(p[1] for p in pts) - 2 * D, -2 * D)
hi = Vec3(cx + rc + 2 * D, max(p[1] for p in pts) + 2 * D, nz * dz + 2 * D)
sim.setSpatialDomain(BoundingBox(lo, hi))
sim.setTimeStepSize(1.0e-5)
particles = []
for i, (x, y, z) in enumerate(pts):
    p = RotSphere(id=i, posn=Vec3(x, y, z), radius=r, mass=mass)
    p.setLinearVelocity(Vec3(0.5, 0.0, 0.0))
    particles.append(p)
sim.createParticles(particles)

# Bonds between lattice neighbours (centres within 1.01 D): a cell search.
cells = {}
for i, (x, y, z) in enumerate(pts):
    cells.setdefault((int(x // D), int(y // D), int(z // D)), []).append(i)
conns = []
for i, (x, y, z) in enumerate(pts):
    c = (int(x // D), int(y // D), int(z // D))
    for ddx in (-1, 0, 1):
        for ddy in (-1, 0, 1):
            for ddz in (-1, 0, 1):
                for j in cells.get((c[0] + ddx, c[1] + ddy, c[2] + ddz), []):
                    if j <= i:
                        continue
                    q = pts[j]
                    if (q[0] - x) ** 2 + (q[1] - y) ** 2 + (q[2] - z) ** 2 < (1.01 * D) ** 2:
                        conns.append(TaggedIdConnection(i, j, 0))
sim.createConnections(conns)
# Spring constants (scaling off); breaking forces from the 0.5 MPa strengths
# on the disc (normal sigma_t A, shear c A, moments from the peak stresses).
sim.createInteractionGroup(RotBondPrms(
    name="bonds", normalK=kn, shearK=ks, torsionK=ks * 2 * inert / (r * r),
    bendingK=kn * inert / (r * r), normalBrkForce=0.5e6 * area, shearBrkForce=0.5e6 * area,
    torsionBrkForce=0.5e6 * 2 * inert / r, bendingBrkForce=0.5e6 * inert / r, tag=0,
    scaling=False))
sim.createInteractionGroup(RotFrictionPrms(
    name="friction", normalK=kn, dynamicMu=0.2, staticMu=0.2, shearK=ks, scaling=False))
sim.createExclusion("bonds", "friction")

# The fixed cylinder, one element diameter ahead of the sheet's x+ edge.
seg, z0, z1 = 24, -0.5, 0.5
nodes, faces = [], []
for k in range(seg):
    a = 2 * math.pi * k / seg
    nodes.append((2 * k, Vec3(cx + rc * math.cos(a), y_mid + rc * math.sin(a), z0), 0))
    nodes.append((2 * k + 1, Vec3(cx + rc * math.cos(a), y_mid + rc * math.sin(a), z1), 0))
for k in range(seg):
    a0, a1, b0, b1 = 2 * k, 2 * k + 1, 2 * ((k + 1) % seg), 2 * ((k + 1) % seg) + 1
    faces.append((2 * k, (a0, b0, a1), 0))
    faces.append((2 * k + 1, (a1, b0, b1), 0))
sim.createTriMesh(meshName="pile", nodeSequence=nodes, faceSequence=faces)
sim.createInteractionGroup(NRotElasticTriMeshPrms(name="pile_contact", meshName="pile", normalK=kn))

sim.setNumTimeSteps(10 + steps)
for _ in range(10):
    sim.runTimeStep()
t0 = time.time()
for _ in range(steps):
    sim.runTimeStep()
wall = time.time() - t0
sim.exit()
print("esys-particle: %d elements, %d bonds, %d steps in %.3f s" % (len(pts), len(conns), steps, wall))
print("particle-steps/s: %.4g" % (len(pts) * steps / wall))
