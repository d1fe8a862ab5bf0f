"""Independent reference values for sph-sim's tests, computed once offline.

- Final values of Y/D(s) (sympy series about s = 0) for each scheme's
  continuous nominal loop: step offset c0 (rad/V) and ramp offset c1
  (rad per V/s), the disturbance entering with the control.
- Phi(w) and |Delta(jw)| at a few frequencies with python-control transfer
  functions (delay as an exact exp factor evaluated on the jw axis).

Run: python reference_values.py   (sympy, numpy, control)
"""
import math
import sympy as sp
import numpy as np
import control as ct

A, B, L = 1631.32, 19.97, 0.0539
Kp = B**2 / (4 * A)
lam = 0.05  # SP-H lambda, SP-F T_f, IMPACT T0
s = sp.symbols('s')
An, Bn, Ln = sp.Rational(163132, 100), sp.Rational(1997, 100), sp.Rational(539, 10000)
Kps = Bn**2 / (4 * An)
lams = sp.Rational(1, 20)
G0 = An / (s * (s + Bn))
E = sp.exp(-Ln * s)

def series(expr, n=3):
    ser = sp.series(expr, s, 0, n).removeO()
    return [sp.N(ser.coeff(s, i), 12) for i in range(-1, n)]

k = Kps * Ln + Bn / An
H = k * s / (1 + lams * s)
td = {}
td['sp'] = G0 * E * (1 + G0 * (Kps - Kps * E)) / (1 + Kps * G0)
td['sp-h'] = G0 * E * (1 + G0 * (Kps - (H + Kps) * E)) / (1 + Kps * G0)
beta = 2 * lams + Ln + Bn / (Kps * An)
Fr = (1 + beta * s) / (1 + lams * s)**2
td['sp-f'] = G0 * E * (1 + Kps * G0 * (1 - Fr * E)) / (1 + Kps * G0)
alpha = 3 * lams + Ln
W = (1 + alpha * s) / (1 + lams * s)**3
td['sp-impact'] = G0 * E * (1 - W * E)
# PID of ref [12], quadruple pole at -B/2 (Tf = 1/B)
a_, b_ = Bn / 2, Bn / 2
Tf = 1 / Bn
Ki = Tf * a_**2 * b_**2 / An
Kpp = 2 * Tf * a_ * b_ * (a_ + b_) / An - Ki * Tf
Kd = (Tf * (a_**2 + 4 * a_ * b_ + b_**2) - Bn) / An - Kpp * Tf
Cpid = Kpp + Ki / s + Kd * s / (1 + Tf * s)
td['sp-pid'] = G0 * E * (1 + Cpid * G0 * (1 - E)) / (1 + Cpid * G0)
# DSMC-IS as reconstructed (linear regime): SP-H's structure with C -> C_x,
# the SMC's PID on x = y + delta, and H -> H_PD; reaching pole p = 0.05,
# Ki = p*Kp, Kc = Ki*L0/2, Kd = k, Td = lambda.
p_ = sp.Rational(1, 20)
Kis = p_ * Kps
Kc = Kis * Ln / 2
Cx = Kps + p_ * Bn / An + Kis / s + (p_ / An) * s
Hpd = Kc + k * s / (1 + lams * s)
td['dsmc-is'] = G0 * E * (1 + G0 * (Cx - (Hpd + Cx) * E)) / (1 + Cx * G0)

print("# final values: c_-1, c0, c1, c2 of Y/D about s=0")
for name, expr in td.items():
    c = series(sp.simplify(expr) if name == 'sp-impact' else expr)
    print(f"{name}: c-1={float(c[0]):.10g} c0={float(c[1]):.10g} c1={float(c[2]):.10g}")

# Robustness: python-control frequency responses
s_ = ct.tf('s')
G0t = A / (s_ * (s_ + B))
Ct = Kp
Ht = (Kp * L + B / A) * s_ / (1 + lam * s_)
kd_ = float(Kd); kp_ = float(Kpp); ki_ = float(Ki); tf_ = float(Tf)
Cpid_t = kp_ + ki_ / s_ + kd_ * s_ / (1 + tf_ * s_)
beta_f = 2 * lam + L + B / (Kp * A)
Fr_t = (1 + beta_f * s_) / (1 + lam * s_)**2
W_t = (1 + (3 * lam + L) * s_) / (1 + lam * s_)**3
Gt = (A / 4) / (s_ * (s_ + B / 4))
p_f = 0.05
Cx_t = Kp + p_f * B / A + p_f * Kp / s_ + (p_f / A) * s_
Hpd_t = p_f * Kp * L / 2 + (Kp * L + B / A) * s_ / (1 + lam * s_)

def fr(sys, w):
    return complex(sys(1j * w))

print("# phi and |delta| (J = 4 J0)")
for w in [0.5, 2.0, 5.0, 9.3325, 30.0, 200.0]:
    g0 = fr(G0t, w)
    phi_sp = abs(1 + Ct * g0) / abs(Ct * g0)
    phi_sph = abs(1 + Ct * g0) / abs((Ct + fr(Ht, w)) * g0)
    cp = fr(Cpid_t, w)
    phi_pid = abs(1 + cp * g0) / abs(cp * g0)
    phi_f = abs(1 + Ct * g0) / abs(Ct * fr(Fr_t, w) * g0)
    phi_imp = 1 / abs(fr(W_t, w))
    cx = fr(Cx_t, w)
    phi_dsmc = abs(1 + cx * g0) / abs((cx + fr(Hpd_t, w)) * g0)
    delta = abs(fr(Gt, w) / g0 - 1)
    print(f"w={w}: sp={phi_sp:.12g} sp-h={phi_sph:.12g} sp-pid={phi_pid:.12g} "
          f"sp-f={phi_f:.12g} sp-impact={phi_imp:.12g} dsmc-is={phi_dsmc:.12g} delta={delta:.12g}")
