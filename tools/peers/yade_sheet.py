# Yade's side of the per-core comparison (issue 17 item 4; docs/benchmarks.md
# "CPU per core against the peers"): the bonded sheet of
# inputs/peer_sheet.toml, the same HCP lattice (icedem's HcpLattice: columns
# x rows x layers, boundary rows included), element size, stiffness and
# bond strengths, moving at 0.5 m/s towards a fixed 0.5 m cylinder, dt 1e-5 s.
# Cohesive-frictional spheres with moment transfer (Yade's parallel-bond
# analogue: CohFrictMat, Law2_ScGeom6D_CohFrictPhys_CohesionMoment); no water
# (Yade has none): the sheet is in free space, so a step does the pair work
# of icedem's step without its per-element water load.
#   yade -j1 -n -x tools/peers/yade_sheet.py NX NY NZ STEPS
# (tools/bench-cpu.sh --peers runs it with 65 45 2 and 205 134 2). Prints
# particle-steps/s over the timed steps, after 10 warm-up steps.
import math
import sys
import time

from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
                          Bo1_Facet_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom6D,
                          Ig2_Facet_Sphere_ScGeom6D, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator)
from yade import geom

nx, ny, nz, steps = (int(a) for a in sys.argv[1:5])
D = 0.0448                      # element diameter [m] (inputs/peer_sheet.toml)
r = D / 2.0
kn = 1.72e7                     # contact normal stiffness [N/m]
alpha = 0.1                     # ks / kn
dy, dz = D * math.sqrt(3.0) / 2.0, D * math.sqrt(2.0 / 3.0)
nb = 3                          # boundary rows, counted as elements as icedem does

# Yade's FrictPhys: kn = 2 E1 r1 E2 r2 / (E1 r1 + E2 r2) = E r for equal
# spheres; ks = poisson * kn.
mat = O.materials.append(CohFrictMat(young=kn / r, poisson=alpha, density=920.0,
                                     frictionAngle=math.atan(0.2), isCohesive=True,
                                     normalCohesion=0.5e6, shearCohesion=0.5e6,
                                     momentRotationLaw=True, alphaKr=2.0, alphaKtw=2.0))
spheres = []
for ix in range(nx):
    for iy in range(ny):
        for iz in range(nz):
            odd_row, b_layer = iy % 2 == 1, iz % 2 == 1
            x = (ix - nb) * D + (0.5 * D if odd_row else 0.0) + (0.5 * D if b_layer else 0.0)
            y = (iy - nb) * dy + (D * math.sqrt(3.0) / 6.0 if b_layer else 0.0)
            z = iz * dz
            spheres.append(utils.sphere((x, y, z), r, material=mat))
ids = O.bodies.append(spheres)
x_edge = max(O.bodies[i].state.pos[0] for i in ids) + r
y_mid = 0.5 * (ny - 2 * nb - 1) * dy
# The fixed cylinder, one element diameter ahead of the sheet's x+ edge.
cyl = geom.facetCylinder((x_edge + D + 0.25, y_mid, 0.5 * (nz - 1) * dz), radius=0.25,
                         height=1.0, segmentsNumber=24, wallMask=4, fixed=True)
O.bodies.append(cyl)
for i in ids:
    O.bodies[i].state.vel = (0.5, 0.0, 0.0)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.01), Bo1_Facet_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.01), Ig2_Facet_Sphere_ScGeom6D()],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)]),
    NewtonIntegrator(damping=0.0, gravity=(0.0, 0.0, 0.0)),
]
O.dt = 1.0e-5
O.run(1, True)  # bonds the touching neighbours (at D, within the 1.01 detection factor)
# Bonds form at the first step only; later contacts are frictional.
for e in O.engines:
    if isinstance(e, InsertionSortCollider):
        for b in e.boundDispatcher.functors:
            if isinstance(b, Bo1_Sphere_Aabb):
                b.aabbEnlargeFactor = -1
    if isinstance(e, InteractionLoop):
        e.geomDispatcher.functors[0].interactionDetectionFactor = -1
bonds = sum(1 for i in O.interactions if i.isReal and getattr(i.phys, 'cohesionBroken', True) is False)
O.run(10, True)
t0, c0 = time.time(), time.process_time()
O.run(steps, True)
wall, cpu = time.time() - t0, time.process_time() - c0
n = len(ids)
print('yade: %d elements, %d bonds, %d steps in %.3f s' % (n, bonds, steps, wall))
# The processor time of the process (all its threads; -j1: one works): on a
# shared machine less disturbed by the other jobs than the wall time.
print('processor time %.3f s: %.4g particle-steps per processor second' % (cpu, n * steps / cpu))
print('particle-steps/s: %.4g' % (n * steps / wall))
