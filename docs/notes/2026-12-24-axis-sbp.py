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
ONES=np.ones((N,N))
def Dmat(c,H,cr=ONES):
    """c: factors on the image pairs, cr: on the real pairs (row k, partner l), H: hoop factors."""
    D=np.zeros((N,N))
    for k in range(N):
        for l in range(N):
            if l!=k: D[k,l]+=cr[k,l]*G[k,l]; D[k,k]-=cr[k,l]*G[k,l]   # A g (v_l - v_k)
            D[k,l]+=-c[k,l]*Gi[k,l]; D[k,k]-=c[k,l]*Gi[k,l]  # A c g (-v_l - v_k)
        D[k,k]+=H[k]
    return D
def fit(res,x0,iters=1,eps=1.0):
    """Least-squares Gauss-Newton steps on res(x), Jacobian by differences of step eps."""
    x=x0.copy()
    for _ in range(iters):
        r0=res(x)
        J=np.array([(res(x+eps*np.eye(len(x))[i])-r0)/eps for i in range(len(x))]).T
        x=x+np.linalg.lstsq(J,-r0,rcond=None)[0]
    return x
def sym(pairs,x):
    """An N x N factor matrix of ones with the symmetric entries (k, l) set from x."""
    m=np.ones((N,N))
    for (k,l),v in zip(pairs,x): m[k,l]=v; m[l,k]=v
    return m
c=np.ones((N,N)); H=1/r
D=Dmat(c,H)
print("main, H=1/r: D r/2 :", np.round((D@r)[:5]/2,4))
print("main, H=1/r: (D^T r)/r (E residual):", np.round((D.T@r)[:5]/r[:5],4))
# main's kappa: H chosen so that E holds
D0=Dmat(c,np.zeros(N)); kap_r=-(D0.T@r)  # the hoop factor H_m that balances: H_m r_m
print("kappa r (main):", np.round(kap_r[:5],4))
beta=1.0105
Hb=beta/r
def resid(c,cr=ONES,K=8):
    D=Dmat(c,Hb,cr)
    return np.concatenate([(D@r)[:K]-2*beta, (D.T@r)[:K]/r[:K]])
for M in (1,2,3,4,5):
    idx=[(k,l) for k in range(M) for l in range(k,M)]
    res=lambda x: resid(sym(idx,x))
    x=fit(res,np.ones(len(idx)))
    print("M",M,"unknowns",len(idx),"resid max",np.abs(res(x)).max(), "c:",np.round(x,3))
print("main resid", np.round(resid(ONES),4))
print("--- real and image pair factors")
for M in (2,3,4,5):
    ii=[(k,l) for k in range(2) for l in range(k,2)]
    ir=[(k,l) for k in range(M) for l in range(k+1,M+3)]
    res=lambda x: resid(sym(ii,x[:len(ii)]),sym(ir,x[len(ii):]),K=10)
    x=fit(res,np.ones(len(ii)+len(ir)))
    idx=[('i',)+p for p in ii]+[('r',)+p for p in ir]
    print("M",M,"unknowns",len(idx),"resid max %.2e"%np.abs(res(x)).max(), "max |c-1| %.3f"%np.abs(x-1).max())
    print("  ", [(t,k,l,round(v,3)) for (t,k,l),v in zip(idx,x) if abs(v-1)>0.01])
print("--- per-row real factor w_k, image pair factors c, H = beta/r")
def resid3(w,c,K=10):
    L=Dmat(c,np.zeros(N),np.repeat(w[:,None],N,axis=1)); D=L+np.diag(Hb)
    return np.concatenate([(L@r)[:K]-beta, (D.T@r)[:K]/r[:K]])
for M in (1,2,3,4,6):
    def cof(x):
        w=np.ones(N); w[:M]=x[:M]
        return w,sym([(0,0),(0,1)],x[M:])
    res=lambda x: resid3(*cof(x))
    x=fit(res,np.ones(M+2),iters=20,eps=1e-6)
    print("M",M,"resid max %.2e"%np.abs(res(x)).max(), "w",np.round(x[:M],3),"c00 c01",np.round(x[M:],3))
    print("   residuals", np.round(res(x),4))
