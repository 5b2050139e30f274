"""Heights (dB over the local floor) of BPFI, its harmonic and BPFI ± 1, 2 x f_shaft in a
run's stored envelope and Welch spectra (/observables/diagnosis/{envelope,welch}), with the
diagnosis' own peak search and floor (find_peak, local_floor in diagnosis/diagnosis.cpp;
docs/studies.md). Usage: /usr/bin/python3 bench/sideband_levels.py RUN [RUN ...]"""
import h5py, numpy as np, sys, json
def snr(a,f): return 20*np.log10(a/f) if a>0 and f>0 else 0.0
def local_floor(A,k,guard,fb):
    n=len(A); lo=max(k-fb,0); hi=min(n-1,k+fb)
    ar=[A[j] for j in range(max(lo,3),hi+1) if j+guard<k or j>k+guard]
    ar.sort(); return ar[len(ar)//2] if ar else 0
def peak(F,A,e,tol=0.02):
    b=F[1]-F[0]; n=len(A); half=max(tol*e,b)
    first=int(max(1,np.ceil((e-half)/b))); last=min(n-2,int(np.floor((e+half)/b)))
    best=None; strongest=first
    for k in range(first,last+1):
        if A[k]>A[strongest]: strongest=k
        if A[k]>=A[k-1] and A[k]>=A[k+1] and (best is None or A[k]>A[best]): best=k
    k=best if best is not None else strongest
    amp=A[k]; fm=F[k]
    if best is not None and A[k-1]>0 and A[k+1]>0:
        a,bb,c=np.log(A[k-1]),np.log(A[k]),np.log(A[k+1]); d=a-2*bb+c
        if d<0:
            s=np.clip(0.5*(a-c)/d,-.5,.5); fm+=s*b; amp=np.exp(bb-0.25*(a-c)*s)
    g=int(np.ceil(half/b))+2; fl=local_floor(A,k,g,max(g+12,25))
    return fm, snr(amp,fl) if best is not None else 0.0
for run in sys.argv[1:]:
    f=h5py.File(run+'/results.h5'); s=json.load(open(run+'/summary.json'))['diagnosis']['lines']
    bpfi=s['BPFI']['expected_hz']; fs=s['shaft']['expected_hz']
    print(run)
    for kind in ('envelope','welch'):
        F=f['observables/diagnosis/'+kind+'/frequency'][:]; A=f['observables/diagnosis/'+kind+'/amplitude'][:]
        out=[]
        for name,e in [('BPFI',bpfi),('-fs',bpfi-fs),('+fs',bpfi+fs),('-2fs',bpfi-2*fs),('+2fs',bpfi+2*fs),('2BPFI',2*bpfi),('2BPFI-fs',2*bpfi-fs),('2BPFI+fs',2*bpfi+fs),('fs',fs),('2fs',2*fs)]:
            fm,sn=peak(F,A,e); out.append(f"{name} {fm:.1f}Hz {sn:+.1f}dB")
        print(' ',kind,'res %.2f'%(F[1]-F[0]),' | '.join(out))
