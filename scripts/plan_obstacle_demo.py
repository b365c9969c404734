#!/usr/bin/env python3
"""How demos/obstacle-4x4.demo was planned: one module at a time, as a person
demonstrates (the seed's section V). Not used by lrc or its tests.

Each step moves one module of the robot's west column (top first; the next
column only when none can go) along a shortest path of legal moves
(MODEL.md; the other modules stay put) to the first empty cell, west to
east and bottom up, of the columns up to one east of the robot, each column
filled from its ground (floor or obstacle top) to the robot's top row, so
the top stays level: a column on the obstacle is one module shorter, and a
module travelling on top sees what it sees on the flat floor (an earlier
plan that kept every column 4 high made raised columns whose tops look
like travelling modules, and the learned flat gait broke). It stops when
the robot stands past the obstacle. The script writes the moves with a
checkpoint after each module and the comments; run it from the repository
root: python3 scripts/plan_obstacle_demo.py
"""
import sys
from collections import deque
D={'N':(0,1),'NE':(1,1),'E':(1,0),'SE':(1,-1),'S':(0,-1),'SW':(-1,-1),'W':(-1,0),'NW':(-1,1)}
CARD={'N':(0,1),'E':(1,0),'S':(0,-1),'W':(-1,0)}
def add(a,b): return (a[0]+b[0],a[1]+b[1])
class W:
    def __init__(s,mods,obs): s.m=set(mods); s.o=set(obs)
    def cell(s,p):
        if p in s.m: return 'M'
        if p in s.o or p[1]<0: return 'O'
        return '.'
def legal_local(w,p,d):
    t=add(p,D[d])
    if w.cell(t)!='.': return False
    if d in CARD:
        dx,dy=D[d]
        for e in ([(1,0),(-1,0)] if dx==0 else [(0,1),(0,-1)]):
            if w.cell(add(p,e))=='M' and w.cell(add(t,e))=='M': return True
        return False
    dx,dy=D[d]
    a,b=(dx,0),(0,dy)
    for f,s2 in ((a,b),(b,a)):
        if w.cell(add(p,f))=='.' and w.cell(add(p,s2))=='M': return True
    return False
def connected(mods):
    mods=set(mods)
    if not mods: return True
    st=[next(iter(mods))]; seen={st[0]}
    while st:
        p=st.pop()
        for e in CARD.values():
            q=add(p,e)
            if q in mods and q not in seen: seen.add(q); st.append(q)
    return len(seen)==len(mods)
def legal(w,p,d):
    return legal_local(w,p,d) and connected(w.m-{p})
def paths(w,p):
    """BFS over positions of module p, others fixed. returns dict pos->path"""
    others=w.m-{p}
    if not connected(others): return {}
    prev={p:None}; q=deque([p])
    while q:
        c=q.popleft()
        ww=W(others|{c},w.o)
        for d in D:
            if legal_local(ww,c,d):
                t=add(c,D[d])
                if t not in prev: prev[t]=(c,d); q.append(t)
    return prev
def path_to(prev,t):
    out=[]
    while prev[t] is not None:
        c,d=prev[t]; out.append(d); t=c
    return out[::-1]

def ground(w,x):
    y=0
    while (x,y) in w.o: y+=1
    return y
def draw(w,names):
    xs=[x for x,_ in w.m|w.o]; ys=[y for _,y in w.m|w.o]
    X=max(xs)+1; Y=max(ys)
    inv={v:k for k,v in names.items()}
    rows=[]
    for y in range(Y,-1,-1):
        r=''
        for x in range(0,X+1):
            p=(x,y)
            r+= inv.get(p,'o') if p in w.m else ('#' if p in w.o else '.')
        rows.append(r.rstrip('.') or '.')
    rows.append('='*(X+1))
    return rows
def plan(rows, cols, obs, end_x, height=None):
    height=height or rows
    w=W({(x,y) for x in range(cols) for y in range(rows)}, obs)
    # names: letters for every module
    order=sorted(w.m, key=lambda p:(p[0],-p[1]))
    names={chr(65+i):p for i,p in enumerate(order)}
    log=[]  # (letter, [dirs], after-world-rows)
    while min(x for x,_ in w.m) < end_x:
        xmin=min(x for x,_ in w.m)
        xmax=max(x for x,_ in w.m)
        # targets: holes (empty cells under a column's top, above ground) within the body, then the front column
        targets=[]
        for x in range(xmin+1, xmax+2):
            g=ground(w,x)
            for y in range(g, max(height, g + 1)):
                if (x,y) not in w.m and (x,y) not in w.o:
                    targets.append((x,y))
        targets.sort(key=lambda p:(p[0],p[1]))
        done=False
        for col in range(xmin, xmax+1):
            movers=sorted([p for p in w.m if p[0]==col], key=lambda p:-p[1])
            for p in movers:
                prev=paths(w,p)
                for t in targets:
                    if t[0]<=p[0]: continue
                    if t in prev:
                        dirs=path_to(prev,t)
                        letter=[k for k,v in names.items() if v==p][0]
                        for d in dirs:
                            assert legal(w,p,d),(p,d)
                            w.m.remove(p); p=add(p,D[d]); w.m.add(p)
                        names[letter]=p
                        log.append((letter,dirs,draw(w,names)))
                        done=True; break
                if done: break
            if done: break
        if not done:
            print("stuck"); print('\n'.join(draw(w,names))); break
    return order,log

order,log=plan(4,4,{(5,0),(6,0)},7)
WIDTH=12
def pic(rows, indent):
    out=[]
    for r in rows:
        if r.startswith('='): r='='*WIDTH
        else: r=r.ljust(WIDTH,'.')
        out.append(' '*indent+r)
    return out
start=W({(x,y) for x in range(4) for y in range(4)},{(5,0),(6,0)})
names={chr(65+i):p for i,p in enumerate(order)}
L=[]
L+=["// A 4×4 robot crosses a single 2×1 obstacle (the seed's section V, Fig. 11).",
"//",
"// The gait is the flat one of east-4x4.demo: the west column's modules, top",
"// first, climb over the top row and down the east face, so the robot moves",
"// one column at a time. Over the obstacle the new east column stands on the",
"// obstacle, one module shorter, and the robot flows over it. Two moves the flat",
"// gait never needs appear here:",
"// - SW (module L, at the obstacle's east side): a module cannot slide down",
"//   beside the obstacle, since an obstacle is never substrate, so it comes",
"//   down one cell further east and tucks in under its neighbour (SE, SW);",
"// - NW (module A, at the obstacle's west side): the last module on the floor",
"//   in the corner against the obstacle cannot climb the obstacle's face, so",
"//   it swings out north-west round the module above it and climbs over it.",
"// Every module is named; a checkpoint after each one arrives pins the shape.",
"",
"demo obstacle-4x4"," start"]
L+=pic(draw(start,names),4)
notes={
 4:"  // E comes down onto the obstacle. The columns standing on it are one\n  // module shorter, so the robot's top stays level and a module travelling\n  // on it sees what it sees on the flat floor.",
 10:"  // K comes down beside the obstacle's east side and stops one cell above\n  // the floor: the obstacle under its west neighbour is no substrate.",
 11:"  // L comes down over K (SE round it) and tucks in under it (SW round it\n  // again): the floor cell beside the obstacle is filled from the east.",
 16:"  // The west column now stands against the obstacle: D and C leave from\n  // the top as before.",
 18:"  // A is the last module on the floor in the corner against the obstacle:\n  // it cannot climb the obstacle's face (no substrate), so it swings NW round\n  // B above it, then NE over B and on over the top.",
 20:"  // The columns on the obstacle leave as the flat ones do.",
}
for i,(letter,dirs,rows) in enumerate(log):
    if i in notes and notes[i]: L.append(notes[i])
    for d in dirs: L.append(f"  {letter} {d}")
    L.append("  check")
    L+=pic(rows,4)
L.append("end")
open('demos/obstacle-4x4.demo','w').write('\n'.join(L)+'\n')
