#!/usr/bin/env python3
"""Writes the URDF files of models/ from the published numbers (sources in each file's header and
in docs/model.md). Run from the repository root: python3 scripts/urdf_models.py"""
import math

def inertial(m, com, I, rpy=(0, 0, 0)):
    ixx, iyy, izz, ixy, ixz, iyz = I
    return (f'    <inertial>\n      <origin xyz="{com[0]!r} {com[1]!r} {com[2]!r}" rpy="{rpy[0]!r} {rpy[1]!r} {rpy[2]!r}"/>\n'
            f'      <mass value="{m!r}"/>\n'
            f'      <inertia ixx="{ixx!r}" ixy="{ixy!r}" ixz="{ixz!r}" iyy="{iyy!r}" iyz="{iyz!r}" izz="{izz!r}"/>\n'
            f'    </inertial>\n')

def link(name, body=''):
    return f'  <link name="{name}">\n{body}  </link>\n' if body else f'  <link name="{name}"/>\n'

def joint(name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=(0, 0, 1), limit=None, dynamics=None):
    s = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    s += f'    <origin xyz="{xyz[0]!r} {xyz[1]!r} {xyz[2]!r}" rpy="{rpy[0]!r} {rpy[1]!r} {rpy[2]!r}"/>\n'
    if kind != 'fixed':
        s += f'    <axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>\n'
    if limit:
        s += '    <limit ' + ' '.join(f'{k}="{v!r}"' for k, v in limit.items()) + '/>\n'
    if dynamics:
        s += '    <dynamics ' + ' '.join(f'{k}="{v!r}"' for k, v in dynamics.items()) + '/>\n'
    return s + '  </joint>\n'

def write(path, header, name, body):
    with open(path, 'w') as f:
        f.write('<?xml version="1.0"?>\n<!--\n' + header.strip('\n') + '\n-->\n')
        f.write(f'<robot name="{name}">\n{body}</robot>\n')

def planar(path, name, header, masses, lengths, lcs, Is, efforts):
    """Links in the vertical x-z plane, angles from the horizontal, joint axes -y (a positive angle
    lifts the link), each link's centre of mass on its x axis; in-plane moment I about the centre of
    mass (iyy = izz = I, ixx = I/100 so the body is a valid thin rod)."""
    body = link('base')
    parent = 'base'
    for i, (m, l, lc, I, e) in enumerate(zip(masses, lengths, lcs, Is, efforts)):
        x = 0.0 if i == 0 else lengths[i - 1]
        body += joint(f'q{i+1}', 'continuous', parent, f'link{i+1}', xyz=(x, 0.0, 0.0), axis=(0, -1, 0),
                      limit={'effort': e, 'velocity': 10.0})
        body += link(f'link{i+1}', inertial(m, (lc, 0.0, 0.0), (I / 100.0, I, I, 0.0, 0.0, 0.0)))
        parent = f'link{i+1}'
    body += joint('tool_joint', 'fixed', parent, 'tool', xyz=(lengths[-1], 0.0, 0.0))
    body += link('tool')
    write(path, header, name, body)

TWO = """The paper's 2-link arm (Section 6, eq. (26), Table I) as a URDF, written for armctl.
Source: the paper's Table I (m = 10, 5 kg; l = 1, 1 m; lc = 0.5, 0.5 m; I = m l^2 / 12 about the
centre of mass; tau_max = 150, 35 N m as efforts). Licence: the numbers are facts; this file is part
of armctl under its licence.
Changes: 3-D inertia completed as a thin rod (the moment about the rod's own axis, I/100, never
enters planar motion); joint velocity limits (10 rad/s) are placeholders, not used by the dynamics.
Frame: vertical plane x-z, gravity -z, angles from the horizontal about -y; it gives the same
Y theta, M and G as armctl's closed-form two_link_planar (tested to 1e-12)."""

THREE = """A 3-link planar arm (3R) in a vertical plane, small enough to check by hand; written for armctl.
Source: none (a made-up arm): m = 3, 2, 1 kg; l = 0.5, 0.4, 0.3 m; centres of mass at mid-link;
I = m l^2 / 12 about the centre of mass; efforts 60, 25, 8 N m. Licence: part of armctl.
Frame as two_link_planar.urdf: vertical plane x-z, gravity -z, angles from the horizontal about -y."""

def puma(path, armature_note):
    # Standard DH (a, alpha, d) and link data from Corke's Robotics Toolbox for Python
    # (models/DH/Puma560.py, MIT), after Corke & Armstrong-Helouvry (1994), Armstrong et al. (1986).
    a = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]
    alpha = [math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
    d = [0.67183, 0.0, 0.15005, 0.4318, 0.0, 0.0]
    m = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09]
    r = [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070), (0, 0.019, 0), (0, 0, 0), (0, 0, 0.032)]
    I = [(0, 0.35, 0), (0.13, 0.524, 0.539), (0.066, 0.086, 0.0125), (1.8e-3, 1.3e-3, 1.8e-3),
         (0.3e-3, 0.4e-3, 0.3e-3), (0.15e-3, 0.15e-3, 0.04e-3)]
    # The torque-preserving fix (docs/model.md): link 3 +delta on its moments normal to joint 3's
    # axis (its y axis), link 1 -delta on its moment about joint 1's axis (its y axis), and link 1
    # given a mass on the joint-1 axis and moments that make it a rigid body.
    delta = 0.01
    I[2] = (round(I[2][0] + delta, 12), I[2][1], round(I[2][2] + delta, 12))
    I[0] = (0.18, round(0.35 - delta, 12), 0.18)
    m[0] = 1.0
    qlim = [160, 110, 135, 266, 100, 266]
    effort = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
    body = link('base')
    parent, xyz, rpy = 'base', (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for i in range(6):
        # Link i's URDF frame is DH frame i-1 turned by q_i about z; DH frame i sits at
        # (a_i, 0, d_i) with roll alpha_i in it, which places link i's inertia and the next joint.
        body += joint(f'joint{i+1}', 'revolute', parent, f'link{i+1}', xyz=xyz, rpy=rpy,
                      limit={'lower': -math.radians(qlim[i]), 'upper': math.radians(qlim[i]),
                             'effort': effort[i], 'velocity': 0.0})
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        rx, ry, rz = r[i]
        com = (a[i] + rx, ca * ry - sa * rz, d[i] + sa * ry + ca * rz)
        body += link(f'link{i+1}', inertial(m[i], com, (I[i][0], I[i][1], I[i][2], 0.0, 0.0, 0.0),
                                            rpy=(alpha[i], 0.0, 0.0)))
        parent, xyz, rpy = f'link{i+1}', (a[i], 0.0, d[i]), (alpha[i], 0.0, 0.0)
    body += joint('flange_joint', 'fixed', parent, 'flange', xyz=xyz, rpy=rpy)
    body += link('flange')
    header = f"""PUMA 560 (6R), written for armctl from published numbers.
Source: standard DH parameters, link masses, centres of mass and principal moments as in Corke's
Robotics Toolbox for Python, src/roboticstoolbox/models/DH/Puma560.py (MIT licence), after Corke &
Armstrong-Helouvry (ICRA 1994) and Armstrong, Khatib & Burdick (ICRA 1986); joint limits +-160, +-110,
+-135, +-266, +-100, +-266 deg from the same file; efforts 97.6, 186.4, 89.4, 24.2, 20.1, 21.3 N m as
widely quoted after Armstrong, Khatib & Burdick (1986). Licence of this file: part of armctl; the
numbers are facts.
Changes: as published, link 1 has zero mass and link 3's moments violate the triangle inequality
(0.066 + 0.0125 < 0.086), so it is not a rigid body. Fix leaving every joint torque unchanged
(joints 2 and 3 are parallel and orthogonal to joint 1): link 3 gets +0.01 kg m^2 on its two moments
normal to joint 3's axis (Ixx 0.076, Izz 0.0225), link 1 gets -0.01 on its moment about joint 1's
axis (Iyy 0.34), a mass of 1 kg on the joint-1 axis and Ixx = Izz = 0.18 kg m^2 (neither enters any
torque). Velocity limits are not published: 0 (not given).
{armature_note}"""
    write(path, header, 'puma560', body)

def panda(path):
    m = [4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 7.35522e-01]
    com = [(3.875e-03, 2.081e-03, -4.762e-02), (-3.141e-03, -2.872e-02, 3.495e-03),
           (2.7518e-02, 3.9252e-02, -6.6502e-02), (-5.317e-02, 1.04419e-01, 2.7454e-02),
           (-1.1953e-02, 4.1065e-02, -3.8437e-02), (6.0149e-02, -1.4117e-02, -1.0517e-02),
           (1.0517e-02, -4.252e-03, 6.1597e-02)]
    # Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of mass
    I = [(7.0337e-01, 7.0661e-01, 9.1170e-03, -1.3900e-04, 6.7720e-03, 1.9169e-02),
         (7.9620e-03, 2.8110e-02, 2.5995e-02, -3.9250e-03, 1.0254e-02, 7.0400e-04),
         (3.7242e-02, 3.6155e-02, 1.0830e-02, -4.7610e-03, -1.1396e-02, -1.2805e-02),
         (2.5853e-02, 1.9552e-02, 2.8323e-02, 7.7960e-03, -1.3320e-03, 8.6410e-03),
         (3.5549e-02, 2.9474e-02, 8.6270e-03, -2.1170e-03, -4.0370e-03, 2.2900e-04),
         (1.9640e-03, 4.3540e-03, 5.4330e-03, 1.0900e-04, -1.1580e-03, 3.4100e-04),
         (1.2516e-02, 1.0027e-02, 4.8150e-03, -4.2800e-04, -1.1960e-03, -7.4100e-04)]
    h = math.pi / 2
    origins = [((0, 0, 0.333), (0, 0, 0)), ((0, 0, 0), (-h, 0, 0)), ((0, -0.316, 0), (h, 0, 0)),
               ((0.0825, 0, 0), (h, 0, 0)), ((-0.0825, 0.384, 0), (-h, 0, 0)), ((0, 0, 0), (h, 0, 0)),
               ((0.088, 0, 0), (h, 0, 0))]
    lower = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    upper = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    effort = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    vel = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
    body = link('panda_link0')
    parent = 'panda_link0'
    for i in range(7):
        body += joint(f'panda_joint{i+1}', 'revolute', parent, f'panda_link{i+1}', xyz=origins[i][0],
                      rpy=origins[i][1], limit={'lower': lower[i], 'upper': upper[i], 'effort': effort[i],
                                                 'velocity': vel[i]})
        body += link(f'panda_link{i+1}', inertial(m[i], com[i], I[i]))
        parent = f'panda_link{i+1}'
    body += joint('panda_joint8', 'fixed', parent, 'panda_link8', xyz=(0, 0, 0.107))
    body += link('panda_link8')
    header = """Franka Emika Panda (7R) without hand, written for armctl from published numbers.
Source: inertial parameters identified by Gaz, Cognetti, Oliva, Robuffo Giordano & De Luca, "Dynamic
identification of the Franka Emika Panda robot with retrieval of feasible parameters using
penalty-based optimization", IEEE RA-L 4(4), 2019, as listed in frankaemika/franka_ros,
franka_description/robots/common/inertial.yaml (Apache-2.0); kinematics (joint origins) and limits
(franka_description/robots/panda/joint_limits.yaml) from franka_description (Apache-2.0).
Licence of this file: part of armctl; the numbers are facts.
Changes: no meshes, no hand; the flange (panda_link8) is a massless fixed link 0.107 m along z of
link 7; no damping, friction or armature (not identified in the source)."""
    write(path, header, 'panda', body)

planar('models/two_link_planar.urdf', 'two_link_planar', TWO, [10.0, 5.0], [1.0, 1.0], [0.5, 0.5],
       [10.0 / 12.0, 5.0 / 12.0], [150.0, 35.0])
planar('models/three_link_planar.urdf', 'three_link_planar', THREE, [3.0, 2.0, 1.0], [0.5, 0.4, 0.3],
       [0.25, 0.2, 0.15], [3.0 * 0.25 / 12.0, 2.0 * 0.16 / 12.0, 1.0 * 0.09 / 12.0], [60.0, 25.0, 8.0])
puma('models/puma560.urdf', 'Motor armature (link-side G^2 Jm) is NOT included in this file.')
panda('models/panda.urdf')
