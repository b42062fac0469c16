#!/usr/bin/env python3
"""The σ-modification against projection alone (docs/adaptive.md, "The robustness choice"):
six cells of the terrain-mismatch grid (noise-free) and the 60 s run with 10 mm/s velocity
noise, for σ = controller.leakage in {0, 10, 100, 1000}. Run from the repository's root:

    python3 scenarios/studies/adaptive_sigma.py MOBMAN OUT   # OUT: a scratch directory
"""
import sys
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import adaptive_study as a
M, O = sys.argv[1], sys.argv[2]
print("| σ | grid: worst RMS [m] | grid: worst relative estimate error | noise 0.01: RMS / final [m] | noise 0.01: f̂ mean [min, max] |")
print("| --- | --- | --- | --- | --- |")
for sig in [0.0, 10.0, 100.0, 1000.0]:
    worst=(0,0)
    for f in [0.0, 0.25, 1.0]:
        for mu in [0.0, 0.4]:
            s,_=a.run(M,O,f'sg-{sig}-{f}-{mu}',a.adaptive(f'leakage = {sig}\n')+a.belief(mu,f))
            e=s['controller_state_final']
            err=max(abs(e['mu_hat']-0.1)/0.1, abs(e['f_hat']-0.5)/0.5)
            worst=(max(worst[0],s['metrics']['position_error_rms']), max(worst[1],err))
    t=a.SAMPLED.format(duration=60.0, rate=20000.0, vel=0.01, step=2e-5)
    s,rows=a.run(M,O,f'sn-{sig}',t+a.adaptive(f'leakage = {sig}\n'))
    (_,_,_,_),(fm,flo,fhi,_)=a.estimates_stats(rows,20.0)
    m=s['metrics']
    print(f"| {sig:g} | {worst[0]:.3f} | {worst[1]:.1e} | {m['position_error_rms']:.3f} / {m['position_error_final']:.3f} | {fm:.3f} [{flo:.3f}, {fhi:.3f}] |", flush=True)
