#!/usr/bin/env python3
"""Peer for bench_lbfgsb: SciPy's L-BFGS-B (Debian python3-scipy 1.10, which wraps the
authors' Fortran L-BFGS-B 3.0) on the problems of bench/lbfgsb_problems.h.

The objectives are the same C code for both solvers: this script compiles
bench/lbfgsb_problems.h into a shared library and calls it through ctypes. The Fortran
time is the CPU time (the machine is shared) inside setulb (scipy's own driver loop is replicated so the Python
objective wrapper is not counted). For each case it runs build/bench_lbfgsb --case NAME
--n N (our solver) and prints one JSON line with both results and the ratios.

  bench/lbfgsb_peer.py [--bench build/bench_lbfgsb] [--quick] [--case NAME] [--n N] [--repeat R]
      --repeat R: run both solvers R times, alternating, and keep each one's smallest
      overhead (the machine is shared: the minimum is the least disturbed run)
      --memory cold (default): every solve in a fresh process, so both solvers pay the
      first touch of their workspace (about 12 us per 4 KiB page in this VM);
      --memory warm: both solve three times in one process and the third solve is timed
      (glibc then serves the workspace from memory the process touched before)
  bench/lbfgsb_peer.py --write-reference   # regenerate bench/lbfgsb_reference.h (tests)
  bench/lbfgsb_peer.py --noise NAME N K [--bench B]
      rounding sensitivity: both solvers from x0 (1 - k 2^-52), k = 0 .. K-1; prints the
      evaluation counts and, for k = 0, the first evaluation where the f sequences differ

Installs python3-scipy with apt-get when missing (Debian packages only).
"""
import ctypes, json, os, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PY = "/usr/bin/python3"


def ensure_scipy():
    try:
        import scipy  # noqa: F401
        return
    except ImportError:
        pass
    if os.path.realpath(sys.executable) != os.path.realpath(PY) and os.path.exists(PY):
        os.execv(PY, [PY] + sys.argv)
    subprocess.run(["apt-get", "install", "-y", "python3-scipy"], check=True,
                   stdout=subprocess.DEVNULL)
    os.execv(PY, [PY] + sys.argv)


SHIM = r'''
#include "bench/lbfgsb_problems.h"
lbp_problem *shim_setup(const char *name, int n) {
    lbp_problem *p = (lbp_problem *)calloc(1, sizeof *p);
    if (lbp_setup(p, name, n)) { free(p); return 0; }
    return p;
}
int shim_n(lbp_problem *p) { return p->n; }
void shim_start(lbp_problem *p, double *x0, double *lo, double *hi) {
    memcpy(x0, p->x0, sizeof(double) * (size_t)p->n);
    memcpy(lo, p->lower, sizeof(double) * (size_t)p->n);
    memcpy(hi, p->upper, sizeof(double) * (size_t)p->n);
}
double shim_eval(lbp_problem *p, const double *x, double *g) { return lbp_eval(p, x, g); }
'''


def build_shim():
    d = tempfile.mkdtemp(prefix="lbfgsb_peer")
    src, so = os.path.join(d, "shim.c"), os.path.join(d, "shim.so")
    with open(src, "w") as f:
        f.write(SHIM)
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-I", ROOT, src, "-o", so, "-lm"], check=True)
    lib = ctypes.CDLL(so)
    lib.shim_setup.restype = ctypes.c_void_p
    lib.shim_setup.argtypes = [ctypes.c_char_p, ctypes.c_int]
    lib.shim_n.argtypes = [ctypes.c_void_p]
    lib.shim_start.argtypes = [ctypes.c_void_p] + [ctypes.c_void_p] * 3
    lib.shim_eval.restype = ctypes.c_double
    lib.shim_eval.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    return lib


def run_scipy(lib, name, n_req, m=10, factr=1e7, pgtol=1e-5, maxiter=15000, maxfun=15000, maxls=20,
              perturb=0, trace=None):
    import numpy as np
    from scipy.optimize import _lbfgsb
    p = lib.shim_setup(name.encode(), n_req)
    n = lib.shim_n(p)
    x = np.zeros(n); lo = np.zeros(n); hi = np.zeros(n)
    lib.shim_start(p, x.ctypes.data, lo.ctypes.data, hi.ctypes.data)
    fint = _lbfgsb.types.intvar.dtype
    nbd = np.zeros(n, fint)
    hl, hu = np.isfinite(lo), np.isfinite(hi)
    nbd[hl & ~hu] = 1; nbd[hl & hu] = 2; nbd[~hl & hu] = 3
    low = np.where(hl, lo, 0.0); up = np.where(hu, hi, 0.0)
    if perturb:
        x = x * (1.0 - perturb * 2.220446049250313e-16)
    x = np.clip(x, lo, hi).astype(np.float64)
    f = np.array(0.0, np.float64); g = np.zeros(n)
    wa = np.zeros(2 * m * n + 5 * n + 11 * m * m + 8 * m)
    iwa = np.zeros(3 * n, fint)
    task = np.zeros(1, 'S60'); csave = np.zeros(1, 'S60')
    lsave = np.zeros(4, fint); isave = np.zeros(44, fint); dsave = np.zeros(29)
    task[:] = 'START'
    nit = nfev = 0
    t_solver = t_fn = 0.0
    t_all = time.perf_counter()
    while True:
        t0 = time.thread_time()
        _lbfgsb.setulb(m, x, low, up, nbd, f, g, factr, pgtol, wa, iwa, task, -1, csave, lsave,
                       isave, dsave, maxls)
        t_solver += time.thread_time() - t0
        ts = task.tobytes()
        if ts.startswith(b'FG'):
            t0 = time.thread_time()
            f[()] = lib.shim_eval(p, x.ctypes.data, g.ctypes.data)
            t_fn += time.thread_time() - t0
            if trace is not None:
                trace.append(float(f))
            nfev += 1
        elif ts.startswith(b'NEW_X'):
            nit += 1
            if nit >= maxiter:
                task[:] = 'STOP: TOTAL NO. of ITERATIONS REACHED LIMIT'
            elif nfev > maxfun:
                task[:] = 'STOP: TOTAL NO. of f AND g EVALUATIONS EXCEEDS LIMIT'
        else:
            break
    t_all = time.perf_counter() - t_all
    msg = task.tobytes().strip(b'\x00').strip().decode()
    pg = 0.0
    gp = np.where(g < 0, np.where(hu, np.maximum(x - hi, g), g), np.where(hl, np.minimum(x - lo, g), g))
    pg = float(np.max(np.abs(gp)))
    return {"n": n, "f": float(f), "evaluations": nfev, "iterations": nit, "seconds": t_all,
            "solver_seconds": t_solver, "fn_seconds": t_fn, "proj_grad": pg, "message": msg,
            "converged": msg.startswith("CONV")}


SUITE_QUICK = [("torsion", 100), ("bearing", 100), ("minsurf", 100), ("rosen_ext", 10),
               ("rosen_ext_bounded", 10), ("driver1", 25), ("boxls", 10), ("qp", 10),
               ("torsion", 10000), ("bearing", 10000), ("minsurf", 10000), ("rosen_ext", 1000),
               ("rosen_ext_bounded", 1000), ("driver1", 1000), ("boxls", 1000), ("qp", 1000)]
SUITE_BIG = [("torsion", 100000), ("bearing", 100000), ("minsurf", 100000), ("rosen_ext", 100000),
             ("rosen_ext_bounded", 100000), ("driver1", 100000), ("boxls", 100000), ("qp", 100000),
             ("rosen_ext", 1000000), ("rosen_ext_bounded", 1000000), ("driver1", 1000000),
             ("boxls", 1000000), ("qp", 1000000)]
REFERENCE = [("torsion", 100), ("bearing", 100), ("minsurf", 100), ("rosen_ext", 10),
             ("rosen_ext_bounded", 10), ("driver1", 25), ("boxls", 10), ("qp", 10),
             ("torsion", 400), ("bearing", 400), ("rosen_ext", 100), ("rosen_ext_bounded", 100),
             ("driver1", 100), ("boxls", 200), ("qp", 200)]


def write_reference(lib):
    rows = []
    for name, n in REFERENCE:
        for m in (5, 10):
            r = run_scipy(lib, name, n, m=m)
            rows.append((name, n, m, r))
    path = os.path.join(HERE, "lbfgsb_reference.h")
    with open(path, "w") as f:
        f.write("/* Generated by bench/lbfgsb_peer.py --write-reference: SciPy %s L-BFGS-B (Fortran 3.0)\n"
                "   on bench/lbfgsb_problems.h, factr 1e7, pgtol 1e-5, maxls 20. Do not edit. */\n" % scipy_version())
        f.write("typedef struct { const char *name; int n_request, n, m; double f, proj_grad; int iterations, evaluations, converged; } lbfgsb_reference;\n")
        f.write("static const lbfgsb_reference LBFGSB_REFERENCE[] = {\n")
        for name, n, m, r in rows:
            f.write('    {"%s", %d, %d, %d, %.17g, %.17g, %d, %d, %d},\n' % (
                name, n, r["n"], m, r["f"], r["proj_grad"], r["iterations"], r["evaluations"], int(r["converged"])))
        f.write("};\n")
    print("wrote", path, file=sys.stderr)


def scipy_version():
    import scipy
    return scipy.__version__


def scipy_fresh(name, n, m, warm):
    """run_scipy in a new process (cold memory), or its third solve there (warm)."""
    code = ("import importlib.util, json, sys; sys.argv = ['peer'];"
            "spec = importlib.util.spec_from_file_location('peer', %r);"
            "peer = importlib.util.module_from_spec(spec); spec.loader.exec_module(peer);"
            "lib = peer.build_shim(); r = None\n"
            "for _ in range(%d): r = peer.run_scipy(lib, %r, %d, m=%d)\n"
            "print(json.dumps(r))" % (os.path.abspath(__file__), 3 if warm else 1, name, n, m))
    out = subprocess.run([PY, "-c", code], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def ours(bench, name, n, m, warm=False):
    out = subprocess.run([bench, "--case", name, "--n", str(n), "--m", str(m)] + (["--warm"] if warm else []),
                         check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("{"):
            return json.loads(line)
    raise RuntimeError("no JSON from " + bench)


def noise(lib, bench, name, n, k_count, m):
    """Evaluation counts of both solvers from start points that differ by rounding."""
    rows = []
    for k in range(k_count):
        st = []
        s = run_scipy(lib, name, n, m=m, perturb=k, trace=st)
        cmd = [bench, "--case", name, "--n", str(n), "--m", str(m), "--perturb", str(k), "--trace"]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True)
        o = json.loads([l for l in out.stdout.splitlines() if l.startswith("{")][0])
        ot = [float(l.split()[2]) for l in out.stderr.splitlines() if l.startswith("eval ")]
        first = None
        for i in range(min(len(st), len(ot))):
            if abs(st[i] - ot[i]) > 1e-12 * max(abs(st[i]), 1.0):
                first = i
                break
        row = {"bench": "lbfgsb_noise", "case": name, "n": o["n"], "m": m, "perturb": k,
               "evaluations": o["evaluations"], "scipy_evaluations": s["evaluations"],
               "iterations": o["iterations"], "scipy_iterations": s["iterations"],
               "f": o["f"], "scipy_f": s["f"], "first_f_difference_at_eval": first}
        rows.append(row)
        print(json.dumps(row), flush=True)
    import math, statistics
    eo = [r["evaluations"] for r in rows]
    es = [r["scipy_evaluations"] for r in rows]
    print(json.dumps({"bench": "lbfgsb_noise", "case": name, "n": rows[0]["n"], "summary": True,
                      "evaluations_mean": statistics.mean(eo), "evaluations_min": min(eo), "evaluations_max": max(eo),
                      "scipy_evaluations_mean": statistics.mean(es), "scipy_evaluations_min": min(es),
                      "scipy_evaluations_max": max(es),
                      "ratio_of_means": statistics.mean(eo) / statistics.mean(es),
                      "geomean_of_ratios": math.exp(sum(math.log(a / b) for a, b in zip(eo, es)) / len(eo))}),
          flush=True)


def main():
    ensure_scipy()
    args = sys.argv[1:]
    lib = build_shim()
    if "--write-reference" in args:
        write_reference(lib)
        return
    bench = os.path.join(ROOT, "build", "bench_lbfgsb")
    if "--bench" in args:
        bench = args[args.index("--bench") + 1]
    if "--noise" in args:
        a = args.index("--noise")
        m = int(args[args.index("--m") + 1]) if "--m" in args else 10
        noise(lib, bench, args[a + 1], int(args[a + 2]), int(args[a + 3]), m)
        return
    m = int(args[args.index("--m") + 1]) if "--m" in args else 10
    if "--case" in args:
        suite = [(args[args.index("--case") + 1], int(args[args.index("--n") + 1]))]
    else:
        suite = SUITE_QUICK + ([] if "--quick" in args else SUITE_BIG)
    repeat = int(args[args.index("--repeat") + 1]) if "--repeat" in args else 1
    warm = "--memory" in args and args[args.index("--memory") + 1] == "warm"
    ratios = []
    for name, n in suite:
        s = o = None
        for _ in range(repeat):
            s1 = scipy_fresh(name, n, m, warm)
            o1 = ours(bench, name, n, m, warm)
            if s is None or s1["solver_seconds"] < s["solver_seconds"]:
                s = s1
            if o is None or o1["overhead_per_iter_s"] < o["overhead_per_iter_s"]:
                o = o1
        so = s["solver_seconds"] / max(s["iterations"], 1)
        oo = o["overhead_per_iter_s"]
        # relative to max(|f|, 1), like the factr test: f ~ 1e-9 counts as 0
        same = (abs(o["f"] - s["f"]) <= 1e-8 * max(abs(o["f"]), abs(s["f"]), 1.0)
                or (o["proj_grad"] <= 1e-5 and s["proj_grad"] <= 1e-5))
        row = {"bench": "lbfgsb_peer", "case": name, "n": o["n"], "m": m,
               "f": o["f"], "evaluations": o["evaluations"], "iterations": o["iterations"],
               "seconds": o["seconds"], "overhead_per_iter_s": oo, "proj_grad": o["proj_grad"],
               "scipy_f": s["f"], "scipy_evaluations": s["evaluations"], "scipy_iterations": s["iterations"],
               "scipy_seconds": s["seconds"], "scipy_overhead_per_iter_s": so, "scipy_proj_grad": s["proj_grad"],
               "scipy_message": s["message"],
               "f_rel_diff": abs(o["f"] - s["f"]) / max(abs(s["f"]), 1e-300), "same_optimum": same,
               "evaluations_ratio": o["evaluations"] / max(s["evaluations"], 1),
               "overhead_ratio": oo / so if so > 0 else None, "repeat": repeat,
               "memory": "warm" if warm else "cold",
               "load_average": os.getloadavg()[0]}
        ratios.append(row["evaluations_ratio"])
        print(json.dumps(row), flush=True)
    import math
    gm = math.exp(sum(math.log(r) for r in ratios) / len(ratios))
    print(json.dumps({"bench": "lbfgsb_peer", "case": "summary", "n": len(ratios),
                      "evaluations_ratio_geomean": gm}), flush=True)


if __name__ == "__main__":
    main()
