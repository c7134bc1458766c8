# Reference for the oscillating-plate rung (docs/validation.md): the clamped plate of Gray,
# Monaghan & Swift (2001) as a geometrically exact (Simo-Reissner) 2D beam, linear elements with
# one-point integration, lumped masses, explicit central differences; clamped at x = 0, free at
# x = L. Finite rotations are exact, so the period at a large amplitude includes the geometric
# nonlinearity the thin-plate formula leaves out. Needs numpy (e.g. bench/peers/.venv/bin/python).
#   python plate_beam.py V_F [ELEMENTS]     e.g. 0.05 100  ->  period 0.2560 s
# Plane strain: E' = E/(1-nu^2); shear G with factor 5/6. Initial velocity: the cantilever mode
# of Gray et al. 2001, v_y = V_f c0 f(x)/f(L), theta_dot = d v_y/dx.
import sys, math
import numpy as np
vf = float(sys.argv[1]); ne = int(sys.argv[2]) if len(sys.argv) > 2 else 100
L, H, rho, E, nu = 0.2, 0.02, 1000.0, 2e6, 0.3975
Ep = E/(1-nu*nu); G = E/(2*(1+nu)); ks = 5.0/6.0
A, I = H, H**3/12
c0 = 57.02659485122011
kl = 1.875; k = kl/L; rat = (math.cos(kl)+math.cosh(kl))/(math.sin(kl)+math.sinh(kl))
f = lambda x: (np.cos(k*x)-np.cosh(k*x)) - rat*(np.sin(k*x)-np.sinh(k*x))
fp = lambda x: k*((-np.sin(k*x)-np.sinh(k*x)) - rat*(np.cos(k*x)-np.cosh(k*x)))
ds = L/ne
X = np.linspace(0, L, ne+1)
x = np.stack([X, np.zeros_like(X)], 1); th = np.zeros(ne+1)
v = np.zeros_like(x); v[:, 1] = vf*c0*f(X)/f(L); w = vf*c0*fp(X)/f(L)
m = np.full(ne+1, rho*A*ds); m[0] *= 0.5; m[-1] *= 0.5
J = np.full(ne+1, rho*I*ds); J[0] *= 0.5; J[-1] *= 0.5
def forces(x, th):
    d = (x[1:]-x[:-1])/ds
    tm = 0.5*(th[1:]+th[:-1]); c, s = np.cos(tm), np.sin(tm)
    g1 = c*d[:, 0]+s*d[:, 1]-1.0; g2 = -s*d[:, 0]+c*d[:, 1]
    kap = (th[1:]-th[:-1])/ds
    N = Ep*A*g1; V = ks*G*A*g2; M = Ep*I*kap
    # dU/dx2 = ds * (N dg1/dx2 + V dg2/dx2) with dg/dx2 = R^T/ds
    fx = N*c - V*s; fy = N*s + V*c
    F = np.zeros_like(x); F[1:, 0] -= fx; F[1:, 1] -= fy; F[:-1, 0] += fx; F[:-1, 1] += fy
    # dg1/dtm = -s d0 + c d1 = g2 ; dg2/dtm = -c d0 - s d1 = -(g1+1); each node gets half
    dUdtm = ds*(N*g2 - V*(g1+1.0))
    Mo = np.zeros_like(th)
    Mo[1:] -= 0.5*dUdtm + M; Mo[:-1] -= 0.5*dUdtm - M
    return F, Mo
vmax_w = max(math.sqrt(Ep/rho), math.sqrt(ks*G/rho))
dt = 0.5*ds/vmax_w
t = 0.0; tend = 0.6; tips = []; nsteps = int(tend/dt)
F, Mo = forces(x, th)
for n in range(nsteps):
    v += 0.5*dt*F/m[:, None]; w += 0.5*dt*Mo/J
    v[0] = 0; w[0] = 0
    x += dt*v; th += dt*w
    F, Mo = forces(x, th)
    v += 0.5*dt*F/m[:, None]; w += 0.5*dt*Mo/J
    v[0] = 0; w[0] = 0
    t += dt
    if n % 2 == 0: tips.append((t, v[-1, 1], x[-1, 1]))
tips = np.array(tips)
z = []
for a, b in zip(tips[:-1], tips[1:]):
    if (a[1] > 0) != (b[1] > 0): z.append(a[0]+(b[0]-a[0])*a[1]/(a[1]-b[1]))
T = 2*(z[2]-z[0])/2 if len(z) >= 3 else float('nan')
print(f"V_f {vf}: ne {ne} dt {dt:.2e} period {T:.4f} s (first three crossings {['%.4f'%q for q in z[:4]]}), tip amplitude {np.abs(tips[:,2]).max():.4f} m")
