#!/usr/bin/env python3
"""E* of one flow-energy traverse (traverse.toml): the motor's work while the blade is in the bed over m_s h g.

P(t) = -(T_axis omega + F_z v_z): T_axis and F_z are the powder's torque and axial force on the blade (the
timeseries' blade_torque_axis, blade_fz), omega and v_z the blade's spin and rise (blade_omega, the
derivative of blade_offset_z). This is the paper's integral of (M / (r tan a) + F) dh, written in time.
usage: energy.py TIMESERIES.csv PARTICLES_OF_THE_BED.csv   prints E[J], m_s[kg], h[m], E*
"""
import sys
import numpy as np

ts = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
bed = np.genfromtxt(sys.argv[2], delimiter=",", names=True)
names = ts.dtype.names
col = lambda key: ts[[n for n in names if n.startswith(key)][0]]
t, tq, fz, om, oz = col("time"), col("blade_torque_axis"), col("blade_fz"), col("blade_omega"), col("blade_offset_z")
vz = np.gradient(oz, t)
power = -(tq * om + fz * vz)
work = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))
r = bed[bed.dtype.names[9]]
rho = 1050.0
m_s = float(np.sum(rho * 4.0 / 3.0 * np.pi * r ** 3))
z = bed[bed.dtype.names[2]]
h = float(np.mean(np.sort(z)[-100:]) + np.mean(r))  # bed top: the highest 100 spheres' tops
g = 9.81
print(f"E={work:.6e} J  m_s={m_s:.6e} kg  h={h:.5f} m  E*={work / (m_s * h * g):.4f}")
