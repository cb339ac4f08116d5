"""docs/transfer.md's logistic regression on the onset profile (floor_srp.py's per-clip profile over
distance, standardised, plus its log peak ratio): fit on a preset's 60 training rooms, scored on its
held-out rooms and on the target's.

    NFFT=512 HOP=128 tools/target-domain/.venv/bin/python tools/sim2real/floor_srp_logistic.py SNEAK_DATA TARGET
"""
import sys, os, csv, math, numpy as np
SNEAK, TARGET = sys.argv[1], sys.argv[2]
sys.argv = [sys.argv[0]]
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "floor_srp.py")).read().split("def main")[0])
import soundfile as sf
from scipy.optimize import minimize
def load(d, rooms, limit=None):
    rows=[r for r in csv.DictReader(open(os.path.join(d,"data.csv"))) if float(r["depth"])>0 and r["path"].split("_")[1] in rooms and "_still_" not in r["path"]]
    if limit: rows=rows[::max(1,len(rows)//limit)]
    X=[];y=[]
    for r in rows:
        a,_=sf.read(os.path.join(d,r["path"],"audio.wav"),always_2d=True)
        f=feature(a)
        if f is None: prof=np.zeros(len(D)); 
        else: prof=f[2]
        m,sd=prof.mean(),prof.std()+1e-12
        X.append(np.r_[(prof-m)/sd, math.log(prof.max()/max(abs(m),1e-12)+1e-9)]); y.append(float(r["depth"])>1.7)
    return np.array(X),np.array(y,float)
Xtr,ytr=load(SNEAK,[f"synth-{i:02d}" for i in range(60)],1500)
Xs,ys=load(SNEAK,["synth-60","synth-61","synth-62","synth-63"])
Xt,yt=load(TARGET,["tgt-04","tgt-05"])
mu,sd=Xtr.mean(0),Xtr.std(0)+1e-9
Z=lambda X: np.c_[(X-mu)/sd, np.ones(len(X))]
def nll(w,X,y,l2=1e-2):
    z=X@w; return np.mean(np.logaddexp(0,z)-y*z)+l2*np.sum(w[:-1]**2), X.T@(1/(1+np.exp(-z))-y)/len(y)+np.r_[2*l2*w[:-1],0]
w=minimize(nll,np.zeros(Xtr.shape[1]+1),args=(Z(Xtr),ytr),jac=True).x
for n,X,y in (("train",Xtr,ytr),("sneak",Xs,ys),("target",Xt,yt)):
    p=Z(X)@w>0; print(n, len(y), "acc %.1f always-far %.1f" % (100*(p==y).mean(), 100*y.mean()))
