#!/usr/bin/env python
"""Independent Exudyn (ANCF) reference solutions for the flexible slider-crank and
four-bar test problems of ``flexmech_problems``.

This script deliberately does NOT import ``flexmech_problems``: it is meant to be an
independent check of the package's linear floating-frame beam model.  It only needs
``exudyn`` (tested with 1.13.6) and ``numpy``.

Rerun (last run: 8.4 min wall with the default 2 workers; ~16.8 min of CPU in total)::

    source /work/venv-exudyn/bin/activate        # any venv with exudyn + numpy
    python tests/data/make_exudyn_reference.py   # writes tests/data/exudyn_*.npz
    python tests/data/make_exudyn_reference.py --quick   # coarse smoke test, writes nothing

Options: ``--jobs N`` (parallel worker processes, default 2), ``--no-checks`` (only the
reference runs, skip the convergence / rigid-limit / eigenvalue checks),
``--out DIR`` (output folder, default: the folder of this script), ``--six-bar`` (only the
six-bar references: ``exudyn_SB*.npz`` on the 121-point grid and
``exudyn_six_bar_convergence.json``, the other files untouched; ``--n-el N`` changes its element
count; last run 8.7 min wall in one process).

Model
-----
Planar, SI units inside the script (design vectors are given in mm as in the tests).
No gravity, zero structural damping.  The crank turns at constant angular velocity
``omega = 26.18 rad/s``, ``theta2 = omega*t``, ``t in [0, 0.48] s`` (two revolutions).
The crank is rigid and massless: the crank pin (A for the slider-crank, B for the
four-bar) follows the prescribed path ``l2*(cos(omega t), sin(omega t))``.  This is
imposed with two ``ObjectConnectorCoordinate`` constraints (between a ground coordinate
and the x / y displacement coordinate of the first cable node) whose
``offsetUserFunction`` returns the prescribed displacement relative to the reference
position.  Every flexible link is a chain of ``ObjectANCFCable2D`` elements (geometrically
exact planar Bernoulli-Euler ANCF cable, nodes ``NodePoint2DSlope1`` = position + slope
vector) with section ``A = h*a``, ``I = a*h**3/12`` (``h`` = in-plane thickness),
``EA = E*A``, ``EI = E*I``, mass per length ``rho*A``.  Pin joints are position
constraints on the node coordinates only (slopes free), so they are ideal revolute joints.

Slider-crank, design ``[l2, l3, rho, E, h, a]`` (mm, mm, kg/m^3, Pa, mm, mm), slider
mass ``m_s = 0.245 kg``: rod = cable from the crank pin A to B.  The slider is a
separate ``NodePoint2D`` + ``ObjectMassPoint2D`` (mass ``m_s``) whose y coordinate is
constrained to 0 (x free) and whose x and y are constrained equal to those of the rod's
last node (pin B, slope free).

Four-bar, design ``[l1, l2, l3, l4]`` (mm), all links rho = 2660 kg/m^3, E = 71e9 Pa,
h = 1.5 mm, a = 24 mm: crank pivot O = (0, 0), follower pivot D = (l1, 0).  Coupler =
cable B -> C, follower = cable D -> C.  The follower's first node is pinned to ground
(x, y fixed), and the last nodes of coupler and follower are pinned together (two
coordinate constraints, x and y).  Open assembly: C = intersection of circle(B, l3) and
circle(D, l4) with y_C > 0 at t = 0 (C to the left of the directed line B -> D).

Initial state ("undeformed start"): at t = 0 every link is straight and unstrained
(reference configuration = initial configuration, zero initial displacements) and every
node carries the rigid-body velocity of the rigid mechanism at t = 0: linear velocity
field ``v(s) = v_start + theta_dot * s * n`` along the link and slope velocity
``theta_dot * n`` (n = unit normal of the link).  Slider-crank: ``theta3_dot =
-l2*omega/l3`` and the slider starts at rest.  Four-bar: ``theta3_dot``, ``theta4_dot``
from rigid velocity analysis (closed form, checked against a linear solve and finite
differences of the rigid position analysis at start-up).

Outputs, ``exudyn_<ID>.npz`` (``np.savez_compressed``, float64)
---------------------------------------------------------------
``t`` = linspace(0, 0.48, 121) and ``t_fine`` = linspace(0, 0.48, 4801) (0.1 ms).  Every
channel ``<name>`` (on ``t``) also exists as ``<name>_fine`` (on ``t_fine``).  The solver
records sensors every 0.1 ms (every 40 steps); ``t`` is every 40th fine sample.
P_start / P_end = positions of a link's end nodes, P_mid = node at arc length L/2
(even element count), e = (P_end - P_start)/|P_end - P_start|, n = (-e_y, e_x):
``deflection = (P_mid - (P_start + P_end)/2) . n`` and
``axial = (P_mid - (P_start + P_end)/2) . e`` (metres).
Slider-crank channels: slider_position, slider_velocity, slider_acceleration (x
components of the mass point's position / velocity / acceleration as returned by the
solver; the acceleration is the solver's acceleration coordinate, not a finite
difference), rod_midpoint (n, 2), rod_midpoint_deflection, rod_midpoint_axial
(start = A, end = B).
Four-bar channels: crank_midpoint (n, 2) (rigid, l2/2*(cos, sin)), coupler_midpoint,
follower_midpoint, joint_C (n, 2) (position of the coupler's end node),
coupler_midpoint_deflection / _axial (start = B, end = C),
follower_midpoint_deflection / _axial (start = D, end = C).
Metadata: design, design_id, mechanism, n_elements, dt, integrator, spectral_radius,
newton_relative_tolerance, newton_absolute_tolerance, omega, t_end, exudyn_version, and
(slider-crank) slider_mass, (four-bar) rho, E, h, a.

Solver
------
Exudyn implicit generalized-alpha (index-3 constraints, Newton with modified-Newton
Jacobian reuse), spectral radius rho_inf = 0.95, fixed step dt = 2.5e-6 s (192000 steps),
32 elements per link, Newton relative tolerance 1e-8 and absolute tolerance
``4e-13*EA*max(1, n_el/32)`` (the residual's round-off floor scales with EA; for SC1 this
is 1e-6 N), initial accelerations computed from the equations of motion.  The small step
is needed because the undamped 846 Hz slider/rod axial mode is excited by the
undeformed start and persists for the whole 0.48 s; the integrator's period error then
accumulates into a phase error of that mode (second order in dt).

Checks (``--no-checks`` skips them; results go to ``exudyn_reference_convergence.json``)
--------------------------------------------------------------------------------------
* element convergence: 16 vs 32 elements per link (same dt);
* time-step convergence: dt vs dt/2 (32 elements);
* rigid limit: E x 1e6 (8 elements, dt = 1e-5 s, rho_inf = 0.8: with rho_inf = 0.95 the
  slider acceleration of the ultra-stiff model carries ~1e-3 nRMS of undamped
  high-frequency noise), compared with closed-form rigid kinematics (t = 0 excluded:
  the undeformed start has no rod force, so the slider acceleration jumps from 0);
* eigenfrequencies of the SC1 rod: pinned-pinned (first bending mode vs
  pi^2/L^2*sqrt(EI/(rho*A))) and of the slider-crank at theta2 = 0 (crank pin fixed).
Caveat: SC4 buckles (it is the buckling check).  Its rod's Euler load pi^2*EI/L^2 =
5.3 N is below the slider's compressive inertia force near theta2 = pi (rigid estimate
m_s*l2*omega^2*(1 - l2/l3) = 9.9 N; SC1: 7.2 N against 38.6 N), the rod folds (midpoint
deflection down to -0.184 m) and the slider even passes x < 0 (down to -0.107 m).  The
SC4 file is the geometrically exact answer to the problem as posed, not a
small-deformation reference.  SC2 is the slender case that does not buckle: rigid
estimate 6.0 N against an Euler load of 11.5 N (52 %); its midpoint deflection stays
within -3.97 ... 3.13 mm.
Normalised RMS difference of r against r_ref on the 121-point grid:
``sqrt(mean(((r - r_ref)/(max(r_ref) - min(r_ref)))**2))``; for 2-D paths the larger of
the two coordinates.
"""

import argparse
import json
import os
import sys
import time

import numpy as np
import exudyn as exu
from exudyn.itemInterface import (NodePointGround, NodePoint2D, NodePoint2DSlope1,
                                  ObjectANCFCable2D, ObjectMassPoint2D,
                                  ObjectConnectorCoordinate, MarkerNodeCoordinate,
                                  SensorNode)

# ---------------------------------------------------------------------------------
# problem definition
# ---------------------------------------------------------------------------------
OMEGA = 26.18          # rad/s
T_END = 0.48           # s
N_COARSE = 121
N_FINE = 4801
SENSOR_PERIOD = 1e-4   # s  (= t_fine spacing)
SLIDER_MASS = 0.245    # kg
FB_MATERIAL = dict(rho=2660.0, E=71e9, h=1.5e-3, a=24e-3)   # four-bar links (SI)

SLIDER_CRANK_DESIGNS = {
    "SC1": [50, 350, 2660, 71e9, 1.5, 24],   # paper's Table I design
    "SC2": [40, 400, 2900, 65e9, 1.2, 20],   # slender: compression up to ~55 % of its Euler load
    "SC4": [70, 450, 2900, 65e9, 1.0, 20],   # buckles (compression ~2x its Euler load): a check
                                             # that the package masks it, not a reference
    "SC3": [30, 250, 2200, 75e9, 2.0, 30],   # stiff
}
FOUR_BAR_DESIGNS = {
    "FB1": [285, 100, 250, 250],             # Table I
    "FB2": [260, 80, 280, 220],
}

# six-bar [l1, l2, l3, l4, l5, l6, x6, y6] (mm): the four-bar plus link5 C-E and link6 F-E, E on
# the left of C->F; every link with FB_MATERIAL. Written by --six-bar (coarse grid only).
SIX_BAR_DESIGNS = {
    "SB1": [285, 100, 250, 250, 220, 240, 100, 400],   # the example design (F above, left)
    "SB2": [260, 80, 280, 220, 250, 200, 350, 300],    # F to the right of the four-bar
}

# reference solver settings
REF = dict(n_el=32, dt=2.5e-6, rho_inf=0.95)
REL_TOL = 1e-8


def abs_tol(EA, n_el):
    """Newton absolute tolerance: just above the residual's round-off floor."""
    return 4e-13 * EA * max(1.0, n_el / 32.0)


def rot90(v):
    v = np.asarray(v, dtype=float)
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


# ---------------------------------------------------------------------------------
# closed-form rigid kinematics (independent of Exudyn)
# ---------------------------------------------------------------------------------
def rigid_slider_crank(l2, l3, t, omega=OMEGA):
    """Slider x, v, a and rod midpoint for the rigid slider-crank (theta2 = omega t)."""
    th = omega * t
    s, c = np.sin(th), np.cos(th)
    S = np.sqrt(l3**2 - l2**2 * s**2)
    x = l2 * c + S
    dx = -l2 * s - l2**2 * s * c / S
    ddx = -l2 * c - l2**2 * (c**2 - s**2) / S - l2**4 * s**2 * c**2 / S**3
    A = l2 * np.stack([c, s], axis=-1)
    B = np.stack([x, np.zeros_like(x)], axis=-1)
    return dict(x=x, v=omega * dx, a=omega**2 * ddx, A=A, B=B, mid=(A + B) / 2)


def rigid_four_bar_positions(l1, l2, l3, l4, th2):
    """Rigid four-bar: B, C (open branch: C left of directed line B->D), D."""
    th2 = np.asarray(th2, dtype=float)
    B = l2 * np.stack([np.cos(th2), np.sin(th2)], axis=-1)
    D = np.array([l1, 0.0])
    dBD = D - B
    d = np.linalg.norm(dBD, axis=-1)
    u = dBD / d[..., None]
    xa = (d**2 + l3**2 - l4**2) / (2 * d)       # distance from B along B->D
    ya = np.sqrt(l3**2 - xa**2)                 # distance to the left of B->D
    C = B + xa[..., None] * u + ya[..., None] * rot90(u)
    return B, C, np.broadcast_to(D, B.shape)


def rigid_four_bar_velocity(l1, l2, l3, l4, th2, omega=OMEGA):
    """theta3_dot, theta4_dot from closed-form velocity analysis (crank at th2)."""
    B, C, D = rigid_four_bar_positions(l1, l2, l3, l4, th2)
    th3 = np.arctan2(C[1] - B[1], C[0] - B[0])
    th4 = np.arctan2(C[1] - D[1], C[0] - D[0])
    w3 = omega * l2 * np.sin(th4 - th2) / (l3 * np.sin(th3 - th4))
    w4 = omega * l2 * np.sin(th3 - th2) / (l4 * np.sin(th3 - th4))
    return w3, w4, th3, th4, B, C


def check_four_bar_velocity(l1, l2, l3, l4, omega=OMEGA):
    """Closed form vs linear solve vs central finite differences (at t = 0)."""
    w3, w4, th3, th4, B, C = rigid_four_bar_velocity(l1, l2, l3, l4, 0.0, omega)
    vB = l2 * omega * np.array([0.0, 1.0])
    # v_B + w3 k x (C-B) = w4 k x (C-D)
    M = np.column_stack([rot90(C - B), -rot90(C - np.array([l1, 0.0]))])
    w3s, w4s = np.linalg.solve(M, -vB)
    h = 1e-6
    ang = []
    for dth in (+h, -h):
        Bp, Cp, Dp = rigid_four_bar_positions(l1, l2, l3, l4, dth)
        ang.append((np.arctan2(*(Cp - Bp)[::-1]), np.arctan2(*(Cp - Dp)[::-1])))
    w3fd = (ang[0][0] - ang[1][0]) / (2 * h) * omega
    w4fd = (ang[0][1] - ang[1][1]) / (2 * h) * omega
    err = max(abs(w3 - w3s), abs(w4 - w4s), abs(w3 - w3fd), abs(w4 - w4fd))
    assert err < 1e-6 * max(abs(w3), abs(w4), 1.0), (w3, w3s, w3fd, w4, w4s, w4fd)
    return dict(theta3_dot=float(w3), theta4_dot=float(w4),
                theta3_dot_linsolve=float(w3s), theta4_dot_linsolve=float(w4s),
                theta3_dot_fd=float(w3fd), theta4_dot_fd=float(w4fd),
                max_abs_difference=float(err))


# ---------------------------------------------------------------------------------
# Exudyn model building blocks
# ---------------------------------------------------------------------------------
def add_cable(mbs, P0, P1, v0, thdot, n_el, rhoA, EA, EI):
    """Straight cable from P0 to P1 with rigid-body velocity field v0 + thdot*s*n."""
    P0 = np.asarray(P0, float)
    P1 = np.asarray(P1, float)
    L = np.linalg.norm(P1 - P0)
    e = (P1 - P0) / L
    n = rot90(e)
    nodes = []
    for i in range(n_el + 1):
        s = L * i / n_el
        # last node exactly at P1 (so that pinned end nodes have identical references)
        p = P1 if i == n_el else P0 + s * e
        v = np.asarray(v0, float) + thdot * s * n
        vs = thdot * n
        nodes.append(mbs.AddNode(NodePoint2DSlope1(
            referenceCoordinates=[p[0], p[1], e[0], e[1]],
            initialCoordinates=[0.0, 0.0, 0.0, 0.0],
            initialVelocities=[v[0], v[1], vs[0], vs[1]])))
    for i in range(n_el):
        mbs.AddObject(ObjectANCFCable2D(nodeNumbers=[nodes[i], nodes[i + 1]],
                                        length=L / n_el, massPerLength=rhoA,
                                        bendingStiffness=EI, axialStiffness=EA))
    return nodes, L


def coordinate_marker(mbs, node, coord):
    return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=coord))


def constrain_equal(mbs, node1, node2, coords=(0, 1)):
    """Pin: equal displacement coordinates (references must coincide)."""
    for c in coords:
        mbs.AddObject(ObjectConnectorCoordinate(
            markerNumbers=[coordinate_marker(mbs, node1, c), coordinate_marker(mbs, node2, c)]))


def prescribe_crank_pin(mbs, m_ground, node, l2, omega=OMEGA):
    """Node displacement = l2*(cos wt, sin wt) - (l2, 0): coordinate constraints with
    time dependent offset (constraint: q_node - q_ground - offset(t) = 0)."""
    def ufx(mbs_, t, itemNumber, lOffset):
        return l2 * np.cos(omega * t) - l2

    def ufy(mbs_, t, itemNumber, lOffset):
        return l2 * np.sin(omega * t)

    for c, uf in ((0, ufx), (1, ufy)):
        mbs.AddObject(ObjectConnectorCoordinate(
            markerNumbers=[m_ground, coordinate_marker(mbs, node, c)],
            offsetUserFunction=uf))


def node_sensor(mbs, node, ovt):
    return mbs.AddSensor(SensorNode(nodeNumber=node, outputVariableType=ovt,
                                    storeInternal=True, writeToFile=False))


def simulation_settings(dt, rho_inf, atol, t_end=T_END):
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.numberOfSteps = int(round(t_end / dt))
    ti.endTime = t_end
    ti.verboseMode = 0
    ti.adaptiveStep = False
    ti.newton.relativeTolerance = REL_TOL
    ti.newton.absoluteTolerance = atol
    ti.generalizedAlpha.spectralRadius = rho_inf
    ti.generalizedAlpha.useNewmark = False
    ti.generalizedAlpha.useIndex2Constraints = False
    ti.generalizedAlpha.computeInitialAccelerations = True
    s.solution.file.write = False
    s.solution.sensors.writePeriod = SENSOR_PERIOD
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.show.computationTime = False
    s.show.statistics = False
    return s


def solve(mbs, dt, rho_inf, atol, t_end=T_END):
    mbs.Assemble()
    ok = mbs.SolveDynamic(simulation_settings(dt, rho_inf, atol, t_end),
                          solverType=exu.DynamicSolverType.GeneralizedAlpha)
    if ok is False:
        raise RuntimeError("Exudyn dynamic solver failed")


def stored(mbs, sensor, n_expected, comps):
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    t = data[:, 0]
    t_fine = np.linspace(0.0, T_END, n_expected)
    if len(t) != n_expected or np.max(np.abs(t - t_fine)) > 1e-9:
        raise RuntimeError(f"unexpected sensor time grid: {len(t)} samples")
    return data[:, 1:][:, comps]


def link_measures(P_start, P_mid, P_end):
    e = P_end - P_start
    e = e / np.linalg.norm(e, axis=1)[:, None]
    n = rot90(e)
    d = P_mid - 0.5 * (P_start + P_end)
    return np.sum(d * n, axis=1), np.sum(d * e, axis=1)


# ---------------------------------------------------------------------------------
# mechanisms
# ---------------------------------------------------------------------------------
def build_slider_crank(design, n_el, E_factor=1.0):
    l2, l3 = design[0] * 1e-3, design[1] * 1e-3
    rho, E = design[2], design[3] * E_factor
    h, a = design[4] * 1e-3, design[5] * 1e-3
    A, I = h * a, a * h**3 / 12
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ng = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
    mg = coordinate_marker(mbs, ng, 0)
    w3 = -l2 * OMEGA / l3
    rod, _ = add_cable(mbs, [l2, 0.0], [l2 + l3, 0.0], [0.0, l2 * OMEGA], w3, n_el,
                       rho * A, E * A, E * I)
    prescribe_crank_pin(mbs, mg, rod[0], l2)
    ns = mbs.AddNode(NodePoint2D(referenceCoordinates=[l2 + l3, 0.0],
                                 initialCoordinates=[0.0, 0.0],
                                 initialVelocities=[0.0, 0.0]))
    mbs.AddObject(ObjectMassPoint2D(nodeNumber=ns, mass=SLIDER_MASS))
    mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mg, coordinate_marker(mbs, ns, 1)]))
    constrain_equal(mbs, rod[-1], ns)
    return SC, mbs, rod, ns, E * A


def run_slider_crank(design, n_el, dt, rho_inf, E_factor=1.0):
    SC, mbs, rod, ns, EA = build_slider_crank(design, n_el, E_factor)
    OVT = exu.OutputVariableType
    sen = dict(x=node_sensor(mbs, ns, OVT.Position), v=node_sensor(mbs, ns, OVT.Velocity),
               a=node_sensor(mbs, ns, OVT.Acceleration),
               A=node_sensor(mbs, rod[0], OVT.Position),
               M=node_sensor(mbs, rod[n_el // 2], OVT.Position),
               B=node_sensor(mbs, rod[-1], OVT.Position))
    atol = abs_tol(EA, n_el)
    t0 = time.time()
    solve(mbs, dt, rho_inf, atol)
    cpu = time.time() - t0
    g = {k: stored(mbs, s, N_FINE, [0] if k in "xva" else [0, 1]) for k, s in sen.items()}
    defl, ax = link_measures(g["A"], g["M"], g["B"])
    ch = dict(slider_position=g["x"][:, 0], slider_velocity=g["v"][:, 0],
              slider_acceleration=g["a"][:, 0], rod_midpoint=g["M"],
              rod_midpoint_deflection=defl, rod_midpoint_axial=ax)
    info = dict(cpu_s=cpu, newton_absolute_tolerance=atol,
                max_pin_B_mismatch=float(np.max(np.abs(g["B"] - np.c_[g["x"][:, 0], 0 * g["x"][:, 0]]))))
    return ch, info


def build_four_bar(design, n_el, E_factor=1.0):
    l1, l2, l3, l4 = [x * 1e-3 for x in design]
    m = FB_MATERIAL
    E = m["E"] * E_factor
    A, I = m["h"] * m["a"], m["a"] * m["h"]**3 / 12
    w3, w4, th3, th4, B, C = rigid_four_bar_velocity(l1, l2, l3, l4, 0.0)
    D = np.array([l1, 0.0])
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ng = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
    mg = coordinate_marker(mbs, ng, 0)
    vB = np.array([0.0, l2 * OMEGA])
    cpl, _ = add_cable(mbs, B, C, vB, w3, n_el, m["rho"] * A, E * A, E * I)
    fol, _ = add_cable(mbs, D, C, [0.0, 0.0], w4, n_el, m["rho"] * A, E * A, E * I)
    prescribe_crank_pin(mbs, mg, cpl[0], l2)
    for c in (0, 1):   # pin D to ground
        mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mg, coordinate_marker(mbs, fol[0], c)]))
    constrain_equal(mbs, cpl[-1], fol[-1])   # pin C
    return SC, mbs, cpl, fol, E * A


def run_four_bar(design, n_el, dt, rho_inf, E_factor=1.0):
    SC, mbs, cpl, fol, EA = build_four_bar(design, n_el, E_factor)
    OVT = exu.OutputVariableType
    pos = lambda nd: node_sensor(mbs, nd, OVT.Position)
    sen = dict(B=pos(cpl[0]), CM=pos(cpl[n_el // 2]), C=pos(cpl[-1]),
               D=pos(fol[0]), FM=pos(fol[n_el // 2]), C2=pos(fol[-1]))
    atol = abs_tol(EA, n_el)
    t0 = time.time()
    solve(mbs, dt, rho_inf, atol)
    cpu = time.time() - t0
    g = {k: stored(mbs, s, N_FINE, [0, 1]) for k, s in sen.items()}
    l2 = design[1] * 1e-3
    th = OMEGA * np.linspace(0.0, T_END, N_FINE)
    cd, ca = link_measures(g["B"], g["CM"], g["C"])
    fd, fa = link_measures(g["D"], g["FM"], g["C2"])
    ch = dict(crank_midpoint=0.5 * l2 * np.c_[np.cos(th), np.sin(th)],
              coupler_midpoint=g["CM"], follower_midpoint=g["FM"],
              coupler_midpoint_deflection=cd, follower_midpoint_deflection=fd,
              coupler_midpoint_axial=ca, follower_midpoint_axial=fa, joint_C=g["C"])
    info = dict(cpu_s=cpu, newton_absolute_tolerance=atol,
                max_pin_C_mismatch=float(np.max(np.abs(g["C"] - g["C2"]))),
                max_pin_D_error=float(np.max(np.abs(g["D"] - np.array([design[0] * 1e-3, 0.0])))))
    return ch, info


def rigid_six_bar_positions(design, th2):
    """Rigid six-bar: B, C as the four-bar, E (left of the directed line C->F), F."""
    l1, l2, l3, l4, l5, l6, x6, y6 = [x * 1e-3 for x in design]
    B, C, D = rigid_four_bar_positions(l1, l2, l3, l4, th2)
    F = np.array([x6, y6])
    dCF = F - C
    d = np.linalg.norm(dCF, axis=-1)
    u = dCF / d[..., None]
    xa = (d**2 + l5**2 - l6**2) / (2 * d)
    ya = np.sqrt(l5**2 - xa**2)
    E = C + xa[..., None] * u + ya[..., None] * rot90(u)
    return B, C, D, E, np.broadcast_to(F, B.shape)


def rigid_six_bar_velocity(design, omega=OMEGA):
    """Angular velocities at t = 0 of coupler, follower, link5 and link6 (linear solves of the
    two velocity loops), checked against central finite differences of the positions."""
    l1, l2, l3, l4 = [x * 1e-3 for x in design[:4]]
    B, C, D, E, F = rigid_six_bar_positions(design, 0.0)
    vB = l2 * omega * np.array([0.0, 1.0])
    w3, w4 = np.linalg.solve(np.column_stack([rot90(C - B), -rot90(C - D)]), -vB)
    vC = w4 * rot90(C - D)
    w5, w6 = np.linalg.solve(np.column_stack([rot90(E - C), -rot90(E - F)]), -vC)
    h = 1e-6
    ang = []
    for dth in (+h, -h):
        Bp, Cp, Dp, Ep, Fp = rigid_six_bar_positions(design, dth)
        ang.append([np.arctan2(*(q - p)[::-1]) for p, q in ((Bp, Cp), (Dp, Cp), (Cp, Ep), (Fp, Ep))])
    fd = [(a - b) / (2 * h) * omega for a, b in zip(*ang)]
    err = max(abs(w - f) for w, f in zip((w3, w4, w5, w6), fd))
    assert err < 1e-6 * max(abs(w3), abs(w4), abs(w5), abs(w6), 1.0), (w3, w4, w5, w6, fd)
    return (w3, w4, w5, w6), (B, C, D, E, F), float(err)


def build_six_bar(design, n_el, E_factor=1.0):
    m = FB_MATERIAL
    E = m["E"] * E_factor
    A, I = m["h"] * m["a"], m["a"] * m["h"]**3 / 12
    (w3, w4, w5, w6), (B, C, D, Ej, F), _ = rigid_six_bar_velocity(design)
    l2 = design[1] * 1e-3
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ng = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
    mg = coordinate_marker(mbs, ng, 0)
    vB = np.array([0.0, l2 * OMEGA])
    vC = w4 * rot90(C - D)
    args = (n_el, m["rho"] * A, E * A, E * I)
    cpl, _ = add_cable(mbs, B, C, vB, w3, *args)
    fol, _ = add_cable(mbs, D, C, [0.0, 0.0], w4, *args)
    l5, _ = add_cable(mbs, C, Ej, vC, w5, *args)
    l6, _ = add_cable(mbs, F, Ej, [0.0, 0.0], w6, *args)
    prescribe_crank_pin(mbs, mg, cpl[0], l2)
    for nd in (fol[0], l6[0]):   # pins D and F to ground
        for c in (0, 1):
            mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mg, coordinate_marker(mbs, nd, c)]))
    constrain_equal(mbs, cpl[-1], fol[-1])   # pin C: coupler, follower ...
    constrain_equal(mbs, cpl[-1], l5[0])     # ... and link5 (a compound joint)
    constrain_equal(mbs, l5[-1], l6[-1])     # pin E
    return SC, mbs, (cpl, fol, l5, l6), E * A


def run_six_bar(design, n_el, dt, rho_inf, E_factor=1.0):
    SC, mbs, (cpl, fol, l5, l6), EA = build_six_bar(design, n_el, E_factor)
    OVT = exu.OutputVariableType
    pos = lambda nd: node_sensor(mbs, nd, OVT.Position)
    names = dict(coupler=cpl, follower=fol, link5=l5, link6=l6)
    sen = {}
    for k, nodes in names.items():
        sen[k + "_s"], sen[k + "_m"], sen[k + "_e"] = pos(nodes[0]), pos(nodes[n_el // 2]), pos(nodes[-1])
    atol = abs_tol(EA, n_el)
    t0 = time.time()
    solve(mbs, dt, rho_inf, atol)
    cpu = time.time() - t0
    g = {k: stored(mbs, s_, N_FINE, [0, 1]) for k, s_ in sen.items()}
    l2 = design[1] * 1e-3
    th = OMEGA * np.linspace(0.0, T_END, N_FINE)
    ch = dict(crank_midpoint=0.5 * l2 * np.c_[np.cos(th), np.sin(th)], joint_C=g["coupler_e"],
              joint_E=g["link5_e"])
    for k in names:
        dfl, ax = link_measures(g[k + "_s"], g[k + "_m"], g[k + "_e"])
        ch[k + "_midpoint"] = g[k + "_m"]
        ch[k + "_midpoint_deflection"] = dfl
        ch[k + "_midpoint_axial"] = ax
    info = dict(cpu_s=cpu, newton_absolute_tolerance=atol,
                max_pin_C_mismatch=float(max(np.max(np.abs(g["coupler_e"] - g["follower_e"])),
                                             np.max(np.abs(g["coupler_e"] - g["link5_s"])))),
                max_pin_E_mismatch=float(np.max(np.abs(g["link5_e"] - g["link6_e"]))),
                max_pin_F_error=float(np.max(np.abs(g["link6_s"] - np.array(design[6:8]) * 1e-3))))
    return ch, info


def six_bar_main(opt):
    """--six-bar: the six-bar references (exudyn_SB*.npz, coarse grid) and their check file."""
    ref = dict(REF) if not opt.quick else dict(n_el=8, dt=2e-5, rho_inf=0.95)
    if opt.n_el:
        ref["n_el"] = opt.n_el
    t_start = time.time()
    stride = (N_FINE - 1) // (N_COARSE - 1)
    report = dict(settings=dict(ref, integrator="generalized-alpha (Exudyn, index 3)",
                                newton_relative_tolerance=REL_TOL,
                                newton_absolute_tolerance="4e-13*EA*max(1,n_el/32)",
                                material=FB_MATERIAL, exudyn_version=exu.__version__), designs={})
    for did, design in SIX_BAR_DESIGNS.items():
        ch, info = run_six_bar(design, ref["n_el"], ref["dt"], ref["rho_inf"])
        print(f"done {did} ({ref['n_el']} elements): {info['cpu_s']:.1f} s", flush=True)
        _, _, err = rigid_six_bar_velocity(design)
        rep = dict(cpu_s=info["cpu_s"], constraint_checks={k: v for k, v in info.items() if k.startswith("max_")},
                   rigid_velocity_t0_fd_difference=err,
                   peaks_abs_max={k: float(np.max(np.abs(v))) for k, v in ch.items()})
        if not opt.no_checks:
            half, ih = run_six_bar(design, ref["n_el"] // 2, ref["dt"], ref["rho_inf"])
            print(f"done {did} ({ref['n_el'] // 2} elements): {ih['cpu_s']:.1f} s", flush=True)
            rep["nrms_elements_%d_vs_%d" % (ref["n_el"] // 2, ref["n_el"])] = compare(half, ch)
            rep["cpu_s_checks"] = dict(elements=ih["cpu_s"])
        report["designs"][did] = rep
        if opt.quick:
            continue
        data = dict(t=np.linspace(0.0, T_END, N_COARSE), design=np.asarray(design, float), design_id=did,
                    mechanism="six_bar", n_elements=ref["n_el"], dt=ref["dt"],
                    integrator="exudyn generalized-alpha, index-3 constraints", spectral_radius=ref["rho_inf"],
                    newton_relative_tolerance=REL_TOL, newton_absolute_tolerance=info["newton_absolute_tolerance"],
                    omega=OMEGA, t_end=T_END, exudyn_version=exu.__version__, **FB_MATERIAL)
        for k, v in ch.items():
            data[k] = v[::stride]
        np.savez_compressed(os.path.join(opt.out, f"exudyn_{did}.npz"), **data)
    report["wall_time_s"] = time.time() - t_start
    txt = json.dumps(report, indent=1)
    if not opt.quick:
        with open(os.path.join(opt.out, "exudyn_six_bar_convergence.json"), "w") as fh:
            fh.write(txt + "\n")
    print(txt)
    return 0


# ---------------------------------------------------------------------------------
# comparison helpers
# ---------------------------------------------------------------------------------
def nrms(r, r_ref, stride=(N_FINE - 1) // (N_COARSE - 1)):
    """normalised RMS difference on the 121-point grid (2-D: larger coordinate)."""
    r = np.asarray(r)[::stride]
    r_ref = np.asarray(r_ref)[::stride]
    if r.ndim == 1:
        r, r_ref = r[:, None], r_ref[:, None]
    vals = [np.sqrt(np.mean(((r[:, j] - r_ref[:, j]) / (r_ref[:, j].max() - r_ref[:, j].min()))**2))
            for j in range(r.shape[1])]
    return float(max(vals))


def compare(ch, ch_ref):
    return {k: nrms(ch[k], ch_ref[k]) for k in ch_ref if k != "crank_midpoint"}


def run_case(args):
    """worker: (mechanism, design_id, n_el, dt, rho_inf, E_factor)"""
    mech, did, n_el, dt, rho_inf, Ef = args
    if mech == "slider_crank":
        ch, info = run_slider_crank(SLIDER_CRANK_DESIGNS[did], n_el, dt, rho_inf, Ef)
    else:
        ch, info = run_four_bar(FOUR_BAR_DESIGNS[did], n_el, dt, rho_inf, Ef)
    return args, ch, info


def rigid_limit_errors(mech, did, ch):
    t = np.linspace(0.0, T_END, N_FINE)
    out = {}
    if mech == "slider_crank":
        d = SLIDER_CRANK_DESIGNS[did]
        rg = rigid_slider_crank(d[0] * 1e-3, d[1] * 1e-3, t)
        pairs = dict(slider_position=rg["x"], slider_velocity=rg["v"],
                     slider_acceleration=rg["a"], rod_midpoint=rg["mid"])
        defl = ["rod_midpoint_deflection"]
    else:
        l1, l2, l3, l4 = [x * 1e-3 for x in FOUR_BAR_DESIGNS[did]]
        B, C, D = rigid_four_bar_positions(l1, l2, l3, l4, OMEGA * t)
        pairs = dict(coupler_midpoint=(B + C) / 2, follower_midpoint=(D + C) / 2, joint_C=C)
        defl = ["coupler_midpoint_deflection", "follower_midpoint_deflection"]
    stride = (N_FINE - 1) // (N_COARSE - 1)
    for k, r in pairs.items():
        x = ch[k]
        rng = np.ptp(r, axis=0)
        err = np.abs(x - r) / rng
        if err.ndim > 1:
            err = err.max(axis=1)
        # t = 0 is excluded: the undeformed start has no rod force at t = 0, so the
        # slider's initial acceleration is 0, not the rigid value (a physical jump).
        out[k] = dict(max_rel_err_excl_t0=float(np.max(err[1:])),
                      max_rel_err_after_10ms=float(np.max(err[t >= 0.01])),
                      nrms_excl_t0=nrms(x[stride:], r[stride:]))
        if k == "slider_acceleration":
            out[k]["value_at_t0"] = float(x[0])
            out[k]["rigid_value_at_t0"] = float(r[0])
    for k in defl:
        out[k + "_max_abs_m"] = float(np.max(np.abs(ch[k])))
    return out


def constrained_frequencies(mbs):
    """Undamped eigenfrequencies (Hz) of the linearised, constrained system at the
    initial state (numpy-only version of exudyn.solver.ComputeODE2Eigenvalues, which
    needs scipy): M, K and the constraint Jacobian from Exudyn's static solver,
    projection onto the null space of the constraint Jacobian, Cholesky reduction."""
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.solution.sensors.active = False
    solver = exu.MainSolverStatic()
    exu.SetWriteToConsole(False)   # silence the static solver's (irrelevant) status lines
    solver.InitializeSolver(mbs, s)
    n2, n1 = solver.GetODE2size(), solver.GetODE1size()
    solver.ComputeMassMatrix(mbs)
    M = np.array(solver.GetSystemMassMatrix())
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=-1, scalarFactor_ODE2_t=0, scalarFactor_ODE1=0)
    solver.ComputeJacobianAE(mbs, scalarFactor_ODE2=1., scalarFactor_ODE2_t=0., scalarFactor_ODE1=0.,
                             velocityLevel=False)
    jac = np.array(solver.GetSystemJacobian())
    solver.FinalizeSolver(mbs, s)
    exu.SetWriteToConsole(True)
    K = jac[:n2, :n2]
    C = jac[:n2, n2 + n1:]
    U, D, _ = np.linalg.svd(C)
    N = U[:, (np.abs(D) > 1e-12).sum():]
    Mn, Kn = N.T @ M @ N, N.T @ K @ N
    Kn = 0.5 * (Kn + Kn.T)
    L = np.linalg.cholesky(0.5 * (Mn + Mn.T))
    Li = np.linalg.inv(L)
    lam = np.linalg.eigvalsh(Li @ Kn @ Li.T)
    return np.sort(np.sqrt(np.abs(lam)) / (2 * np.pi))


def eigen_checks():
    """SC1 rod: pinned-pinned bending frequency; slider-crank at theta2 = 0."""
    d = SLIDER_CRANK_DESIGNS["SC1"]
    l2, l3, rho, E, h, a = d[0] * 1e-3, d[1] * 1e-3, d[2], d[3], d[4] * 1e-3, d[5] * 1e-3
    A, I = h * a, a * h**3 / 12
    res = {}
    # pinned-pinned rod (both end positions fixed, slopes free), 32 elements
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ng = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
    mg = coordinate_marker(mbs, ng, 0)
    rod, L = add_cable(mbs, [0, 0], [l3, 0], [0, 0], 0.0, 32, rho * A, E * A, E * I)
    for nd in (rod[0], rod[-1]):
        for c in (0, 1):
            mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mg, coordinate_marker(mbs, nd, c)]))
    mbs.Assemble()
    f = constrained_frequencies(mbs)
    f_an = np.pi**2 / L**2 * np.sqrt(E * I / (rho * A)) / (2 * np.pi)
    res["pinned_pinned_rod_SC1"] = dict(f1_exudyn_Hz=float(f[0]), f1_analytic_Hz=float(f_an),
                                        rel_diff=float(f[0] / f_an - 1),
                                        f2_exudyn_Hz=float(f[1]), f2_analytic_Hz=float(4 * f_an))
    # slider-crank at theta2 = 0 with the crank pin fixed (the prescribed offset is 0 at t=0)
    SC2, mbs2, rod2, ns, _ = build_slider_crank(d, 32)
    mbs2.Assemble()
    f2 = constrained_frequencies(mbs2)
    k_ax = E * A / l3
    res["slider_crank_SC1_theta0_pin_A_fixed"] = dict(
        frequencies_below_1500Hz=[float(x) for x in f2[f2 < 1500.0]],
        slider_on_massless_rod_spring_estimate_Hz=float(np.sqrt(k_ax / SLIDER_MASS) / (2 * np.pi)),
        slider_plus_third_rod_mass_estimate_Hz=float(
            np.sqrt(k_ax / (SLIDER_MASS + rho * A * l3 / 3)) / (2 * np.pi)))
    return res


# ---------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-checks", action="store_true")
    ap.add_argument("--quick", action="store_true", help="coarse smoke test; writes nothing")
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--six-bar", action="store_true",
                    help="only the six-bar references (exudyn_SB*.npz, exudyn_six_bar_convergence.json)")
    ap.add_argument("--n-el", type=int, default=0, help="--six-bar: elements per link (default 32)")
    opt = ap.parse_args()
    if opt.six_bar:
        return six_bar_main(opt)

    ref = dict(REF)
    if opt.quick:
        ref = dict(n_el=8, dt=2e-5, rho_inf=0.95)
    designs = [("slider_crank", k) for k in SLIDER_CRANK_DESIGNS] + \
              [("four_bar", k) for k in FOUR_BAR_DESIGNS]
    RIGID = dict(n_el=8, dt=1e-5, rho_inf=0.8, E_factor=1e6)

    cases = []
    for mech, did in designs:
        cases.append((mech, did, ref["n_el"], ref["dt"], ref["rho_inf"], 1.0))
        if not opt.no_checks:
            cases.append((mech, did, ref["n_el"] // 2, ref["dt"], ref["rho_inf"], 1.0))
            cases.append((mech, did, ref["n_el"], ref["dt"] / 2, ref["rho_inf"], 1.0))
            cases.append((mech, did, RIGID["n_el"], RIGID["dt"], RIGID["rho_inf"], RIGID["E_factor"]))
    # longest first for load balance
    cases.sort(key=lambda c: -(c[2] * (2 if c[0] == "four_bar" else 1) / c[3]))

    t_start = time.time()
    results = {}
    if opt.jobs > 1:
        import multiprocessing as mp
        with mp.get_context("fork").Pool(opt.jobs) as pool:
            for args, ch, info in pool.imap_unordered(run_case, cases):
                results[args] = (ch, info)
                print(f"done {args}: {info['cpu_s']:.1f} s", flush=True)
    else:
        for c in cases:
            args, ch, info = run_case(c)
            results[args] = (ch, info)
            print(f"done {args}: {info['cpu_s']:.1f} s", flush=True)
    wall = time.time() - t_start

    t_c = np.linspace(0.0, T_END, N_COARSE)
    t_f = np.linspace(0.0, T_END, N_FINE)
    stride = (N_FINE - 1) // (N_COARSE - 1)
    report = dict(settings=dict(ref, integrator="generalized-alpha (Exudyn, index 3)",
                                newton_relative_tolerance=REL_TOL,
                                newton_absolute_tolerance="4e-13*EA*max(1,n_el/32)",
                                rigid_limit=RIGID, exudyn_version=exu.__version__),
                  wall_time_s=wall, designs={})
    for mech, did in designs:
        key = (mech, did, ref["n_el"], ref["dt"], ref["rho_inf"], 1.0)
        ch, info = results[key]
        rep = dict(cpu_s=info["cpu_s"], constraint_checks={k: v for k, v in info.items()
                                                           if k.startswith("max_")})
        rep["peaks_abs_max"] = {k: float(np.max(np.abs(v))) for k, v in ch.items()}
        rep["ranges"] = {k: [float(x) for x in np.atleast_1d(np.ptp(v, axis=0))] for k, v in ch.items()}
        if mech == "four_bar":
            rep["rigid_velocity_t0"] = check_four_bar_velocity(*[x * 1e-3 for x in FOUR_BAR_DESIGNS[did]])
        if not opt.no_checks:
            ch16, i16 = results[(mech, did, ref["n_el"] // 2, ref["dt"], ref["rho_inf"], 1.0)]
            chdt, idt = results[(mech, did, ref["n_el"], ref["dt"] / 2, ref["rho_inf"], 1.0)]
            chr_, ir = results[(mech, did, RIGID["n_el"], RIGID["dt"], RIGID["rho_inf"], RIGID["E_factor"])]
            rep["nrms_elements_%d_vs_%d" % (ref["n_el"] // 2, ref["n_el"])] = compare(ch16, ch)
            rep["nrms_dt_%g_vs_%g" % (ref["dt"], ref["dt"] / 2)] = compare(ch, chdt)
            rep["rigid_limit"] = rigid_limit_errors(mech, did, chr_)
            rep["cpu_s_checks"] = dict(elements=i16["cpu_s"], dt_half=idt["cpu_s"], rigid=ir["cpu_s"])
        report["designs"][did] = rep

        if opt.quick:
            continue
        if mech == "slider_crank":
            meta = dict(slider_mass=SLIDER_MASS)
        else:
            meta = {k: v for k, v in FB_MATERIAL.items()}
        data = dict(t=t_c, t_fine=t_f, design=np.asarray(DESIGNS_ALL()[did], float),
                    design_id=did, mechanism=mech, n_elements=ref["n_el"], dt=ref["dt"],
                    integrator="exudyn generalized-alpha, index-3 constraints",
                    spectral_radius=ref["rho_inf"], newton_relative_tolerance=REL_TOL,
                    newton_absolute_tolerance=info["newton_absolute_tolerance"],
                    omega=OMEGA, t_end=T_END, exudyn_version=exu.__version__, **meta)
        for k, v in ch.items():
            data[k] = v[::stride]
            data[k + "_fine"] = v
        np.savez_compressed(os.path.join(opt.out, f"exudyn_{did}.npz"), **data)

    if not opt.no_checks:
        report["eigen"] = eigen_checks()
    report["wall_time_s"] = time.time() - t_start
    txt = json.dumps(report, indent=1)
    if not opt.quick:
        with open(os.path.join(opt.out, "exudyn_reference_convergence.json"), "w") as fh:
            fh.write(txt + "\n")
    print(txt)


def DESIGNS_ALL():
    return {**SLIDER_CRANK_DESIGNS, **FOUR_BAR_DESIGNS}


if __name__ == "__main__":
    sys.exit(main())
