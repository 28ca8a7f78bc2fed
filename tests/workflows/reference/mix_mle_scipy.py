#!/usr/bin/env python3
# Reference for tests/prob/test_force_fit.cpp, "mle reports no maximum when the likelihood rises
# toward b = -1": the MLE of g on a two-exponential mixture sample goes to b -> -1.
# Run: python3 mix_mle_scipy.py (scipy 1.10.1). Output: a 0.318 b -1+1e-13 c 0.427.
import numpy as np, warnings
warnings.filterwarnings('ignore')
from scipy import special, optimize
m=1000; u=(np.arange(1,m+1)-0.5)/m
n=np.concatenate([-np.log(1-u)/2.5, -np.log(1-u)/0.6])
n=n/n.mean()
def logZ(a,b,c):
    s=b+1; return c*a - s*np.log(c) + special.gammaln(s) + np.log(special.gammaincc(s,c*a))
def nll(t):
    a=np.exp(t[0]); b=np.exp(t[1])-1; c=np.exp(t[2])
    v= -(b*np.mean(np.log(n+a)) - c*n.mean()) + logZ(a,b,c)
    return v if np.isfinite(v) else 1e10
best=None
for a0 in [1e-2,0.1,1,3]:
  for b0 in [-0.5,0,1]:
    res=optimize.minimize(nll,[np.log(a0),np.log(b0+1),0.0],method='Nelder-Mead',options=dict(xatol=1e-10,fatol=1e-13,maxiter=20000,maxfev=40000))
    if best is None or res.fun<best.fun: best=res
t=best.x; print('a',np.exp(t[0]),'b',np.exp(t[1])-1,'c',np.exp(t[2]))
