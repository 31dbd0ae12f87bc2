# Independent check of the Tschauner-Hempel start at e0 = 0 (docs/ACCURACY.md): the Clohessy-
# Wiltshire minimum-energy cost 1/2 x^T W^-1 x (W the Gramian by Simpson, Phi by Taylor series)
# to the circle 1 + lambda, minimised over the arrival angle, with the target state mapped
# exactly into the Cartesian rotating frame, and with the first-order target of eq. 3.41.
# Pure Python: python3 docs/accuracy/cw_check.py
import math
A=[[0,1,0,0],[0,0,0,-2],[0,0,0,1],[0,2,3,0]]
def mm(X,Y): return [[sum(X[i][k]*Y[k][j] for k in range(len(Y))) for j in range(len(Y[0]))] for i in range(len(X))]
def expm(M,t):
    # scaling and squaring with Taylor
    n=len(M); s=0
    while t/2**s>0.1: s+=1
    h=t/2**s
    E=[[1.0 if i==j else 0.0 for j in range(n)] for i in range(n)]; term=[r[:] for r in E]
    for k in range(1,20):
        term=mm(term,[[M[i][j]*h/k for j in range(n)] for i in range(n)])
        E=[[E[i][j]+term[i][j] for j in range(n)] for i in range(n)]
    for _ in range(s): E=mm(E,E)
    return E
def gram(T,N=400):
    # Gauss-Legendre would be nicer; composite Simpson on Phi(T,s) B B^T Phi^T
    W=[[0.0]*4 for _ in range(4)]
    for k in range(N+1):
        s=T*k/N; w=(1 if k in (0,N) else (4 if k%2 else 2))*T/N/3
        P=expm(A,T-s)
        for i in range(4):
            for j in range(4):
                W[i][j]+=w*(P[i][1]*P[j][1]+P[i][3]*P[j][3])
    return W
def solve(M,b):
    n=len(b); M=[r[:]+[b[i]] for i,r in enumerate(M)]
    for c in range(n):
        p=max(range(c,n),key=lambda r:abs(M[r][c])); M[c],M[p]=M[p],M[c]
        for r in range(n):
            if r!=c:
                f=M[r][c]/M[c][c]; M[r]=[M[r][j]-f*M[c][j] for j in range(n+1)]
    return [M[i][n]/M[i][i] for i in range(n)]
def J(W,x): return 0.5*sum(a*b for a,b in zip(x,solve(W,x)))
def golden(f,a,b):
    g=(math.sqrt(5)-1)/2
    for _ in range(100):
        c=b-g*(b-a); d=a+g*(b-a)
        if f(c)<f(d): b=d
        else: a=c
    return (a+b)/2
for T in (math.pi, 3*math.pi/2, 9.0):
  W=gram(T)
  for lam in (0.01,0.001):
    def exact(dt):
        Rx=(1+lam)*math.cos(dt)-1; Ry=(1+lam)*math.sin(dt)
        vt=(1+lam)**-0.5; vx=-vt*math.sin(dt); vy=vt*math.cos(dt)-1
        vx-=-Ry; vy-=Rx
        return [Ry,vy,Rx,vx]   # x along, x', y radial, y'
    lin=lambda dt:[dt,-1.5*lam,lam,0.0]
    d1=golden(lambda d:J(W,exact(d)),-1,1); d2=golden(lambda d:J(W,lin(d)),-1,1)
    s=math.sin(T/2); g=lam*lam*(5*T+3*math.sin(T))/(8*(5*T*T+3*T*math.sin(T)-32*s*s))
    print("T=%.4f lam=%g  CW exact-map J/gobetz-1 = %+.4f (dtheta %.4f)   CW linear-target J/gobetz-1 = %+.2e"%(T,lam,J(W,exact(d1))/g-1,d1,J(W,lin(d2))/g-1))
