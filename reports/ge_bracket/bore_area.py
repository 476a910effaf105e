# Area of the boundary faces of a Tet4 VTU (medialcad-fem output) that each cylinder selector of
# fe_models/ge_bracket.toml picks (every corner within the band, as crates/fem/src/select.rs), for
# reports/ge_bracket/README.md. Run: tests/reference/.venv/bin/python reports/ge_bracket/bore_area.py DIR/vertical.vtu
import numpy as np, re, sys, collections
txt=open(sys.argv[1]).read()
def arr(name):
    m=re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>'%name,txt,re.S)
    return np.array(m.group(1).split(),dtype=float)
pts=None
m=re.search(r'<Points>\s*<DataArray[^>]*>(.*?)</DataArray>',txt,re.S); pts=np.array(m.group(1).split(),dtype=float).reshape(-1,3)
conn=arr('connectivity').astype(int).reshape(-1,4)
faces=collections.Counter()
for t in conn:
    for f in ((t[0],t[1],t[2]),(t[0],t[1],t[3]),(t[0],t[2],t[3]),(t[1],t[2],t[3])):
        faces[tuple(sorted(f))]+=1
bnd=np.array([f for f,c in faces.items() if c==1])
P=np.array([66.468,44.725,-80.80]); a=np.array([0.9923,0,-0.1238]); a/=np.linalg.norm(a)
def sel(point,axis,R,tol,lo,hi):
    c=pts[bnd]-point; s=c@axis; r=np.linalg.norm(c-s[...,None]*axis,axis=-1)
    ok=np.all((abs(r-R)<=tol)&(s>=lo)&(s<=hi),axis=1)
    T=pts[bnd[ok]]; return ok.sum(), 0.5*np.linalg.norm(np.cross(T[:,1]-T[:,0],T[:,2]-T[:,0]),axis=1).sum()
print('bore_a',sel(P,a,9.557,0.3,-19,-9.5),'bore_b',sel(P,a,9.557,0.3,9.5,19),'2piRL',2*np.pi*9.557*7.6)
for (x,z,r) in [(-0.005,-15.283,5.156),(149.198,-15.283,5.156),(142.754,-66.954,5.334),(-4.721,-53.091,5.156)]:
    print('bolt',x,z,sel(np.array([x,0,z]),np.array([0,1.0,0]),r,0.3,-0.5,8.35),2*np.pi*r*7.85)
