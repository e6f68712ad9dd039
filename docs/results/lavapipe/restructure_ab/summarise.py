import json,statistics as st,sys
RUNS=(1,2,3,4) if len(sys.argv)>2 else (1,2,3)
import sys
base=sys.argv[1] if len(sys.argv)>1 else '.'
runs={w:[json.load(open(f'{base}/{w}_run{n}/table1.json')) for n in RUNS] for w in ('before','after')}
def passes(rep):
    d={}
    for r in rep['results']:
        for p in r['passes']:
            if p['name'] in ('gbuffer',): continue
            key=(r['technique'],r['variant'],r['size'],p['name'])
            d[key]=(p['ms']['median'], p['ns_per_tap'])
    return d
B=[passes(r) for r in runs['before']]; A=[passes(r) for r in runs['after']]
keys=[k for k in B[0] if all(k in x for x in B+A)]
rows=[];ratios=[]
for k in keys:
    b=[x[k][0] for x in B]; a=[x[k][0] for x in A]
    ratio=st.mean(a)/st.mean(b); ratios.append((ratio,k))
    # spread: within-binary relative range
    rows.append((k,b,a,ratio, min(a)/max(b), max(a)/min(b)))
out=[]
out.append("| technique | variant | k | pass | before, ms (each run) | after, ms (each run) | after / before (means) | ns per tap before → after (means) |")
out.append("|---|---|---|---|---|---|---|---|")
for (k,b,a,ratio,lo,hi) in rows:
    # a pass with no taps (tap_depth) has no ns per tap: shown as –
    nb=st.mean([x[k][1] if x[k][1] is not None else float("nan") for x in B]); na=st.mean([x[k][1] if x[k][1] is not None else float("nan") for x in A])
    nt = f"{nb:.2f} → {na:.2f}" if nb==nb else "–"
    out.append(f"| {k[0]} | {k[1]} | {k[2]} | `{k[3]}` | {', '.join(f'{v:.1f}' for v in b)} | {', '.join(f'{v:.1f}' for v in a)} | {ratio:.2f} | {nt} |")
rs=sorted(r for r,_ in ratios)
out.append("")
out.append(f"{len(rs)} passes; after / before: {rs[0]:.2f}–{rs[-1]:.2f}, median {st.median(rs):.2f}.")
# how many passes had after outside before's range
worse=[(r,k) for (k,b,a,r,lo,hi) in rows if min(a) > max(b)]
better=[(r,k) for (k,b,a,r,lo,hi) in rows if max(a) < min(b)]
out.append(f"Passes whose after-runs were all slower than every before-run: {len(worse)}" + (": "+", ".join(f"{k[0]} {k[1]} k={k[2]} {k[3]} ({r:.2f})" for r,k in worse) if worse else "") + ".")
out.append(f"Passes whose after-runs were all faster than every before-run: {len(better)}.")
# spread within binary: max/min of the before runs
spread=[max(b)/min(b) for (k,b,a,r,lo,hi) in rows]
out.append(f"Run-to-run spread of one binary (max / min of the before-runs, per pass): {min(spread):.2f}–{max(spread):.2f}, median {st.median(spread):.2f}.")
# the G-buffer pass: its code did not change, so its ratio is the machine's drift between binaries
def gbuffer(rep): return {(r['technique'],r['variant'],r['size']): p['ms']['median'] for r in rep['results'] for p in r['passes'] if p['name']=='gbuffer'}
GB=[gbuffer(r) for r in runs['before']]; GA=[gbuffer(r) for r in runs['after']]
g=sorted(st.mean([x[k] for x in GA])/st.mean([x[k] for x in GB]) for k in GB[0])
out.append(f"The G-buffer pass (unchanged code), after / before over the {len(g)} configurations: {g[0]:.2f}–{g[-1]:.2f}, median {st.median(g):.2f}.")
print("\n".join(out))
