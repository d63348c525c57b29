"""fmpy end to end: `simulate_fmu` of 1.1 s at 1/10240 s with every output, seven runs of each
FMU given, alternated; prints the wall and the process CPU time (min and median).

    .venv/bin/python scripts/fmpy_timing.py new=fmu/PlanetaryGearbox.fmu old=/path/to/old.fmu
"""
import statistics, sys, time, fmpy
fmus = dict(a.split("=", 1) for a in sys.argv[1:])
res = {k: [] for k in fmus}
for rep in range(7):
    for name, f in fmus.items():
        w0, c0 = time.perf_counter(), time.process_time()
        r = fmpy.simulate_fmu(f, stop_time=1.1, step_size=1/10240, output_interval=1/10240)
        res[name].append((time.perf_counter() - w0, time.process_time() - c0))
for name, v in res.items():
    w = sorted(x for x, _ in v); c = sorted(y for _, y in v)
    print(f"{name}: wall min {w[0]:.3f} median {statistics.median(w):.3f} s "
          f"({1.1/w[0]:.1f}x / {1.1/statistics.median(w):.1f}x real time); "
          f"CPU min {c[0]:.3f} median {statistics.median(c):.3f} s ({1.1/statistics.median(c):.1f}x)")
