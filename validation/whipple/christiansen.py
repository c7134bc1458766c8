#!/usr/bin/env python3
"""Critical sphere diameter of an aluminium Whipple shield, normal impact, from the
Christiansen ballistic-limit equations (docs/validation.md, "Whipple shield"). Not a CI step.

Christiansen 1993, "Design and performance equations for advanced meteoroid and debris
shields", Int. J. Impact Eng. 14, 145-156 (as restated in NASA TM-2009-214789, Ryan &
Christiansen): units cm, g/cm^3, km/s, ksi (rear-wall yield stress sigma).
  V >= 7 km/s:  d_c = 3.918 t_w^(2/3) rho_p^(-1/3) rho_b^(-1/9) V^(-2/3) S^(1/3) (sigma/70)^(1/3)
  V <= 3 km/s:  d_c = [(t_w (sigma/40)^0.5 + t_b) / (0.6 rho_p^0.5 V^(2/3))]^(18/19)
  between: linear in V between the two at 3 and 7 km/s.
The JSC form of the hypervelocity branch (Ryan & Christiansen 2011, Acta Astronautica 69,
245-257) derates it by F2*^(-2/3) when the bumper is thinner than t_b/d_p = 0.25 (0.20 for
S/d_p >= 30); both are printed.

  python3 validation/whipple/christiansen.py [sigma_ksi]
"""
import math
import sys

# Piekutowski 2013 tests in pyBLOSSUM's Whipple database (data/database_whipple_pyBLOSSUM.csv):
# 6061-T6 bumper 0.12827 cm (rho 2.7), standoff 10.16 cm, 2219-T87 wall 0.32004 cm (57 ksi,
# rho 2.84), 2017-T4 spheres (rho 2.8)
T_B, S, T_W, RHO_B, RHO_P = 0.12827, 10.16, 0.32004, 2.7, 2.8


def d_hv(v, sigma, t_w=T_W, s=S, rho_p=RHO_P, rho_b=RHO_B):
    return 3.918 * t_w ** (2 / 3) * s ** (1 / 3) * (sigma / 70) ** (1 / 3) / (
        rho_p ** (1 / 3) * rho_b ** (1 / 9) * v ** (2 / 3))


def d_lv(v, sigma, t_w=T_W, t_b=T_B, rho_p=RHO_P):
    return ((t_w * (sigma / 40) ** 0.5 + t_b) / (0.6 * rho_p ** 0.5 * v ** (2 / 3))) ** (18 / 19)


def d_c(v, sigma, hv=d_hv):
    if v >= 7.0:
        return hv(v, sigma)
    if v <= 3.0:
        return d_lv(v, sigma)
    lo, hi = d_lv(3.0, sigma), hv(7.0, sigma)
    return lo + (hi - lo) * (v - 3.0) / 4.0


def f2star(d, sigma, v_hv=7.0):
    """The derating factor for a thin bumper (Ryan & Christiansen 2011)."""
    crit = 0.20 if S / d >= 30 else 0.25
    x = T_B / d / crit
    if x >= 1:
        return 1.0
    # rear wall that stops the sphere at v_hv with no bumper (the low-velocity equation
    # solved for t_w), over the one sized by the Whipple design equation at v_hv
    tw0 = 0.6 * d ** (19 / 18) * RHO_P ** 0.5 * v_hv ** (2 / 3) / (sigma / 40) ** 0.5
    m_p = math.pi / 6 * d ** 3 * RHO_P
    tw_crit = 0.16 * d ** 0.5 * (RHO_P * RHO_B) ** (1 / 6) * m_p ** (1 / 3) * v_hv / S ** 0.5 * (
        70 / sigma) ** 0.5
    r = tw0 / tw_crit
    return r - 2 * x * (r - 1) + x * x * (r - 1)


def d_hv_jsc(v, sigma):
    """Fixed point of d = F2*(d)^(-2/3) d_hv."""
    d = d_hv(v, sigma)
    for _ in range(200):
        d = f2star(d, sigma) ** (-2 / 3) * d_hv(v, sigma)
    return d


if __name__ == "__main__":
    sigmas = [float(a) for a in sys.argv[1:]] or [57.0, 38.4]
    for sigma in sigmas:
        for v in (6.5, 6.98, 7.0):
            a, b = d_c(v, sigma), d_c(v, sigma, d_hv_jsc)
            print(f"sigma {sigma:5.1f} ksi  V {v:4.2f} km/s  d_c {10 * a:.3f} mm (1993)  "
                  f"{10 * b:.3f} mm (with F2*)")
