#!/usr/bin/env python3
"""The (r, z) axis on a lattice (docs/validation.md, "The axis column in a homologous expansion"):
one row of columns r_k = (k + 1/2) dx, their images at -r_k, the cubic spline with h = 1.3 dx,
summed over z offsets. D is the radial rate operator (the SPH velocity gradient with odd v_r
across the axis, plus the hoop rate H v_r). Consistency: D r = 2 beta (v_r = a r). Balance of a
uniform stress by the adjoint force: D^T r = 0 (weights V = r A). Prints main's kappa r and the
best least-squares pair weights. A design study, not the solver. Needs numpy."""
import numpy as np
dx=1.0; h=1.3*dx; N=30; A=dx*dx
def dW(q):
    s=10/(7*np.pi)/h**2
    return np.where(q<1,s*(-3*q+2.25*q*q),np.where(q<2,-s*0.75*(2-q)**2,0.0))/h
r=(np.arange(N)+0.5)*dx
zs=np.arange(-4,5)*dx
def g(dr):
    # sum over z offsets of A dW/dr (x = (dr, dz))
    tot=0.0
    for dz in zs:
        d=np.hypot(dr,dz)
        if d>0: tot+=A*dW(d/h)*dr/d
    return tot
G=np.array([[g(r[k]-r[l]) for l in range(N)] for k in range(N)])   # real pairs
Gi=np.array([[g(r[k]+r[l]) for l in range(N)] for k in range(N)])  # image pairs (x_k - x_l' = r_k + r_l)
def Dmat(c,H):
    D=np.zeros((N,N))
    for k in range(N):
        for l in range(N):
            if l!=k: D[k,l]+=G[k,l]; D[k,k]-=G[k,l]   # A g (v_l - v_k)
            D[k,l]+=-c[k,l]*Gi[k,l]; D[k,k]-=c[k,l]*Gi[k,l]  # A c g (-v_l - v_k)
        D[k,k]+=H[k]
    return D
c=np.ones((N,N)); H=1/r
D=Dmat(c,H)
print("main, H=1/r: D r/2 :", np.round((D@r)[:5]/2,4))
print("main, H=1/r: (D^T r)/r (E residual):", np.round((D.T@r)[:5]/r[:5],4))
# main's kappa: H chosen so that E holds
D0=Dmat(c,np.zeros(N)); kap_r=-(D0.T@r)  # the hoop factor H_m that balances: H_m r_m
print("kappa r (main):", np.round(kap_r[:5],4))
beta=1.0105
Hb=beta/r
def resid(c):
    D=Dmat(c,Hb)
    return np.concatenate([(D@r)[:8]-2*beta, (D.T@r)[:8]/r[:8]])
for M in (1,2,3,4,5):
    idx=[(k,l) for k in range(M) for l in range(k,M)]
    def cof(x):
        c=np.ones((N,N))
        for (k,l),v in zip(idx,x): c[k,l]=v; c[l,k]=v
        return c
    x0=np.ones(len(idx)); r0=resid(cof(x0))
    J=np.array([resid(cof(x0+np.eye(len(idx))[i]))-r0 for i in range(len(idx))]).T
    x=x0+np.linalg.lstsq(J,-r0,rcond=None)[0]
    print("M",M,"unknowns",len(idx),"resid max",np.abs(resid(cof(x))).max(), "c:",np.round(x,3))
print("main resid", np.round(resid(np.ones((N,N))),4))
print("--- real and image pair factors")
def Dmat2(c,cr,H):
    D=np.zeros((N,N))
    for k in range(N):
        for l in range(N):
            if l!=k: D[k,l]+=cr[k,l]*G[k,l]; D[k,k]-=cr[k,l]*G[k,l]
            D[k,l]+=-c[k,l]*Gi[k,l]; D[k,k]-=c[k,l]*Gi[k,l]
        D[k,k]+=H[k]
    return D
def resid2(c,cr):
    D=Dmat2(c,cr,Hb)
    return np.concatenate([(D@r)[:10]-2*beta, (D.T@r)[:10]/r[:10]])
for M in (2,3,4,5):
    idx=[('i',k,l) for k in range(2) for l in range(k,2)]+[('r',k,l) for k in range(M) for l in range(k+1,M+3)]
    def cof(x):
        c=np.ones((N,N)); cr=np.ones((N,N))
        for (t,k,l),v in zip(idx,x):
            m=c if t=='i' else cr
            m[k,l]=v; m[l,k]=v
        return c,cr
    x0=np.ones(len(idx)); r0=resid2(*cof(x0))
    J=np.array([resid2(*cof(x0+np.eye(len(idx))[i]))-r0 for i in range(len(idx))]).T
    # minimum-norm change that zeroes the residual
    dxv=np.linalg.lstsq(J,-r0,rcond=None)[0]
    x=x0+dxv
    print("M",M,"unknowns",len(idx),"resid max %.2e"%np.abs(resid2(*cof(x))).max(), "max |c-1| %.3f"%np.abs(dxv).max())
    print("  ", [(t,k,l,round(v,3)) for (t,k,l),v in zip(idx,x) if abs(v-1)>0.01])
print("--- per-row real factor w_k, image pair factors c, H = beta/r")
def Lmat(w,c):
    L=np.zeros((N,N))
    for k in range(N):
        for l in range(N):
            if l!=k: L[k,l]+=w[k]*G[k,l]; L[k,k]-=w[k]*G[k,l]
            L[k,l]+=-c[k,l]*Gi[k,l]; L[k,k]-=c[k,l]*Gi[k,l]
    return L
def resid3(w,c,K=10):
    L=Lmat(w,c); D=L+np.diag(Hb)
    return np.concatenate([(L@r)[:K]-beta, (D.T@r)[:K]/r[:K]])
for M in (1,2,3,4,6):
    def cof(x):
        w=np.ones(N); w[:M]=x[:M]; c=np.ones((N,N)); c[0,0]=x[M]; c[0,1]=c[1,0]=x[M+1]
        return w,c
    x0=np.ones(M+2)
    x=x0.copy()
    for it in range(20):
        r0=resid3(*cof(x))
        J=np.array([(resid3(*cof(x+1e-6*np.eye(M+2)[i]))-r0)/1e-6 for i in range(M+2)]).T
        x=x+np.linalg.lstsq(J,-r0,rcond=None)[0]
    print("M",M,"resid max %.2e"%np.abs(resid3(*cof(x))).max(), "w",np.round(x[:M],3),"c00 c01",np.round(x[M:],3))
    print("   residuals", np.round(resid3(*cof(x)),4))
